// One call per stage to the option parser its executable uses (stages/<stage>.cpp).
#include "experiment/stage_settings_check.hpp"

#include "align/align.hpp"
#include "attack/attack_stage.hpp"
#include "core/error.hpp"
#include "detect/detect_stage.hpp"
#include "evaluate/evaluate_stage.hpp"
#include "ingest/ingest_file.hpp"
#include "label/label.hpp"
#include "predictor/train_stage.hpp"
#include "report/report.hpp"
#include "synth/synthetic_tree.hpp"

namespace gnssguard {

void check_stage_settings(const Manifest& manifest, const std::string& stage, std::uint64_t seed) {
  ManifestSection section = manifest.section(stage);
  if (stage == "synth") {
    synth::SynthOptions::from_manifest(section);
  } else if (stage == "ingest") {
    IngestOptions::from_manifest(section);
  } else if (stage == "align") {
    AlignOptions::from_manifest(section);
  } else if (stage == "label") {
    LabelOptions::from_manifest(section);
  } else if (stage == "train") {
    TrainStageOptions::from_manifest(section, seed);
  } else if (stage == "evaluate") {
    EvaluateOptions::from_manifest(section);
  } else if (stage == "attack-inject") {
    read_scenarios(section);
  } else if (stage == "detect") {
    DetectOptions::from_manifest(section);
  } else if (stage == "report") {
    report::ReportOptions::from_manifest(section);
  } else {
    throw ConfigError(manifest.source(), stage, "not a stage");
  }
}

}  // namespace gnssguard
