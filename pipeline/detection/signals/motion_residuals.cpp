// Motion residuals: GNSS displacement and course change against dead reckoning, and the gyro-bias
// and speed-scale fits.
#include "detection/signals/motion_residuals.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "geo/haversine.hpp"

namespace gnssguard {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kTimeEpsilonS = 1e-6;

double wrap_deg(double angle_deg) { return std::remainder(angle_deg, 360.0); }

// Time along the GNSS clock (utc_timestamp steps) and the integrated heading, per fix.
struct Timeline {
  Eigen::VectorXd time_s;
  Eigen::VectorXd heading_rad;  // integral of the heading rate from fix 0 (trapezoid)

  double heading_at(double t) const {  // linear interpolation; t within [time_s[0], time_s[n-1]]
    const double* begin = time_s.data();
    const Eigen::Index k = std::max<Eigen::Index>(
        0, std::min<Eigen::Index>(std::upper_bound(begin, begin + time_s.size(), t) - begin - 1,
                                  time_s.size() - 2));
    const double w = (t - time_s[k]) / (time_s[k + 1] - time_s[k]);
    return heading_rad[k] + w * (heading_rad[k + 1] - heading_rad[k]);
  }
};

Timeline make_timeline(const DetectorInput& input, const MotionOptions& options) {
  input.validate("");
  const Eigen::Index n = input.fix_count();
  if (n < 2) throw DataError("", "lat_deg", fmt::format("expected at least 2 fixes, got {}", n));
  const Eigen::VectorXd rate = heading_rate_radps(input, options);
  Timeline line{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    if (!(input.dt_s[k] > 0)) {
      throw DataError("", "dt_s", fmt::format("step {}: expected dt > 0, got {}", k, input.dt_s[k]));
    }
    line.time_s[k + 1] = line.time_s[k] + input.dt_s[k];
    line.heading_rad[k + 1] = line.heading_rad[k] + 0.5 * (rate[k] + rate[k + 1]) * input.dt_s[k];
  }
  return line;
}

// Index of the latest fix at least `span_s` before fix k, or -1.
Eigen::Index fix_before(const Timeline& line, Eigen::Index k, double span_s) {
  Eigen::Index j = k;
  while (j >= 0 && line.time_s[k] - line.time_s[j] < span_s - kTimeEpsilonS) --j;
  return j;
}

struct Course {
  bool valid = false;
  double course_deg = 0.0;
  double mid_time_s = 0.0;  // the course is the mean heading over its baseline: dated at its middle
  double speed_mps = 0.0;   // over the baseline: sets the course's noise
};

Course gnss_course(const DetectorInput& input, const Timeline& line, const MotionOptions& options,
                   Eigen::Index k) {
  const Eigen::Index b = fix_before(line, k, options.course_baseline_s);
  if (b < 0) return {};
  const double span_s = line.time_s[k] - line.time_s[b];
  const double distance_m =
      haversine_distance_m(input.lat_deg[b], input.lon_deg[b], input.lat_deg[k], input.lon_deg[k]);
  if (distance_m < options.min_speed_mps * span_s) return {};
  return {true, initial_bearing_deg(input.lat_deg[b], input.lon_deg[b], input.lat_deg[k], input.lon_deg[k]),
          0.5 * (line.time_s[b] + line.time_s[k]), distance_m / span_s};
}

Eigen::Vector2d gnss_displacement_en(const DetectorInput& input, Eigen::Index j, Eigen::Index i) {
  const double d =
      haversine_distance_m(input.lat_deg[j], input.lon_deg[j], input.lat_deg[i], input.lon_deg[i]);
  const double b =
      initial_bearing_deg(input.lat_deg[j], input.lon_deg[j], input.lat_deg[i], input.lon_deg[i]) /
      kDegPerRad;
  return {d * std::sin(b), d * std::cos(b)};
}

// Dead-reckoned east/north displacement from fix j to i with heading start_rad at time start_time_s.
Eigen::Vector2d dead_reckoned_en(const DetectorInput& input, const Timeline& line,
                                 const MotionOptions& options, Eigen::Index j, Eigen::Index i,
                                 double start_rad, double start_time_s) {
  const double offset_rad = start_rad - line.heading_at(start_time_s);
  Eigen::Vector2d en = Eigen::Vector2d::Zero();
  for (Eigen::Index k = j; k < i; ++k) {
    const double length_m =
        options.speed_scale * 0.5 * (input.can_speed_mps[k] + input.can_speed_mps[k + 1]) * input.dt_s[k];
    const double heading = offset_rad + 0.5 * (line.heading_rad[k] + line.heading_rad[k + 1]);
    en += length_m * Eigen::Vector2d(std::sin(heading), std::cos(heading));
  }
  return en;
}

}  // namespace

Eigen::VectorXd heading_rate_radps(const DetectorInput& input, const MotionOptions& options) {
  if (options.heading_source == HeadingSource::fused)
    return fuse_heading_rate(input, options.heading_fusion, options.speed_scale).rate_radps;
  if (options.heading_source == HeadingSource::gyro && input.has_gyro()) {
    return (input.gyro_down_radps.array() - options.gyro_bias_radps).matrix();
  }
  const SteeringModel& model = options.steering;
  Eigen::VectorXd rate(input.fix_count());
  for (Eigen::Index k = 0; k < rate.size(); ++k) {
    const double road_wheel_rad =
        (input.steering_deg[k] - model.offset_deg) / model.steering_ratio / kDegPerRad;
    rate[k] = -model.gain * options.speed_scale * input.can_speed_mps[k] * std::tan(road_wheel_rad) /
              model.wheelbase_m;
  }
  return rate;
}

DisplacementResiduals displacement_residuals(const DetectorInput& input, const MotionOptions& options) {
  const Timeline line = make_timeline(input, options);
  const Eigen::Index n = input.fix_count();
  DisplacementResiduals out{
      Eigen::VectorXd::Constant(n, NAN), Eigen::VectorXd::Constant(n, NAN),
      Eigen::VectorXd::Constant(n, NAN), Eigen::VectorXd::Constant(n, NAN),
      Eigen::VectorXd::Constant(n, NAN), std::vector<std::uint8_t>(static_cast<std::size_t>(n), 0)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index j = fix_before(line, i, options.window_s);
    if (j < 0) continue;
    const Eigen::Vector2d gnss = gnss_displacement_en(input, j, i);
    const Course start = gnss_course(input, line, options, j);
    out.turn_rad[i] = line.heading_rad[i] - line.heading_rad[j];
    out.speed_change_mps[i] = input.can_speed_mps[i] - input.can_speed_mps[j];
    if (start.valid) {
      const double course_rad = start.course_deg / kDegPerRad;
      const Eigen::Vector2d dead = dead_reckoned_en(input, line, options, j, i, course_rad, start.mid_time_s);
      const Eigen::Vector2d along(std::sin(course_rad), std::cos(course_rad)), cross(along.y(), -along.x());
      out.along_m[i] = (gnss - dead).dot(along);
      out.cross_m[i] = (gnss - dead).dot(cross);
      out.distance_m[i] = dead.norm();
      out.aligned[static_cast<std::size_t>(i)] = 1;
    } else {
      const Eigen::Vector2d dead = dead_reckoned_en(input, line, options, j, i, 0.0, line.time_s[j]);
      out.along_m[i] = gnss.norm() - dead.norm();
      out.cross_m[i] = 0.0;
      out.distance_m[i] = dead.norm();
    }
  }
  return out;
}

HeadingResiduals heading_residuals(const DetectorInput& input, const MotionOptions& options) {
  const Timeline line = make_timeline(input, options);
  const Eigen::Index n = input.fix_count();
  HeadingResiduals out{Eigen::VectorXd::Constant(n, NAN), Eigen::VectorXd::Constant(n, NAN),
                       Eigen::VectorXd::Constant(n, NAN), Eigen::VectorXd::Constant(n, NAN)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index j = fix_before(line, i, options.window_s);
    if (j < 0) continue;
    const Course start = gnss_course(input, line, options, j), end = gnss_course(input, line, options, i);
    if (!start.valid || !end.valid) continue;
    const double yaw_rad = line.heading_at(end.mid_time_s) - line.heading_at(start.mid_time_s);
    out.residual_rad[i] =
        wrap_deg(wrap_deg(end.course_deg - start.course_deg) - yaw_rad * kDegPerRad) / kDegPerRad;
    out.turn_rad[i] = yaw_rad;
    out.start_speed_mps[i] = start.speed_mps;
    out.end_speed_mps[i] = end.speed_mps;
  }
  return out;
}

double estimate_gyro_bias_radps(const DetectorInput& input, const MotionOptions& options, Eigen::Index first,
                                Eigen::Index last) {
  if (!input.has_gyro()) throw DataError("", "gyro_down_radps", "no gyro to estimate a bias for");
  MotionOptions unbiased = options;
  unbiased.gyro_bias_radps = 0.0;
  unbiased.heading_source = HeadingSource::gyro;
  const Timeline line = make_timeline(input, unbiased);
  // Least-squares slope of (integrated gyro - unwrapped GNSS course) against time: the bias. A
  // slope uses every course on the stretch, not just its two noisy ends.
  double sum_t = 0, sum_e = 0, sum_tt = 0, sum_te = 0, count = 0, course_rad = 0;
  Course previous;
  for (Eigen::Index k = std::max<Eigen::Index>(first, 0); k <= std::min(last, input.fix_count() - 1); ++k) {
    const Course c = gnss_course(input, line, unbiased, k);
    if (!c.valid) continue;
    course_rad += previous.valid ? wrap_deg(c.course_deg - previous.course_deg) / kDegPerRad
                                 : c.course_deg / kDegPerRad;
    previous = c;
    const double e = line.heading_at(c.mid_time_s) - course_rad;
    sum_t += c.mid_time_s, sum_e += e, sum_tt += c.mid_time_s * c.mid_time_s, sum_te += c.mid_time_s * e,
        ++count;
  }
  const double spread = count * sum_tt - sum_t * sum_t;
  if (count < 10 || !(spread > count * count * 1.0 / 12.0)) {  // below the spread of 1 s of courses
    throw DataError("", "trusted stretch",
                    fmt::format("fixes {} to {}: expected at least 1 s of moving GNSS course, got {} courses",
                                first, last, count));
  }
  return (count * sum_te - sum_t * sum_e) / spread;
}

double fit_speed_scale(const DetectorInput& input, Eigen::Index first, Eigen::Index last) {
  double gnss_m = 0.0, can_m = 0.0;
  for (Eigen::Index k = std::max<Eigen::Index>(first, 0); k < std::min(last, input.fix_count() - 1); ++k) {
    gnss_m += input.gnss_step_m[k];
    can_m += 0.5 * (input.can_speed_mps[k] + input.can_speed_mps[k + 1]) * input.dt_s[k];
  }
  if (!(can_m > 0)) {
    throw DataError("", "can_speed_mps",
                    fmt::format("fixes {} to {}: expected CAN movement, got {} m", first, last, can_m));
  }
  return gnss_m / can_m;
}

}  // namespace gnssguard
