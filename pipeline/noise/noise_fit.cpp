// Fitting the noise model on clean training driving.
#include "noise/noise_fit.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace gnssguard {
namespace {

struct Samples {
  std::vector<double> target;
  std::vector<std::vector<double>> features;
  void add(double y, std::vector<double> x) {
    target.push_back(y);
    features.push_back(std::move(x));
  }
  Eigen::VectorXd fit(const std::string& what) const {
    if (target.size() < 20) {
      throw DataError("", "trusted stretch", fmt::format("expected at least 20 {} samples to fit the noise model, got {}", what, target.size()));
    }
    Eigen::MatrixXd x(static_cast<Eigen::Index>(target.size()), static_cast<Eigen::Index>(features.front().size()));
    for (std::size_t i = 0; i < target.size(); ++i) {
      for (std::size_t c = 0; c < features[i].size(); ++c) x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) = features[i][c];
    }
    return non_negative_least_squares(x, Eigen::Map<const Eigen::VectorXd>(target.data(), static_cast<Eigen::Index>(target.size())));
  }
};

// Along-track residual^2 = 2 white^2 + walk x lag + (scale error x distance)^2.
Samples displacement_samples(const std::vector<DetectorInput>& trusted, const MotionOptions& motion, const NoiseFitOptions& options) {
  Samples samples;
  for (const double lag_s : options.displacement_lags_s) {
    MotionOptions at_lag = motion;
    at_lag.window_s = lag_s;
    for (const DetectorInput& input : trusted) {
      const DisplacementResiduals r = displacement_residuals(input, at_lag);
      for (Eigen::Index i = 0; i < input.fix_count(); ++i) {
        if (!std::isfinite(r.along_m[i]) || !(r.distance_m[i] >= options.min_distance_m)) continue;
        samples.add(r.along_m[i] * r.along_m[i], {2.0, lag_s, r.distance_m[i] * r.distance_m[i]});
      }
    }
  }
  return samples;
}

// Heading residual^2 - both courses' variance = gyro walk^2 x T + (bias error x T)^2 + (scale error x turn)^2.
Samples heading_samples(const std::vector<DetectorInput>& trusted, const MotionOptions& motion, const NoiseModel& position,
                        const NoiseFitOptions& options) {
  Samples samples;
  for (const double window_s : options.heading_windows_s) {
    MotionOptions at_window = motion;
    at_window.window_s = window_s;
    for (const DetectorInput& input : trusted) {
      const HeadingResiduals r = heading_residuals(input, at_window);
      for (Eigen::Index i = 0; i < input.fix_count(); ++i) {
        if (!std::isfinite(r.residual_rad[i])) continue;
        const double start = course_sigma_rad(position, r.start_speed_mps[i], motion.course_baseline_s);
        const double end = course_sigma_rad(position, r.end_speed_mps[i], motion.course_baseline_s);
        samples.add(r.residual_rad[i] * r.residual_rad[i] - start * start - end * end,
                    {window_s, window_s * window_s, r.turn_rad[i] * r.turn_rad[i]});
      }
    }
  }
  return samples;
}

}  // namespace

DetectorInput fix_stretch(const DetectorInput& input, Eigen::Index first, Eigen::Index last) {
  first = std::max<Eigen::Index>(first, 0);
  last = std::min(last, input.fix_count() - 1);
  const Eigen::Index n = std::max<Eigen::Index>(last - first + 1, 0);
  auto part = [&](const Eigen::VectorXd& v) { return v.size() == 0 ? Eigen::VectorXd() : Eigen::VectorXd(v.segment(first, n)); };
  DetectorInput out{part(input.t_boot_s), part(input.dt_s), part(input.lat_deg), part(input.lon_deg), part(input.gnss_step_m),
                    part(input.predicted_step_m), part(input.can_speed_mps), part(input.gyro_down_radps), part(input.steering_deg),
                    std::vector<std::uint8_t>(input.gap.begin() + first, input.gap.begin() + first + n)};
  if (n > 0) out.dt_s[n - 1] = out.gnss_step_m[n - 1] = NAN;  // the stretch's last fix has no step in it
  return out;
}

NoiseFit fit_noise_model(const std::vector<DetectorInput>& trusted, const MotionOptions& motion, const NoiseFitOptions& options,
                         const NoiseModel& prior) {
  NoiseFit fit;
  fit.model = prior;
  const Samples displacement = displacement_samples(trusted, motion, options);
  const Eigen::VectorXd position = displacement.fit("displacement");
  fit.model.position_white_m = std::sqrt(position[0]);
  fit.model.position_walk_m2ps = position[1];
  fit.model.speed_scale_error = std::sqrt(position[2]);
  fit.displacement_samples = displacement.target.size();
  const Samples heading = heading_samples(trusted, motion, fit.model, options);
  const Eigen::VectorXd gyro = heading.fit("heading");
  fit.model.gyro_noise_rad_per_sqrt_s = std::sqrt(gyro[0]);
  fit.model.gyro_bias_error_radps = std::sqrt(gyro[1]);
  fit.model.gyro_scale_error = std::sqrt(gyro[2]);
  fit.heading_samples = heading.target.size();
  return fit;
}

Eigen::VectorXd non_negative_least_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  const Eigen::Index columns = x.cols();
  Eigen::VectorXd best = Eigen::VectorXd::Zero(columns);
  double best_cost = y.squaredNorm();
  for (unsigned mask = 1; mask < (1u << columns); ++mask) {
    std::vector<Eigen::Index> active;
    for (Eigen::Index c = 0; c < columns; ++c) {
      if (mask & (1u << c)) active.push_back(c);
    }
    Eigen::MatrixXd sub(x.rows(), static_cast<Eigen::Index>(active.size()));
    for (std::size_t a = 0; a < active.size(); ++a) sub.col(static_cast<Eigen::Index>(a)) = x.col(active[a]);
    const Eigen::VectorXd b = sub.colPivHouseholderQr().solve(y);
    if ((b.array() < 0).any() || !b.allFinite()) continue;
    const double cost = (sub * b - y).squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      best.setZero();
      for (std::size_t a = 0; a < active.size(); ++a) best[active[a]] = b[static_cast<Eigen::Index>(a)];
    }
  }
  return best;
}

}  // namespace gnssguard
