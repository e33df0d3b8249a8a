// Resolving detect's gap policy and feature set against the model's features.
#include "detection/evaluation/gap_policy_for_model.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.hpp"

namespace gnssguard {
namespace {

bool has_feature(const std::vector<std::string>& feature_names, const std::string& name) {
  return std::find(feature_names.begin(), feature_names.end(), name) != feature_names.end();
}

}  // namespace

GapPolicy gap_policy_for_model(GapPolicy manifest_gap_policy, const std::vector<std::string>& feature_names,
                               const ModelSettingsSource& source) {
  const bool dt_feature = has_feature(feature_names, "dt_s");
  const GapPolicy fitting = dt_feature ? GapPolicy::as_is : GapPolicy::scale_prediction;
  if (source.gap_policy_key.empty()) return fitting;
  if (manifest_gap_policy == GapPolicy::skip || manifest_gap_policy == fitting) return manifest_gap_policy;
  const std::string reason =
      dt_feature
          ? fmt::format(
                "\"{}\" contradicts model {}, which has dt_s among its features (the prediction already "
                "spans the step); use \"as_is\" or \"skip\", or leave the key out",
                gap_policy_name(manifest_gap_policy), source.model_file)
          : fmt::format(
                "\"{}\" contradicts model {}, which has no dt_s feature (it predicts a nominal step); use "
                "\"scale_prediction\" or \"skip\", or leave the key out",
                gap_policy_name(manifest_gap_policy), source.model_file);
  throw ConfigError(source.manifest_file, source.gap_policy_key, reason);
}

void check_features_spoofer_cannot_control(const std::vector<std::string>& feature_names,
                                           const ModelSettingsSource& source) {
  for (const char* feature : {"gnss_speed_mps"}) {
    if (!has_feature(feature_names, feature)) continue;
    throw ConfigError(
        source.manifest_file, "label.features",
        fmt::format("model {} has {} among its features, which the spoofer controls; detect would feed "
                    "it the clean value. Train the model without it",
                    source.model_file, feature));
  }
}

}  // namespace gnssguard
