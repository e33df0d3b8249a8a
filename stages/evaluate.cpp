// gnssguard-evaluate: model.h5 + label.h5 -> evaluate.h5 (errors, baselines, threshold terms, seeds).
#include <fmt/format.h>

#include <iostream>

#include "evaluate/evaluate_stage.hpp"
#include "experiment/stage_context.hpp"

int main(int argc, char** argv) {
  using namespace gnssguard;
  return stage_main(
      "evaluate",
      "Evaluate the LSTM on the validation and test splits: MAE, RMSE (the real one), max, min, percentiles,\n"
      "histogram, threshold terms; baselines on the same samples (CAN speed x dt, scaled, linear regression,\n"
      "GNSS speed x dt for reference); the LSTM retrained over [evaluate].seeds; per-step latency.\n"
      "Inputs: --in model.h5 --in label.h5. Manifest table: [evaluate].",
      argc, argv, {}, [](const StageArguments& arguments) {
        const StageContext context = make_stage_context(arguments, {"model.h5", "label.h5"});
        const EvaluateOptions options = EvaluateOptions::from_manifest(context.section());
        run_evaluate(context.inputs[0], context.inputs[1], context.output, options, context.provenance);
      });
}
