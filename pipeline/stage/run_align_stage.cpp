// align: ingest.h5 -> align.h5 (CAN/IMU interpolated at every u-blox fix).
#include <fmt/format.h>

#include "align/align.hpp"
#include "stage/stage_commands.hpp"
#include "stage/stage_context.hpp"

namespace gnssguard {

void check_align_settings(ManifestSection& section, std::uint64_t) { AlignOptions::from_manifest(section); }

std::string run_align_stage(const StageArguments& arguments, const CLI::App&) {
  const StageContext context = make_stage_context(arguments);
  const AlignOptions options = AlignOptions::from_manifest(context.section());
  run_align(context.input("ingest"), context.output, options, context.provenance);
  return fmt::format("align: -> {}", context.output.string());
}

}  // namespace gnssguard
