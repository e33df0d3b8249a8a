// The consistency monitor of one drive, with the drive's own heading-rate noise: a gyro differs
// from car to car far more than GNSS receivers do (a dashboard phone's heading rate is ten times
// noisier than comma's IMU, and its scale wanders), so the noise fitted on the training car cannot
// serve every car. For its first noise_selection_fixes updates the drive runs a bank of filters,
// one per candidate noise (multiple-model adaptive estimation, Magill 1965), and keeps the one whose
// innovations are the most likely over its first updates while moving (a standing car says nothing
// of its gyro); meanwhile the noisiest candidate scores. From the 50th such update on, candidates
// 30 nats below the best are dropped (multiple-model pruning), which is most of the bank's cost. The choice
// is made once, at the start of the drive: a spoofer who takes over later cannot buy himself a noisier model.
#pragma once

#include <vector>

#include "detection/detectors/monitor/consistency_monitor.hpp"

namespace gnssguard {

class DriveMonitor {
 public:
  explicit DriveMonitor(const MonitorOptions& options);

  void push_speed(double t_s, double can_speed_mps);
  void push_heading_rate(double t_s, double heading_rate_radps);
  void push_heading_rate(double t_s, double heading_rate_radps, double sigma_radps);
  MonitorScore push_fix(double t_s, double lat_deg, double lon_deg);

  /// The filters still in the running: every candidate until the choice, then the chosen one (and
  /// the noisiest, until the chosen one scores).
  std::size_t candidate_count() const { return bank_.size(); }
  /// The options of the filter in use (the first candidate, the fitted noise, before the choice).
  const MonitorOptions& chosen_options() const { return candidate_options_[chosen_]; }
  const ConsistencyMonitor& chosen() const { return bank_.front(); }

 private:
  std::vector<MonitorOptions> candidate_options_;
  std::vector<ConsistencyMonitor> bank_;
  std::vector<double> log_likelihood_;
  std::vector<char> active_;  // candidates not yet pruned (all until kFirstPruneUpdates moving updates)
  static constexpr int kFirstPruneUpdates = 50, kPruneEveryUpdates = 25;
  static constexpr double kPruneMargin = 30.0;  // nats of summed log-likelihood below the best
  bool active(std::size_t k) const { return chosen_made_ || active_[k]; }
  std::size_t best_active() const;
  void prune();
  std::size_t chosen_ = 0;
  bool chosen_made_ = false;
  int moving_updates_ = 0;
  double last_speed_mps_ = 0.0;
  std::size_t candidates_per_wobble_ = 1;  // candidates per wobble level (the inner loops)
  int selection_fixes_ = 0;
  int warmup_fixes_ = 0;
  double standstill_speed_mps_ = 0.0;
};

/// Every (wobble, its correlation, gyro scale error) of the candidates at or above the given values,
/// wobble outermost and the given values first; none scores until the bank chooses it.
std::vector<MonitorOptions> heading_noise_candidates(const MonitorOptions& options);

}  // namespace gnssguard
