// Fitting and applying the baselines.
#include "evaluate/baselines.hpp"

#include <Eigen/QR>

#include "core/error.hpp"
#include "schema/label_file.hpp"

namespace gnssguard {

const std::vector<std::string>& baseline_names() {
  static const std::vector<std::string> names = {"can_speed_dt", "can_speed_dt_scaled", "linear_regression",
                                                 "gnss_speed_dt"};
  return names;
}

BaselineModels fit_baselines(const LabelSet& labels) {
  std::vector<Eigen::Index> train;
  for (Eigen::Index i = 0; i < labels.size(); ++i) {
    if (labels.split[static_cast<std::size_t>(i)] == kSplitTrain) train.push_back(i);
  }
  if (train.empty()) throw DataError("", label_file::kSplit, "no training sample to fit the baselines on");
  BaselineModels models;
  double sum_xy = 0.0, sum_xx = 0.0;
  const auto rows = static_cast<Eigen::Index>(train.size());
  const Eigen::Index features = labels.features.cols();
  Eigen::MatrixXd design(rows, features + 1);
  Eigen::VectorXd target(rows);
  for (Eigen::Index k = 0; k < rows; ++k) {
    const Eigen::Index i = train[static_cast<std::size_t>(k)];
    const double x = labels.can_speed_mps[i] * labels.dt_s[i];
    sum_xy += x * labels.target_step_m[i];
    sum_xx += x * x;
    design.row(k).head(features) = labels.features.row(i);
    design(k, features) = 1.0;
    target[k] = labels.target_step_m[i];
  }
  models.can_speed_scale = sum_xx > 0.0 ? sum_xy / sum_xx : 1.0;
  models.linear_coefficients = design.colPivHouseholderQr().solve(target);
  return models;
}

std::vector<Eigen::VectorXd> baseline_predictions(const LabelSet& labels, const BaselineModels& models,
                                                  const std::vector<Eigen::Index>& rows) {
  const auto count = static_cast<Eigen::Index>(rows.size());
  std::vector<Eigen::VectorXd> predictions(baseline_names().size(), Eigen::VectorXd(count));
  const Eigen::Index features = labels.features.cols();
  for (Eigen::Index k = 0; k < count; ++k) {
    const Eigen::Index i = rows[static_cast<std::size_t>(k)];
    const double can_step_m = labels.can_speed_mps[i] * labels.dt_s[i];
    predictions[0][k] = can_step_m;
    predictions[1][k] = models.can_speed_scale * can_step_m;
    predictions[2][k] = labels.features.row(i).dot(models.linear_coefficients.head(features)) +
                        models.linear_coefficients[features];
    predictions[3][k] = labels.gnss_speed_mps[i] * labels.dt_s[i];
  }
  return predictions;
}

}  // namespace gnssguard
