// Fitting the noise model on trusted (clean training) driving: the position and CAN-scale terms
// from the along-track displacement residual over lags of 0.1-2 s, the gyro terms from the heading
// residual over windows of 0.5-3 s, each by non-negative least squares of the squared residual on
// the terms of its variance (docs/noise-models.md).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "detection/signals/detector_io.hpp"
#include "detection/signals/motion_residuals.hpp"
#include "detection/signals/noise_model.hpp"

namespace gnssguard {

struct NoiseFitOptions {
  std::vector<double> displacement_lags_s = {0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0};
  std::vector<double> heading_windows_s = {0.5, 1.0, 2.0, 3.0};
  double min_distance_m = 1.0;  ///< displacement windows shorter than this (standing) are left out
};

struct NoiseFit {
  NoiseModel model;
  std::size_t displacement_samples = 0;
  std::size_t heading_samples = 0;
};

/// Fixes [first, last] of `input` as a drive of their own (clamped to the input).
DetectorInput fix_stretch(const DetectorInput& input, Eigen::Index first, Eigen::Index last);

/// The model on `trusted` drives with `motion`'s speed scale, gyro bias and steering, the position
/// and gyro noise at or above their floors (at_noise_floor); `prior` supplies standstill_speed_mps.
/// Throws DataError when fewer than 20 samples of either kind exist.
NoiseFit fit_noise_model(const std::vector<DetectorInput>& trusted, const MotionOptions& motion,
                         const NoiseFitOptions& options = {}, const NoiseModel& prior = {});

/// Non-negative least squares min |X b - y| with b >= 0, exactly, for a few columns (every active set).
Eigen::VectorXd non_negative_least_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y);

/// The same with X given column by column: `column(c, out)` writes column c of X (y.size() rows)
/// into `out`, so that a tall X need not be held besides the one matrix the fit decomposes.
Eigen::VectorXd non_negative_least_squares_by_columns(
    Eigen::Index columns, const Eigen::VectorXd& y,
    const std::function<void(Eigen::Index, Eigen::Ref<Eigen::VectorXd>)>& column);

}  // namespace gnssguard
