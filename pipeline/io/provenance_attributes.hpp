// Reading and writing a Provenance (core/provenance.hpp) as the root attributes of an HDF5 file:
// gnssguard_version, git_commit, stage, settings, settings_sha256, seed, input_paths, input_sha256,
// created_utc.
#pragma once

#include <filesystem>

#include "core/provenance.hpp"

namespace gnssguard {

class Hdf5Writer;

/// Writes the provenance as attributes of the root group ("/").
void write_provenance(Hdf5Writer& writer, const Provenance& provenance);
/// Reads it back; a file without provenance is a DataError (it was not written by gnssguard).
Provenance read_provenance(const std::filesystem::path& path);

}  // namespace gnssguard
