// MAE, MSE and Huber losses with their gradients (batch means, as Keras and PyTorch define them).
#include "model/loss.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"

namespace gnssguard {

void Loss::validate() const {
  if (kind == LossKind::kHuber && !(huber_delta > 0.0)) {
    throw ConfigError("", "train.huber_delta", fmt::format("must be > 0, got {}", huber_delta));
  }
}

LossKind loss_kind_from_string(const std::string& name) {
  if (name == "mae") return LossKind::kMae;
  if (name == "mse") return LossKind::kMse;
  if (name == "huber") return LossKind::kHuber;
  throw ConfigError("", "train.loss",
                    fmt::format("unknown loss \"{}\"; expected one of mae, mse, huber", name));
}

std::string to_string(LossKind kind) {
  switch (kind) {
    case LossKind::kMae:
      return "mae";
    case LossKind::kMse:
      return "mse";
    case LossKind::kHuber:
      return "huber";
  }
  return "unknown";
}

namespace {

template <typename Scalar>
void check_lengths(Eigen::Index predictions, Eigen::Index targets) {
  if (predictions != targets || predictions == 0) {
    // train_lstm checks its sample sets first: only a bug gets here.
    throw std::logic_error(fmt::format("loss: expected as many targets as predictions (> 0), got {} and {}",
                                       targets, predictions));
  }
}

// Loss of one residual r = p - t and its derivative d loss / d p.
template <typename Scalar>
Scalar residual_loss(const Loss& loss, Scalar residual, Scalar& derivative) {
  const Scalar magnitude = std::abs(residual);
  const Scalar sign = residual > Scalar(0) ? Scalar(1) : (residual < Scalar(0) ? Scalar(-1) : Scalar(0));
  switch (loss.kind) {
    case LossKind::kMae:
      derivative = sign;
      return magnitude;
    case LossKind::kMse:
      derivative = Scalar(2) * residual;
      return residual * residual;
    case LossKind::kHuber: {
      const auto delta = static_cast<Scalar>(loss.huber_delta);
      if (magnitude <= delta) {
        derivative = residual;
        return Scalar(0.5) * residual * residual;
      }
      derivative = delta * sign;
      return delta * (magnitude - Scalar(0.5) * delta);
    }
  }
  return Scalar(0);
}

}  // namespace

template <typename Scalar>
Scalar loss_value(const Loss& loss,
                  const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>& predictions,
                  const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>& targets) {
  check_lengths<Scalar>(predictions.size(), targets.size());
  double sum = 0.0;  // double accumulation: validation sets hold thousands of samples
  Scalar unused = 0;
  for (Eigen::Index k = 0; k < predictions.size(); ++k) {
    sum += static_cast<double>(residual_loss(loss, predictions[k] - targets[k], unused));
  }
  return static_cast<Scalar>(sum / static_cast<double>(predictions.size()));
}

template <typename Scalar>
Scalar loss_value_and_gradient(const Loss& loss,
                               const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>& predictions,
                               const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>& targets,
                               Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& gradient) {
  check_lengths<Scalar>(predictions.size(), targets.size());
  gradient.resize(predictions.size());
  const auto count = static_cast<Scalar>(predictions.size());
  double sum = 0.0;
  for (Eigen::Index k = 0; k < predictions.size(); ++k) {
    Scalar derivative = 0;
    sum += static_cast<double>(residual_loss(loss, predictions[k] - targets[k], derivative));
    gradient[k] = derivative / count;
  }
  return static_cast<Scalar>(sum / static_cast<double>(predictions.size()));
}

template float loss_value<float>(const Loss&, const Eigen::Ref<const Eigen::VectorXf>&,
                                 const Eigen::Ref<const Eigen::VectorXf>&);
template double loss_value<double>(const Loss&, const Eigen::Ref<const Eigen::VectorXd>&,
                                   const Eigen::Ref<const Eigen::VectorXd>&);
template float loss_value_and_gradient<float>(const Loss&, const Eigen::Ref<const Eigen::VectorXf>&,
                                              const Eigen::Ref<const Eigen::VectorXf>&, Eigen::VectorXf&);
template double loss_value_and_gradient<double>(const Loss&, const Eigen::Ref<const Eigen::VectorXd>&,
                                                const Eigen::Ref<const Eigen::VectorXd>&, Eigen::VectorXd&);

}  // namespace gnssguard
