// gnssguard-synth: writes the synthetic comma2k19-shaped dataset (the default data), calibrates its
// statistics against a real segment, and writes a road branch as KML.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "core/error.hpp"
#include "core/manifest.hpp"
#include "core/provenance.hpp"
#include "experiment/stage_context.hpp"
#include "io/atomic_output.hpp"
#include "io/hdf5_writer.hpp"
#include "core/stage_main.hpp"
#include "synth/calibration.hpp"
#include "synth/route_kml.hpp"
#include "synth/synthetic_tree.hpp"

namespace {

struct SynthFlags {
  std::string road;
  int segments = 0;
  std::filesystem::path calibrate;
  std::filesystem::path compare;
  std::filesystem::path kml;
};

void calibrate(const SynthFlags& flags) {
  std::vector<std::string> names{"real: " + flags.calibrate.filename().string()};
  std::vector<gnssguard::synth::SegmentStatistics> statistics{gnssguard::synth::measure_segment_statistics(flags.calibrate)};
  if (!flags.compare.empty()) {
    names.push_back("synthetic: " + flags.compare.parent_path().filename().string().substr(0, 6) + "…/" +
                    flags.compare.filename().string());
    statistics.push_back(gnssguard::synth::measure_segment_statistics(flags.compare));
  }
  std::cout << gnssguard::synth::format_statistics_table(names, statistics);
}

void write_kml(const gnssguard::synth::SynthOptions& options, const std::filesystem::path& path) {
  using namespace gnssguard::synth;
  const Road road = load_road(resolve_road_path(options.road, options.roads_dir));
  const std::string text = branch_kml(road, road.branches.empty() ? "exit" : road.branches.front().name);
  gnssguard::write_text_file_atomically(path, text, "the KML file");
  std::cout << fmt::format("synth: wrote {}\n", path.string());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gnssguard;
  SynthFlags flags;
  return stage_main(
      "synth",
      "Write synthetic drives as a comma2k19-shaped tree of .npy files (gnssguard's default data):\n"
      "--out DIR [--road freeway|urban|FILE.toml] [--segments N] [--seed S]; manifest table [synth].\n"
      "Calibration: --calibrate REAL_SEGMENT_DIR [--compare SYNTHETIC_SEGMENT_DIR] prints their statistics.\n"
      "KML: --write-kml FILE writes the road's first branch (the freeway exit ramp) as a LineString.",
      argc, argv,
      [&](CLI::App& app) {
        app.add_option("--road", flags.road, "Road name under data/roads or a road .toml file");
        app.add_option("--segments", flags.segments, "Number of one-minute segments")->check(CLI::Range(1, 100000));
        app.add_option("--calibrate", flags.calibrate, "Print the statistics of this (real) segment folder");
        app.add_option("--compare", flags.compare, "With --calibrate: a synthetic segment to print beside it");
        app.add_option("--write-kml", flags.kml, "Write the road's exit branch as KML to this file");
      },
      [&](const StageArguments& arguments) {
        if (!flags.calibrate.empty()) return calibrate(flags);
        std::optional<Manifest> manifest;
        if (!arguments.manifest.empty()) manifest = Manifest::load(arguments.manifest);
        ManifestSection section = manifest ? manifest->section("synth") : ManifestSection::empty("synth", "");
        synth::SynthOptions options = synth::SynthOptions::from_manifest(section);
        if (!flags.road.empty()) options.road = flags.road;
        if (flags.segments > 0) options.segments = flags.segments;
        if (arguments.seed) options.seed = *arguments.seed;
        if (!flags.kml.empty()) return write_kml(options, flags.kml);
        options.output_dir = arguments.output;
        // A folder holding synth.h5 is a finished earlier run: it is replaced, once the new tree is complete.
        const std::filesystem::path provenance_file = options.output_dir / "synth.h5";
        if (std::filesystem::exists(provenance_file)) options.overwrite = true;
        const StageContext context = make_stage_context(arguments, {});
        if (isatty(STDERR_FILENO)) {
          options.progress = [](int done, int total) {
            std::cerr << fmt::format("\rsynth: {}/{} segments", done, total) << (done == total ? "\n" : "") << std::flush;
          };
        }
        const synth::SynthSummary summary = synth::write_synthetic_tree(options);
        // Written last: the driver takes the tree as up to date only once this file exists.
        Hdf5Writer writer(provenance_file);
        writer.set_attribute("/", "road", options.road);
        writer.set_attribute("/", "segments", static_cast<std::int64_t>(summary.segment_dirs.size()));
        writer.set_attribute("/", "distance_driven_m", summary.distance_driven_m);
        write_provenance(writer, context.provenance);
        writer.commit();
        std::cout << fmt::format("synth: {} segments, {:.1f} km driven on \"{}\" (seed {}) -> {}\n",
                                 summary.segment_dirs.size(), summary.distance_driven_m / 1000.0, options.road,
                                 options.seed, options.output_dir.string());
      });
}
