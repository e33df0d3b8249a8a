// The ingest stage: every segment of a comma2k19 tree into ingest.h5 (written by
// schema/ingest_file), with bad segments failed or skipped.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "core/provenance.hpp"
#include "ingest/csv/csv_drive.hpp"
#include "schema/ingest_file.hpp"
#include "schema/segment_streams.hpp"

namespace gnssguard {

/// What ingest does with a segment whose read or checks fail (ingest.on_bad_segment).
enum class BadSegmentPolicy {
  fail,  ///< stop at the first bad segment with its reason
  skip,  ///< warn, skip it, count it in /summary
};

/// The manifest name ("fail", "skip").
std::string to_string(BadSegmentPolicy policy);

/// What the data root holds (ingest.format).
enum class IngestFormat {
  comma2k19,  ///< a comma2k19 tree of .npy files
  csv,        ///< CSV files described by [[ingest.stream]] tables (ingest/csv/csv_drive.hpp)
};

/// Settings of the ingest stage ([ingest] in the manifest), checked as they are read: a bad stream
/// table is a ConfigError before any stage runs.
struct IngestOptions {
  BadSegmentPolicy on_bad_segment = BadSegmentPolicy::fail;
  IngestFormat format = IngestFormat::comma2k19;
  CsvDriveSettings csv;  ///< for format = "csv"

  static IngestOptions from_manifest(ManifestSection section);
};

using SegmentReadFunction = std::function<SegmentStreams(const std::filesystem::path&)>;

/// Reads each segment with `read` and writes it to /segments/<k> (k counts the ingested ones).
/// With on_bad_segment = skip, a segment whose read or checks fail (a DataError from `read`) is
/// skipped and listed in the summary; an error writing the file is never skipped, since it can leave
/// a half-written /segments/<k>.
IngestSummary ingest_segments(IngestFileWriter& writer, const std::vector<std::filesystem::path>& segments,
                              const SegmentReadFunction& read, const IngestOptions& options,
                              const std::function<void(const std::string&)>& warn);

/// Reads every segment under `data_root` (a comma2k19 tree, or the CSV files of format = "csv", cut
/// into segments) and writes `output` (atomically) with the provenance.
/// `warn` receives one line per skipped segment.
IngestSummary run_ingest(const std::filesystem::path& data_root, const std::filesystem::path& output,
                         const IngestOptions& options, const Provenance& provenance,
                         const std::function<void(const std::string&)>& warn);

}  // namespace gnssguard
