// label: align.h5 -> label.h5 (features, target step distance, splits, normalisation).
#include <fmt/format.h>

#include "label/label.hpp"
#include "schema/align_file.hpp"
#include "schema/label_file.hpp"
#include "stage/stage_commands.hpp"
#include "stage/stage_context.hpp"

namespace gnssguard {

void check_label_settings(ManifestSection& section, std::uint64_t) { LabelOptions::from_manifest(section); }

std::string run_label_stage(const StageArguments& arguments, const CLI::App&) {
  const StageContext context = make_stage_context(arguments);
  const LabelOptions options = LabelOptions::from_manifest(context.section());
  LabelBuilder builder(options, context.manifest_source());
  for_each_aligned_segment(context.input("align"),
                           [&](const AlignedSegment& segment) { builder.add_segment(segment); });
  const LabelSet labels = std::move(builder).finish();
  write_label_file(context.output, labels, options.settings_record(), context.provenance);
  return fmt::format("label: {} samples (train {}, validation {}, test {}; {} gap steps dropped) -> {}",
                     labels.size(), labels.count(kSplitTrain), labels.count(kSplitValidation),
                     labels.count(kSplitTest), labels.gap_steps_dropped, context.output.string());
}

}  // namespace gnssguard
