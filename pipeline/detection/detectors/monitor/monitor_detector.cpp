// Batch runs of the consistency monitor.
#include "detection/detectors/monitor/monitor_detector.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "detection/detectors/monitor/drive_monitor.hpp"
#include "detection/detectors/monitor/drive_noise.hpp"

namespace gnssguard {

double typical_fused_sigma_radps(const FusedHeadingRate& fused, const DetectorInput& input,
                                 double standstill_speed_mps) {
  std::vector<double> moving;
  for (Eigen::Index i = 0; i < input.fix_count(); ++i) {
    if (input.can_speed_mps[i] >= standstill_speed_mps && std::isfinite(fused.sigma_radps[i]))
      moving.push_back(fused.sigma_radps[i]);
  }
  if (moving.empty()) return fused.sigma_radps.size() > 0 ? fused.sigma_radps.maxCoeff() : 0.0;
  const auto middle = moving.begin() + static_cast<std::ptrdiff_t>(moving.size() / 2);
  std::nth_element(moving.begin(), middle, moving.end());
  return *middle;
}

MonitorOptions options_for_fused_rate(MonitorOptions options, double fused_sigma_radps) {
  options.initial_gyro_bias_radps = 0.0;  // the fusion took the gyro's bias out
  options.gyro_wobble_radps = std::min(options.gyro_wobble_radps, fused_sigma_radps);
  options.gyro_wobble_candidates_radps.push_back(fused_sigma_radps);
  std::sort(options.gyro_wobble_candidates_radps.begin(), options.gyro_wobble_candidates_radps.end());
  return options;
}

std::vector<MonitorScore> run_monitor(const DetectorInput& input, const MonitorOptions& options,
                                      const MotionOptions& motion) {
  input.validate("");
  MotionOptions raw = motion;
  raw.gyro_bias_radps = 0.0;  // the filter's bias state starts at options.initial_gyro_bias_radps
  Eigen::VectorXd rate;
  MonitorOptions drive_options = options;
  if (motion.heading_source == HeadingSource::fused) {
    const FusedHeadingRate fused = fuse_heading_rate(input, motion.heading_fusion, motion.speed_scale);
    rate = fused.rate_radps;
    drive_options = options_for_fused_rate(
        options, typical_fused_sigma_radps(fused, input, options.noise.standstill_speed_mps));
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
    monitor.push_heading_rate(t_s, rate[i]);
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
