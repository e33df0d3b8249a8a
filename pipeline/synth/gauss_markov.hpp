// Gauss-Markov processes driven by a seeded random stream: the slow biases of the synthetic sensors.
#pragma once

#include "core/random_numbers.hpp"

namespace gnssguard::synth {

/// A first-order Gauss-Markov process (Gelb, Applied Optimal Estimation, 1974, ch. 3): stationary
/// standard deviation `sigma`, correlation time `tau_s`; exact discretisation for any step.
class GaussMarkov {
 public:
  GaussMarkov(double sigma, double tau_s, RandomStream& rng);
  /// Advances by dt_s and returns the new value.
  double step(double dt_s, RandomStream& rng);
  double value() const { return value_; }

 private:
  double sigma_;
  double tau_s_;
  double value_;
};

/// A Gauss-Markov process passed through a first-order low-pass (a second-order Gauss-Markov
/// process): the same metre-level slow wander, but smooth from one 100 ms epoch to the next, as GNSS
/// position biases are (their fix-to-fix change is millimetres on the real segment).
class SmoothGaussMarkov {
 public:
  SmoothGaussMarkov(double sigma, double tau_s, double smoothing_s, RandomStream& rng);
  double step(double dt_s, RandomStream& rng);
  double value() const { return value_; }

 private:
  GaussMarkov driver_;
  double smoothing_s_;
  double value_;
};

}  // namespace gnssguard::synth
