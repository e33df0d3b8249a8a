// gnssguard-detect: model + evaluation + attacks + aligned data + labels -> detect.h5.
#include <fmt/format.h>

#include <iostream>

#include "detect/detect_stage.hpp"
#include "experiment/stage_context.hpp"

int main(int argc, char** argv) {
  using namespace gnssguard;
  return stage_main(
      "detect",
      "Run the detectors (paper: |GNSS step - LSTM step| > 1.5 m + validation max error; calibrated thresholds;\n"
      "CUSUM; displacement and heading vs dead reckoning) on every attack scenario and on the clean test split;\n"
      "metrics, false alarms per hour, ROC, latency.\n"
      "Inputs: --in model.h5 --in evaluate.h5 --in attacks.h5 --in align.h5 --in label.h5. Manifest table: [detect].",
      argc, argv, {}, [](const StageArguments& arguments) {
        const StageContext context = make_stage_context(arguments, {"model.h5", "evaluate.h5", "attacks.h5", "align.h5", "label.h5"});
        const DetectOptions options = DetectOptions::from_manifest(context.section());
        run_detect({context.inputs[0], context.inputs[1], context.inputs[2], context.inputs[3], context.inputs[4]},
                   context.output, options, context.provenance, context.manifest ? context.manifest->source() : "");
        std::cout << fmt::format("detect: -> {}\n", context.output.string());
      });
}
