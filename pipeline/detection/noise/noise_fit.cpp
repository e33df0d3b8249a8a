// Fitting the noise model on clean training driving.
#include "detection/noise/noise_fit.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/error.hpp"

namespace gnssguard {
namespace {

// Squared residuals with the terms of their variance, in groups (one per lag or window). Each
// group is weighted by 1 / (its mean square)^2, so the fit matches every lag's variance in
// relative terms instead of letting the long lags, whose variance is largest, decide alone.
// A sample's terms are its group's constants and one term of its own (distance^2 or turn^2), so
// a sample is stored as 17 bytes instead of a vector of its own: a training split of comma2k19's
// size has 5.4 million displacement samples, which took 512 MB as vectors (docs/performance.md).
struct Samples {
  std::vector<std::vector<double>> group_terms;  ///< [group]: the terms before the sample's own
  std::vector<double> target;
  std::vector<double> own_term;
  std::vector<std::uint8_t> group;
  void add(std::size_t g, double y, double term) {
    group.push_back(static_cast<std::uint8_t>(g));
    target.push_back(y);
    own_term.push_back(term);
  }
  std::size_t size() const { return target.size(); }
  /// sqrt of each group's weight 1 / mean^2.
  std::vector<double> group_weights() const {
    std::vector<double> sum(group_terms.size(), 0.0), count(sum.size(), 0.0);
    for (std::size_t i = 0; i < target.size(); ++i) sum[group[i]] += target[i], ++count[group[i]];
    std::vector<double> w(sum.size());
    for (std::size_t g = 0; g < w.size(); ++g) {
      const double mean = sum[g] / count[g];
      w[g] = mean > 0 ? 1.0 / mean : 0.0;
    }
    return w;
  }
  /// Fits and releases the samples: the targets once weighted, the rest after the fit.
  Eigen::VectorXd fit(const std::string& what) && {
    if (target.size() < 20) {
      throw DataError(
          "", "trusted stretch",
          fmt::format("expected at least 20 {} samples to fit the noise model, got {}", what, target.size()));
    }
    const std::vector<double> w = group_weights();
    Eigen::VectorXd y(static_cast<Eigen::Index>(target.size()));
    for (std::size_t i = 0; i < target.size(); ++i) y[static_cast<Eigen::Index>(i)] = w[group[i]] * target[i];
    std::vector<double>().swap(target);
    const std::size_t own = group_terms.front().size();
    // A group's weighted constant terms: the same products the design matrix held in every row.
    std::vector<std::vector<double>> weighted_terms = group_terms;
    for (std::size_t g = 0; g < weighted_terms.size(); ++g) {
      for (double& term : weighted_terms[g]) term = w[g] * term;
    }
    // Column c of the weighted design matrix, written where the fit wants it.
    const auto column = [&](Eigen::Index c, Eigen::Ref<Eigen::VectorXd> out) {
      const auto term = static_cast<std::size_t>(c);
      for (std::size_t i = 0; i < group.size(); ++i) {
        out[static_cast<Eigen::Index>(i)] =
            term == own ? w[group[i]] * own_term[i] : weighted_terms[group[i]][term];
      }
    };
    return non_negative_least_squares_by_columns(static_cast<Eigen::Index>(own + 1), y, column);
  }
};

// Along-track residual^2 = 2 white^2 + walk x lag + (drift x lag)^2 + (scale error x distance)^2.
Samples displacement_samples(const std::vector<DetectorInput>& trusted, const MotionOptions& motion,
                             const NoiseFitOptions& options) {
  Samples samples;
  for (std::size_t g = 0; g < options.displacement_lags_s.size(); ++g) {
    const double lag_s = options.displacement_lags_s[g];
    samples.group_terms.push_back({2.0, lag_s, lag_s * lag_s});
    MotionOptions at_lag = motion;
    at_lag.window_s = lag_s;
    for (const DetectorInput& input : trusted) {
      const DisplacementResiduals r = displacement_residuals(input, at_lag);
      for (Eigen::Index i = 0; i < input.fix_count(); ++i) {
        if (!std::isfinite(r.along_m[i]) || !(r.distance_m[i] >= options.min_distance_m)) continue;
        samples.add(g, r.along_m[i] * r.along_m[i], r.distance_m[i] * r.distance_m[i]);
      }
    }
  }
  return samples;
}

// Heading residual^2 - both courses' variance = gyro walk^2 x T + (bias error x T)^2 + (scale error x
// turn)^2.
Samples heading_samples(const std::vector<DetectorInput>& trusted, const MotionOptions& motion,
                        const NoiseModel& position, const NoiseFitOptions& options) {
  Samples samples;
  for (std::size_t g = 0; g < options.heading_windows_s.size(); ++g) {
    const double window_s = options.heading_windows_s[g];
    samples.group_terms.push_back({window_s, window_s * window_s});
    MotionOptions at_window = motion;
    at_window.window_s = window_s;
    for (const DetectorInput& input : trusted) {
      const HeadingResiduals r = heading_residuals(input, at_window);
      for (Eigen::Index i = 0; i < input.fix_count(); ++i) {
        if (!std::isfinite(r.residual_rad[i])) continue;
        const double start = course_sigma_rad(position, r.start_speed_mps[i], motion.course_baseline_s);
        const double end = course_sigma_rad(position, r.end_speed_mps[i], motion.course_baseline_s);
        samples.add(g, r.residual_rad[i] * r.residual_rad[i] - start * start - end * end,
                    r.turn_rad[i] * r.turn_rad[i]);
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
  auto part = [&](const Eigen::VectorXd& v) {
    return v.size() == 0 ? Eigen::VectorXd() : Eigen::VectorXd(v.segment(first, n));
  };
  DetectorInput out{part(input.t_boot_s),
                    part(input.dt_s),
                    part(input.lat_deg),
                    part(input.lon_deg),
                    part(input.gnss_step_m),
                    part(input.predicted_step_m),
                    part(input.can_speed_mps),
                    part(input.gyro_down_radps),
                    part(input.steering_deg),
                    std::vector<std::uint8_t>(input.gap.begin() + first, input.gap.begin() + first + n),
                    part(input.wheel_speed_rear_left_mps),
                    part(input.wheel_speed_rear_right_mps)};
  if (n > 0) out.dt_s[n - 1] = out.gnss_step_m[n - 1] = NAN;  // the stretch's last fix has no step in it
  return out;
}

NoiseFit fit_noise_model(const std::vector<DetectorInput>& trusted, const MotionOptions& motion,
                         const NoiseFitOptions& options, const NoiseModel& prior) {
  NoiseFit fit;
  fit.model = prior;
  Samples displacement = displacement_samples(trusted, motion, options);
  fit.displacement_samples = displacement.size();
  const Eigen::VectorXd position = std::move(displacement).fit("displacement");
  fit.model.position_white_m = std::sqrt(position[0]);
  fit.model.position_walk_m2ps = position[1];
  fit.model.position_drift_mps = std::sqrt(position[2]);
  fit.model.speed_scale_error = std::sqrt(position[3]);
  displacement = Samples();  // released before the heading samples are collected
  Samples heading = heading_samples(trusted, motion, fit.model, options);
  fit.heading_samples = heading.size();
  const Eigen::VectorXd gyro = std::move(heading).fit("heading");
  fit.model.gyro_noise_rad_per_sqrt_s = std::sqrt(gyro[0]);
  fit.model.gyro_bias_error_radps = std::sqrt(gyro[1]);
  fit.model.gyro_scale_error = std::sqrt(gyro[2]);
  // Fitted on centimetre-clean fixes the position terms would be millimetres: the floors.
  fit.model = at_noise_floor(fit.model);
  return fit;
}

Eigen::VectorXd non_negative_least_squares_by_columns(
    Eigen::Index columns, const Eigen::VectorXd& y,
    const std::function<void(Eigen::Index, Eigen::Ref<Eigen::VectorXd>)>& column) {
  Eigen::VectorXd best = Eigen::VectorXd::Zero(columns);
  double best_cost = y.squaredNorm();
  // One matrix for every active set, decomposed in place and filled again for its cost: the
  // columns of a tall matrix are held once, not three times (the matrix, the set's copy and the
  // decomposition's), with the same arithmetic on the same values.
  Eigen::MatrixXd sub(y.size(), columns);
  const auto fill = [&](const std::vector<Eigen::Index>& active) {
    for (std::size_t a = 0; a < active.size(); ++a) column(active[a], sub.col(static_cast<Eigen::Index>(a)));
  };
  for (unsigned mask = 1; mask < (1u << columns); ++mask) {
    std::vector<Eigen::Index> active;
    for (Eigen::Index c = 0; c < columns; ++c) {
      if (mask & (1u << c)) active.push_back(c);
    }
    Eigen::Ref<Eigen::MatrixXd> set = sub.leftCols(static_cast<Eigen::Index>(active.size()));
    fill(active);
    const Eigen::VectorXd b = Eigen::ColPivHouseholderQR<Eigen::Ref<Eigen::MatrixXd>>(set).solve(y);
    if ((b.array() < 0).any() || !b.allFinite()) continue;
    fill(active);
    const double cost = (set * b - y).squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      best.setZero();
      for (std::size_t a = 0; a < active.size(); ++a) best[active[a]] = b[static_cast<Eigen::Index>(a)];
    }
  }
  return best;
}

Eigen::VectorXd non_negative_least_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  return non_negative_least_squares_by_columns(
      x.cols(), y, [&](Eigen::Index c, Eigen::Ref<Eigen::VectorXd> out) { out = x.col(c); });
}

}  // namespace gnssguard
