// Batch runs of the consistency monitor.
#include "detection/detectors/monitor/monitor_detector.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "detection/detectors/monitor/drive_monitor.hpp"
#include "detection/detectors/monitor/drive_noise.hpp"

namespace gnssguard {

MonitorOptions options_for_fused_rate(MonitorOptions options) {
  options.initial_gyro_bias_radps = 0.0;  // the fusion took the gyro's bias out
  return options;
}

double fused_rate_sample_sigma_radps(double sigma_radps, double spacing_s, double error_correlation_s) {
  return spacing_s > 0.0 ? sigma_radps * std::sqrt(2.0 * error_correlation_s / spacing_s) : 0.0;
}

std::vector<MonitorScore> run_monitor(const DetectorInput& input, const MonitorOptions& options,
                                      const MotionOptions& motion) {
  input.validate("");
  MotionOptions raw = motion;
  raw.gyro_bias_radps = 0.0;  // the filter's bias state starts at options.initial_gyro_bias_radps
  Eigen::VectorXd rate, rate_sigma_radps;
  MonitorOptions drive_options = options;
  if (motion.heading_source == HeadingSource::fused) {
    FusedHeadingRate fused = fuse_heading_rate(input, motion.heading_fusion, motion.speed_scale);
    rate = std::move(fused.rate_radps);
    rate_sigma_radps = std::move(fused.sigma_radps);
    drive_options = options_for_fused_rate(options);
  } else {
    rate = heading_rate_radps(input, raw);
  }
  DriveMonitor monitor(
      options_for_drive(drive_options, measure_drive_noise(input)));  // the receiver's grid, per drive
  std::vector<MonitorScore> scores;
  scores.reserve(static_cast<std::size_t>(input.fix_count()));
  double t_s = 0.0;
  for (Eigen::Index i = 0; i < input.fix_count(); ++i) {
    if (i > 0) {
      if (!(input.dt_s[i - 1] > 0))
        throw DataError("", "dt_s",
                        fmt::format("step {}: expected dt > 0, got {}", i - 1, input.dt_s[i - 1]));
      t_s += input.dt_s[i - 1];
    }
    monitor.push_speed(t_s, input.can_speed_mps[i]);
    if (rate_sigma_radps.size() > 0 && std::isfinite(rate_sigma_radps[i])) {
      const double spacing_s = i > 0 ? input.dt_s[i - 1] : (input.fix_count() > 1 ? input.dt_s[0] : 0.0);
      monitor.push_heading_rate(
          t_s, rate[i],
          fused_rate_sample_sigma_radps(rate_sigma_radps[i], spacing_s,
                                        motion.heading_fusion.rate_error_correlation_s));
    } else {
      monitor.push_heading_rate(t_s, rate[i]);
    }
    scores.push_back(monitor.push_fix(t_s, input.lat_deg[i], input.lon_deg[i]));
  }
  return scores;
}

DetectorOutput run_monitor_detector(const DetectorInput& input, const MonitorOptions& options,
                                    const MotionOptions& motion, double threshold) {
  const std::vector<MonitorScore> scores = run_monitor(input, options, motion);
  DetectorOutput output;
  output.residual = Eigen::VectorXd::Constant(input.fix_count(), NAN);
  output.score = Eigen::VectorXd::Constant(input.fix_count(), NAN);
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (scores[i].nis > 0 || scores[i].evaluated) output.residual[k] = scores[i].nis;
    if (scores[i].evaluated) output.score[k] = scores[i].score;
  }
  output.threshold = threshold;
  output.alarm = alarms_above(output.score, threshold);
  return output;
}

}  // namespace gnssguard
