// gnssguard-ingest: a comma2k19 tree (root, chunk, route or segment) -> ingest.h5.
#include <fmt/format.h>

#include <iostream>

#include "experiment/stage_context.hpp"
#include "ingest/ingest_file.hpp"

int main(int argc, char** argv) {
  using namespace gnssguard;
  return stage_main(
      "ingest",
      "Read every comma2k19 segment below a folder (dataset root, chunk, route or segment) into ingest.h5:\n"
      "u-blox GNSS, CAN speed and steering, IMU accelerometer, and gyro, wheel speed and global_pose when present.\n"
      "Input: --in DATA_FOLDER (or --data-root / GNSSGUARD_DATA). Manifest table: [ingest].",
      argc, argv, {}, [](StageArguments arguments) {
        if (arguments.inputs.empty() && !arguments.data_root.empty()) arguments.inputs = {arguments.data_root};
        const StageContext context = make_stage_context(arguments, {"comma2k19 data folder"});
        const IngestOptions options = IngestOptions::from_manifest(context.section());
        const IngestSummary summary = run_ingest(context.inputs[0], context.output, options, context.provenance,
                                                 [](const std::string& line) { std::cerr << line << "\n"; });
        std::cout << fmt::format("ingest: {} of {} segments ingested ({} skipped) -> {}\n", summary.segments_ingested,
                                 summary.segments_found, summary.skipped.size(), context.output.string());
      });
}
