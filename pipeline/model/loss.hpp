// Regression losses for the step-distance predictor: MAE (the paper's), MSE and Huber, each as a
// batch mean with its gradient with respect to every prediction.
#pragma once

#include <Eigen/Core>
#include <string>

namespace gnssguard {

enum class LossKind {
  kMae,    ///< mean |p - t| (Dasgupta et al. 2021); gradient sign(p - t) / N, 0 at p == t
  kMse,    ///< mean (p - t)^2; gradient 2 (p - t) / N
  kHuber,  ///< mean of 0.5 r^2 for |r| <= delta, delta (|r| - 0.5 delta) beyond (Huber 1964)
};

struct Loss {
  LossKind kind = LossKind::kMae;
  double huber_delta = 1.0;  ///< m; only for kHuber, must be > 0

  void validate() const;  ///< throws ConfigError("train.huber_delta")
};

/// Parses "mae", "mse" or "huber" (ConfigError listing the choices otherwise).
LossKind loss_kind_from_string(const std::string& name);
std::string to_string(LossKind kind);

/// Mean loss of `predictions` against `targets` (same length, at least one).
template <typename Scalar>
Scalar loss_value(const Loss& loss,
                  const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>& predictions,
                  const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>& targets);

/// Mean loss, and its gradient with respect to each prediction written into `gradient`
/// (resized to the batch length).
template <typename Scalar>
Scalar loss_value_and_gradient(const Loss& loss,
                               const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>& predictions,
                               const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>& targets,
                               Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& gradient);

}  // namespace gnssguard
