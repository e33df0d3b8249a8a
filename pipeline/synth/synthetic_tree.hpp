// gnssguard's default data: synthetic drives written as a comma2k19-shaped tree of .npy files
// (DIR/Chunk_k/<dongle>|<start>/<segment>/{processed_log,global_pose}/...), so they go through the
// same ingest as real data. One segment is generated and written at a time: memory does not grow
// with the number of segments.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "synth/gnss_model.hpp"
#include "synth/profile.hpp"
#include "synth/road.hpp"
#include "synth/sensors.hpp"
#include "synth/vehicle.hpp"

namespace gnssguard::synth {

/// One drive of a tree: a car (receiver and vehicle profile, dongle id) on a road. A tree holds
/// one drive (the [synth] keys) or several ([[synth.drive]]), e.g. a freeway calibration car and an
/// urban test car for a transfer experiment; their routes follow one another.
struct SynthDrive {
  std::string name;
  std::string road = "freeway";
  SynthProfile profile = comma_profile();
  int segments = 6;
  std::string dongle;  ///< the route folders' 16 hex digits; empty: derived from the seed (drive 0: today's)
};

struct SynthOptions {
  std::string road = "freeway";  ///< a name under roads_dir ("freeway", "urban") or a .toml path
  std::filesystem::path roads_dir = default_roads_dir();
  int segments = 6;            ///< segments in total
  int segments_per_route = 3;  ///< consecutive segments of one drive (a route folder)
  int routes_per_chunk = 10;   ///< route folders per Chunk_k folder
  std::uint64_t seed = 1;
  double duration_s = 60.0;  ///< per segment; comma2k19 segments are one minute
  std::filesystem::path output_dir;
  bool overwrite = false;  ///< replace an existing output_dir (only once the new tree is complete)
  SynthProfile profile = comma_profile();  ///< [synth] profile and overrides (comma: the real segment's car)
  std::vector<SynthDrive> drives;          ///< [[synth.drive]]; empty: one drive of road, profile, segments
  std::function<void(int segments_done, int segments_total)> progress;  ///< optional
  std::string manifest_file;  ///< where the settings came from, named by validate's errors

  /// Reads [synth]: road, roads_dir, segments, segments_per_route, routes_per_chunk, seed,
  /// duration_s, overwrite, profile and its overrides (synth/profile.hpp), and [[synth.drive]]
  /// (name, road, segments, dongle, profile and overrides; unset keys from [synth]). Unknown keys
  /// are ConfigError. Calls validate().
  static SynthOptions from_manifest(ManifestSection& section);
  /// Throws ConfigError naming manifest_file, the synth.* key (synth.drive[k].* for a drive), the
  /// value and the constraint.
  void validate() const;
  /// The drives to write: `drives`, or the one drive of road, profile and segments.
  std::vector<SynthDrive> resolved_drives() const;
  int total_segments() const;
};

struct SynthSummary {
  std::vector<std::filesystem::path> segment_dirs;  ///< final paths, in generation order
  double distance_driven_m = 0.0;
};

/// Generates the whole tree into the partial folder of output_dir (io/atomic_output.hpp) and puts
/// it in place at the end, so an interrupted run leaves nothing that looks finished. Same options and seed
/// give byte-identical files.
SynthSummary write_synthetic_tree(const SynthOptions& options);

/// The route folder name "<dongle>|YYYY-MM-DD--HH-MM-SS" of route `route_index` (UTC start time),
/// with the seed's dongle id (that of the first drive) or the given one.
std::string route_folder_name(std::uint64_t seed, int route_index, const std::string& dongle = "");

}  // namespace gnssguard::synth
