// detect: model + evaluation + attacks + aligned data + labels -> detect.h5; optionally also (or
// only) an external spoofed trace given with --trace.
#include <fmt/format.h>

#include "core/error.hpp"
#include "detection/evaluation/detect_stage.hpp"
#include "stage/stage_commands.hpp"
#include "stage/stage_context.hpp"

namespace gnssguard {

void check_detect_settings(ManifestSection& section, std::uint64_t) { DetectOptions::from_manifest(section); }

void add_detect_options(CLI::App& app) {
  app.add_option("--trace", "External spoofed trace: route file (.kml/.gpx/.csv) or attacks.h5-layout HDF5")
      ->type_name("FILE");
  app.add_option("--segment", "Route trace (required): index of the align.h5 segment it is played against")
      ->type_name("INDEX")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--onset-s",
                 "Route trace: onset, s after the segment's first fix (default: the fix nearest the trace's "
                 "first point)")
      ->type_name("SECONDS")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--name", "Route trace: its name in detect.h5 (default trace:<file stem>)")
      ->type_name("NAME");
}

std::string run_detect_stage(const StageArguments& arguments, const CLI::App& app) {
  const std::optional<std::filesystem::path> trace_file = given_option<std::string>(app, "--trace");
  const std::optional<std::size_t> trace_segment = given_option<std::size_t>(app, "--segment");
  const std::optional<double> trace_onset_s = given_option<double>(app, "--onset-s");
  const std::string trace_name = given_option<std::string>(app, "--name").value_or("");
  if (!trace_file && (trace_segment || trace_onset_s || !trace_name.empty())) {
    throw ConfigError("", "--segment/--onset-s/--name",
                      "these describe an external trace: give --trace FILE");
  }
  // The trace is read like an input: its fingerprint goes into the provenance.
  std::vector<std::filesystem::path> also_fingerprinted;
  if (trace_file) also_fingerprinted.push_back(*trace_file);
  const StageContext context = make_stage_context(arguments, also_fingerprinted);
  DetectOptions options = DetectOptions::from_manifest(context.section());
  if (trace_file) {
    options.evaluation.traces.push_back({*trace_file, trace_segment, trace_onset_s, trace_name});
  }
  const DetectInputs inputs{context.input("model"), context.input("evaluate"),
                            context.optional_input("attacks"), context.input("align"),
                            context.input("label")};
  run_detect(inputs, context.output, options, context.provenance, context.manifest_source());
  return fmt::format("detect: -> {}", context.output.string());
}

}  // namespace gnssguard
