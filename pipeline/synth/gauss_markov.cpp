// The Gauss-Markov processes used by the synthetic sensor models.
#include "synth/gauss_markov.hpp"

#include <cmath>

namespace gnssguard::synth {

GaussMarkov::GaussMarkov(double sigma, double tau_s, RandomStream& rng)
    : sigma_(sigma), tau_s_(tau_s), value_(sigma * rng.normal()) {}

double GaussMarkov::step(double dt_s, RandomStream& rng) {
  const double phi = std::exp(-dt_s / tau_s_);
  value_ = phi * value_ + sigma_ * std::sqrt(1.0 - phi * phi) * rng.normal();
  return value_;
}

SmoothGaussMarkov::SmoothGaussMarkov(double sigma, double tau_s, double smoothing_s, RandomStream& rng)
    : driver_(sigma, tau_s, rng), smoothing_s_(smoothing_s), value_(driver_.value()) {}

double SmoothGaussMarkov::step(double dt_s, RandomStream& rng) {
  const double target = driver_.step(dt_s, rng);
  value_ += (target - value_) * (1.0 - std::exp(-dt_s / smoothing_s_));
  return value_;
}

}  // namespace gnssguard::synth
