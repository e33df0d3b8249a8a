// detect's options resolved against the model it runs: the gap policy follows from the model's
// features, and a model that reads what the spoofer controls is refused (issue 12, items 2 and 3).
#pragma once

#include <string>
#include <vector>

#include "detection/signals/step_residuals.hpp"

namespace gnssguard {

/// Where the settings and the model came from, for the one-line errors.
struct ModelSettingsSource {
  std::string manifest_file;
  std::string gap_policy_key;  ///< the manifest key that set the policy ("detect.gap_policy (line 9)");
                               ///< empty: not set
  std::string model_file;
};

/// The gap policy for a model with `feature_names`. A model with dt_s among its features already
/// predicts the whole step ("as_is"); one without predicts a nominal step ("scale_prediction"
/// stretches it by dt / nominal dt). Unset (empty gap_policy_key): derived so. Set: "skip" fits
/// either model; scale_prediction on a dt model (dt counted twice) or as_is on a model without dt
/// (a nominal step compared with a dropped epoch's double step) is a ConfigError naming the key.
GapPolicy gap_policy_for_model(GapPolicy manifest_gap_policy, const std::vector<std::string>& feature_names,
                               const ModelSettingsSource& source);

/// detect computes a model's features from the clean aligned drive; GNSS speed is what the spoofer
/// controls, so a model with gnss_speed_mps would see the truth the receiver no longer reports
/// (and, fed the spoofed speed instead, would follow a consistent spoofer by construction).
/// Refused: ConfigError naming the feature and the model file.
void check_features_spoofer_cannot_control(const std::vector<std::string>& feature_names,
                                           const ModelSettingsSource& source);

}  // namespace gnssguard
