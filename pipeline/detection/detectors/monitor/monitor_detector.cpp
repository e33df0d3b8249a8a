// Batch runs of the consistency monitor.
#include "detection/detectors/monitor/monitor_detector.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "detection/detectors/monitor/drive_monitor.hpp"
#include "detection/detectors/monitor/drive_noise.hpp"

namespace gnssguard {

std::vector<MonitorScore> run_monitor(const DetectorInput& input, const MonitorOptions& options,
                                      const MotionOptions& motion) {
  input.validate("");
  MotionOptions raw = motion;
  raw.gyro_bias_radps = 0.0;  // the filter's bias state starts at options.initial_gyro_bias_radps
  const Eigen::VectorXd rate = heading_rate_radps(input, raw);
  DriveMonitor monitor(
      options_for_drive(options, measure_drive_noise(input)));  // the receiver's grid, per drive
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
