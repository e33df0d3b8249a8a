// Baselines a reviewer asks for next to the LSTM, on the same samples: physics (CAN speed x dt,
// with and without a scale fitted on training data), least squares on the same features, and GNSS
// speed x dt (a reference only: GNSS speed is what a spoofer controls, so no detector may use it).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "label/label.hpp"

namespace gnssguard {

struct BaselineModels {
  double can_speed_scale = 1.0;         ///< least-squares scale of CAN speed x dt on the training split
  Eigen::VectorXd linear_coefficients;  ///< on raw features, then the intercept
};

/// Fits every baseline on the training split.
BaselineModels fit_baselines(const LabelSet& labels);

/// Predictions of each baseline for label rows `rows`, in the order of baseline_names().
std::vector<Eigen::VectorXd> baseline_predictions(const LabelSet& labels, const BaselineModels& models,
                                                  const std::vector<Eigen::Index>& rows);

/// "can_speed_dt", "can_speed_dt_scaled", "linear_regression", "gnss_speed_dt".
const std::vector<std::string>& baseline_names();

}  // namespace gnssguard
