// gnssguard-align: ingest.h5 -> align.h5 (CAN/IMU interpolated at every u-blox fix).
#include <fmt/format.h>

#include <iostream>

#include "align/align.hpp"
#include "experiment/stage_context.hpp"

int main(int argc, char** argv) {
  using namespace gnssguard;
  return stage_main(
      "align",
      "Interpolate CAN speed, steering and IMU (and gyro) linearly at each u-blox fix's boot time (+ latency_s);\n"
      "dt_s from utc_timestamp; steps longer than gap_factor x nominal_step_s marked as gaps; fixes outside the\n"
      "CAN/IMU span dropped (counted), never extrapolated. Input: --in ingest.h5. Manifest table: [align].",
      argc, argv, {}, [](const StageArguments& arguments) {
        const StageContext context = make_stage_context(arguments, {"ingest.h5"});
        const AlignOptions options = AlignOptions::from_manifest(context.section());
        run_align(context.inputs[0], context.output, options, context.provenance);
        std::cout << fmt::format("align: -> {}\n", context.output.string());
      });
}
