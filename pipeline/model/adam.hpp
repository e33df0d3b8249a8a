// Adam optimiser over a flat parameter vector (Kingma & Ba 2015), in the form Keras 2 uses:
// the bias corrections fold into the step size and epsilon is added to sqrt(v) unscaled.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace gnssguard {

/// Keras defaults (the paper trained with Keras): beta1 0.9, beta2 0.999, epsilon 1e-7.
/// PyTorch uses epsilon 1e-8 and adds it to the bias-corrected sqrt(v_hat); with these
/// constants the two forms differ only while v is tiny.
struct AdamOptions {
  double learning_rate = 0.01;  ///< paper: 0.01
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-7;
};

/// First and second moment estimates and the step count; starts empty (zero moments).
template <typename Scalar>
struct AdamState {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> first_moment;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> second_moment;
  std::int64_t step = 0;
};

/// One Adam step: m = b1 m + (1-b1) g; v = b2 v + (1-b2) g^2;
/// p -= lr sqrt(1-b2^t)/(1-b1^t) * m / (sqrt(v) + eps).
template <typename Scalar>
void adam_step(const AdamOptions& options, AdamState<Scalar>& state,
               const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& gradient,
               Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& parameters) {
  if (state.first_moment.size() != parameters.size()) {
    state.first_moment.setZero(parameters.size());
    state.second_moment.setZero(parameters.size());
    state.step = 0;
  }
  ++state.step;
  const auto t = static_cast<double>(state.step);
  const double step_size = options.learning_rate * std::sqrt(1.0 - std::pow(options.beta2, t)) /
                           (1.0 - std::pow(options.beta1, t));
  const auto b1 = static_cast<Scalar>(options.beta1);
  const auto b2 = static_cast<Scalar>(options.beta2);
  state.first_moment = b1 * state.first_moment + (Scalar(1) - b1) * gradient;
  state.second_moment = b2 * state.second_moment + (Scalar(1) - b2) * gradient.cwiseAbs2();
  parameters.array() -= static_cast<Scalar>(step_size) * state.first_moment.array() /
                        (state.second_moment.array().sqrt() + static_cast<Scalar>(options.epsilon));
}

}  // namespace gnssguard
