// gnssguard-detect: model + evaluation + attacks + aligned data + labels -> detect.h5; optionally
// also (or only) an external spoofed trace given with --trace.
#include <fmt/format.h>

#include <iostream>
#include <optional>

#include "core/error.hpp"
#include "detect/detect_stage.hpp"
#include "experiment/stage_context.hpp"

int main(int argc, char** argv) {
  using namespace gnssguard;
  std::filesystem::path trace_file;
  std::size_t segment = 0;
  double onset_s = 0.0;
  std::string trace_name;
  CLI::Option* segment_option = nullptr;
  CLI::Option* onset_option = nullptr;
  return stage_main(
      "detect",
      "Run the detectors (paper: |GNSS step - LSTM step| > 1.5 m + validation max error; calibrated thresholds;\n"
      "CUSUM; displacement and heading vs dead reckoning) on every attack scenario and on the clean test split;\n"
      "metrics, false alarms per hour, ROC, equal-false-alarm comparison, latency.\n"
      "Inputs: --in model.h5 --in evaluate.h5 --in attacks.h5 --in align.h5 --in label.h5. Manifest table: [detect].\n"
      "External trace: --trace FILE scores your own spoofed track too; with --trace, attacks.h5 may be left out\n"
      "(four --in). FILE is a route (.kml/.gpx/.csv: one vertex per fix from the onset, needs --segment) or an\n"
      "HDF5 file with the attacks.h5 layout (each scenario names its segment and onset).",
      argc, argv,
      [&](CLI::App& app) {
        app.add_option("--trace", trace_file, "External spoofed trace: route file (.kml/.gpx/.csv) or attacks.h5-layout HDF5");
        segment_option = app.add_option("--segment", segment, "Route trace (required): index of the align.h5 segment it is played against")
            ->default_str("");
        onset_option = app.add_option("--onset-s", onset_s, "Route trace: onset, s after the segment's first fix (default: the fix nearest the trace's first point)")
            ->check(CLI::NonNegativeNumber)
            ->default_str("");
        app.add_option("--name", trace_name, "Route trace: its name in detect.h5 (default trace:<file stem>)");
      },
      [&](const StageArguments& arguments) {
        const bool has_trace = !trace_file.empty();
        std::optional<std::size_t> trace_segment;
        std::optional<double> trace_onset_s;
        if (segment_option->count() > 0) trace_segment = segment;
        if (onset_option->count() > 0) trace_onset_s = onset_s;
        if (!has_trace && (trace_segment || trace_onset_s || !trace_name.empty())) {
          throw ConfigError("", "--segment/--onset-s/--name", "these describe an external trace: give --trace FILE");
        }
        const bool with_attacks = !has_trace || arguments.inputs.size() != 4;
        std::vector<std::string> input_names = {"model.h5", "evaluate.h5", "attacks.h5", "align.h5", "label.h5"};
        if (!with_attacks) input_names.erase(input_names.begin() + 2);
        // The trace is an input like the others: its fingerprint goes into the provenance.
        StageArguments fingerprinted = arguments;
        if (has_trace) {
          fingerprinted.inputs.push_back(trace_file);
          input_names.push_back("trace");
        }
        const StageContext context = make_stage_context(fingerprinted, input_names);
        DetectOptions options = DetectOptions::from_manifest(context.section());
        if (has_trace) options.traces.push_back({trace_file, trace_segment, trace_onset_s, trace_name});
        const auto& in = context.inputs;
        const DetectInputs inputs = with_attacks ? DetectInputs{in[0], in[1], in[2], in[3], in[4]} : DetectInputs{in[0], in[1], {}, in[2], in[3]};
        run_detect(inputs, context.output, options, context.provenance, context.manifest ? context.manifest->source() : "");
        std::cout << fmt::format("detect: -> {}\n", context.output.string());
      });
}
