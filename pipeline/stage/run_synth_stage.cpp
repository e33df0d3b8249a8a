// synth: writes the synthetic comma2k19-shaped dataset (the default data), calibrates its statistics
// against a real segment, and writes a road branch as KML.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <iostream>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "io/hdf5_writer.hpp"
#include "io/provenance_attributes.hpp"
#include "stage/stage_commands.hpp"
#include "stage/stage_context.hpp"
#include "synth/calibration.hpp"
#include "synth/route_kml.hpp"
#include "synth/synthetic_tree.hpp"

namespace gnssguard {
namespace {

std::string calibration_table(const std::filesystem::path& real_segment,
                              const std::optional<std::filesystem::path>& compare) {
  std::vector<std::string> names{"real: " + real_segment.filename().string()};
  std::vector<synth::SegmentStatistics> statistics{synth::measure_segment_statistics(real_segment)};
  if (compare) {
    names.push_back("synthetic: " + compare->parent_path().filename().string().substr(0, 6) + "…/" +
                    compare->filename().string());
    statistics.push_back(synth::measure_segment_statistics(*compare));
  }
  std::string table = synth::format_statistics_table(names, statistics);
  if (!table.empty() && table.back() == '\n') table.pop_back();  // the main ends the line
  return table;
}

std::string write_kml(const synth::SynthOptions& options, const std::filesystem::path& path) {
  const synth::Road road = synth::load_road(synth::resolve_road_path(options.road, options.roads_dir));
  const std::string text =
      synth::branch_kml(road, road.branches.empty() ? "exit" : road.branches.front().name);
  write_text_file_atomically(path, text, "the KML file");
  return fmt::format("synth: wrote {}", path.string());
}

synth::SynthOptions synth_options(const StageArguments& arguments, const CLI::App& app) {
  std::optional<Manifest> manifest;
  if (!arguments.manifest.empty()) manifest = Manifest::load(arguments.manifest);
  ManifestSection section = manifest ? manifest->section("synth") : ManifestSection::empty("synth", "");
  synth::SynthOptions options = synth::SynthOptions::from_manifest(section);
  const bool has_drives = !options.drives.empty();
  if (has_drives && (given_option<std::string>(app, "--road") || given_option<int>(app, "--segments"))) {
    throw ConfigError(arguments.manifest.string(), "synth.drive",
                      "--road and --segments apply to one drive; the manifest has [[synth.drive]] tables");
  }
  if (auto road = given_option<std::string>(app, "--road")) options.road = *road;
  if (auto segments = given_option<int>(app, "--segments")) options.segments = *segments;
  if (arguments.seed) options.seed = *arguments.seed;
  return options;
}

// Measured on experiments/paper.toml's tree: 15.5 MB for 16 one-minute segments, 0.97 MB a minute;
// a quarter more as margin for profiles with more sensors (docs/reliability.md, fault battery).
constexpr double kSynthBytesPerSegmentMinute = 1.25e6;

/// Refuses, before writing anything, a tree larger than the free space of the filesystem it goes on
/// (`segments = 100000` is about 100 GB): a DataError naming the folder, the bytes needed and free.
void check_free_space(const synth::SynthOptions& options) {
  const double needed_bytes =
      kSynthBytesPerSegmentMinute * options.total_segments() * (options.duration_s / 60.0);
  std::filesystem::path existing = std::filesystem::absolute(options.output_dir);
  std::error_code error;
  while (!std::filesystem::exists(existing, error) && existing.has_parent_path() &&
         existing.parent_path() != existing) {
    existing = existing.parent_path();
  }
  struct statvfs filesystem {};
  if (statvfs(existing.c_str(), &filesystem) != 0) return;  // no answer: the writers still fail cleanly
  const double free_bytes =
      static_cast<double>(filesystem.f_bavail) * static_cast<double>(filesystem.f_frsize);
  if (needed_bytes > free_bytes) {
    throw DataError(
        options.output_dir.string(), "synth.segments",
        fmt::format("{} segments need about {:.1f} MB, but {} has {:.1f} MB free", options.total_segments(),
                    needed_bytes / 1e6, existing.string(), free_bytes / 1e6));
  }
}

}  // namespace

void check_synth_settings(ManifestSection& section, std::uint64_t) {
  synth::SynthOptions::from_manifest(section);
}

void add_synth_options(CLI::App& app) {
  app.add_option("--road", "Road name under data/roads or a road .toml file")->type_name("ROAD");
  app.add_option("--segments", "Number of one-minute segments")->type_name("N")->check(CLI::Range(1, 100000));
  app.add_option("--calibrate", "Print the statistics of this (real) segment folder")->type_name("DIR");
  app.add_option("--compare", "With --calibrate: a synthetic segment to print beside it")->type_name("DIR");
  app.add_option("--write-kml", "Write the road's exit branch as KML to this file")->type_name("FILE");
}

std::string run_synth_stage(const StageArguments& arguments, const CLI::App& app) {
  if (auto real_segment = given_option<std::string>(app, "--calibrate")) {
    return calibration_table(*real_segment, given_option<std::string>(app, "--compare"));
  }
  synth::SynthOptions options = synth_options(arguments, app);
  if (auto kml = given_option<std::string>(app, "--write-kml")) return write_kml(options, *kml);
  options.output_dir = arguments.output;
  // A folder holding synth.h5 is a finished earlier run: it is replaced, once the new tree is complete.
  const std::filesystem::path provenance_file = options.output_dir / "synth.h5";
  if (std::filesystem::exists(provenance_file)) options.overwrite = true;
  const StageContext context = make_stage_context(arguments);
  check_free_space(options);
  if (isatty(STDERR_FILENO)) {
    options.progress = [](int done, int total) {
      std::cerr << fmt::format("\rsynth: {}/{} segments", done, total) << (done == total ? "\n" : "")
                << std::flush;
    };
  }
  const synth::SynthSummary summary = synth::write_synthetic_tree(options);
  // Written last: the driver takes the tree as up to date only once this file exists.
  std::vector<std::string> roads, profiles;
  for (const synth::SynthDrive& drive : options.resolved_drives()) {
    roads.push_back(drive.road);
    profiles.push_back(drive.profile.name);
  }
  const std::string road_list = fmt::format("{}", fmt::join(roads, ", "));
  Hdf5Writer writer(provenance_file);
  writer.set_attribute("/", "road", road_list);
  writer.set_attribute("/", "profile", fmt::format("{}", fmt::join(profiles, ", ")));
  writer.set_attribute("/", "segments", static_cast<std::int64_t>(summary.segment_dirs.size()));
  writer.set_attribute("/", "distance_driven_m", summary.distance_driven_m);
  write_provenance(writer, context.provenance);
  writer.commit();
  return fmt::format("synth: {} segments, {:.1f} km driven on \"{}\" (seed {}) -> {}",
                     summary.segment_dirs.size(), summary.distance_driven_m / 1000.0, road_list, options.seed,
                     options.output_dir.string());
}

}  // namespace gnssguard
