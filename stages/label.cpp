// gnssguard-label: align.h5 -> label.h5 (features, target step distance, splits, normalisation).
#include <fmt/format.h>

#include <iostream>

#include "align/align.hpp"
#include "experiment/stage_context.hpp"
#include "label/label.hpp"

int main(int argc, char** argv) {
  using namespace gnssguard;
  return stage_main(
      "label",
      "Build the training table: one sample per step (fix i -> i+1 of a segment), the chosen features at fix i,\n"
      "the Haversine step distance as target, chronological or per-segment splits, and min-max normalisation\n"
      "fitted on the training split. Input: --in align.h5. Manifest table: [label].",
      argc, argv, {}, [](const StageArguments& arguments) {
        const StageContext context = make_stage_context(arguments, {"align.h5"});
        const LabelOptions options = LabelOptions::from_manifest(context.section());
        LabelBuilder builder(options, context.manifest ? context.manifest->source() : "");
        for_each_aligned_segment(context.inputs[0], [&](const AlignedSegment& segment) { builder.add_segment(segment); });
        const LabelSet labels = std::move(builder).finish();
        write_label_file(context.output, labels, options, context.provenance);
        std::cout << fmt::format("label: {} samples (train {}, validation {}, test {}; {} gap steps dropped) -> {}\n",
                                 labels.size(), labels.count(kSplitTrain), labels.count(kSplitValidation),
                                 labels.count(kSplitTest), labels.gap_steps_dropped, context.output.string());
      });
}
