// A bank of consistency monitors that keeps the most likely one after the drive's first updates.
#include "detection/detectors/monitor/drive_monitor.hpp"

#include <algorithm>
#include <iterator>
#include <limits>

namespace gnssguard {
namespace {

std::vector<double> at_or_above(double fitted, const std::vector<double>& candidates) {
  std::vector<double> values{fitted};
  for (double c : candidates) {
    if (c > fitted) values.push_back(c);
  }
  return values;
}

}  // namespace

std::size_t DriveMonitor::best_active() const {
  std::size_t best = bank_.size() - 1;  // the noisiest is never pruned
  for (std::size_t k = 0; k < bank_.size(); ++k)
    if (active(k) && log_likelihood_[k] > log_likelihood_[best]) best = k;
  return best;
}

void DriveMonitor::prune() {
  // Multiple-model pruning: a candidate kPruneMargin below the best is e^-30 as likely and does not
  // come back in the updates left. Kept: those within it, the next wobble level above each (the
  // overbound the choice takes) and the noisiest (which scores).
  const double best = log_likelihood_[best_active()];
  std::vector<char> within(bank_.size(), 0);
  for (std::size_t k = 0; k < bank_.size(); ++k)
    within[k] = active(k) && log_likelihood_[k] >= best - kPruneMargin;
  for (std::size_t k = 0; k + 1 < bank_.size(); ++k) {
    const bool below_kept = k >= candidates_per_wobble_ && within[k - candidates_per_wobble_];
    active_[k] = within[k] || below_kept;
  }
}

std::vector<MonitorOptions> heading_noise_candidates(const MonitorOptions& options) {
  std::vector<double> correlations = options.gyro_wobble_correlation_candidates_s;
  if (correlations.empty()) correlations.push_back(options.gyro_wobble_correlation_s);
  std::vector<MonitorOptions> candidates;
  for (double wobble : at_or_above(options.gyro_wobble_radps, options.gyro_wobble_candidates_radps)) {
    for (double correlation : correlations) {
      for (double scale : at_or_above(options.noise.gyro_scale_error, options.gyro_scale_error_candidates)) {
        MonitorOptions candidate = options;
        candidate.gyro_wobble_radps = wobble;
        candidate.gyro_wobble_correlation_s = correlation;
        candidate.noise.gyro_scale_error = scale;
        candidate.warmup_fixes = std::numeric_limits<int>::max();  // until chosen
        candidates.push_back(std::move(candidate));
      }
    }
  }
  return candidates;
}

DriveMonitor::DriveMonitor(const MonitorOptions& options)
    : candidate_options_(heading_noise_candidates(options)),
      selection_fixes_(options.noise_selection_fixes),
      warmup_fixes_(options.warmup_fixes),
      standstill_speed_mps_(options.noise.standstill_speed_mps) {
  // The candidates sharing the first wobble level: the stride from one level to the next.
  const double first_wobble = candidate_options_.front().gyro_wobble_radps;
  candidates_per_wobble_ = static_cast<std::size_t>(
      std::count_if(candidate_options_.begin(), candidate_options_.end(),
                    [&](const MonitorOptions& c) { return c.gyro_wobble_radps == first_wobble; }));
  bank_.reserve(candidate_options_.size());
  for (const MonitorOptions& candidate : candidate_options_) bank_.emplace_back(candidate);
  log_likelihood_.assign(bank_.size(), 0.0);
  active_.assign(bank_.size(), 1);
  // The noisiest candidate scores from the start, so a spoofer who takes over before the choice
  // (a drive that begins standing gives the bank nothing to choose by) meets the most tolerant
  // model, not a blind one; with one candidate there is nothing to choose.
  bank_.back().start_scoring_after(warmup_fixes_);
}

void DriveMonitor::push_speed(double t_s, double can_speed_mps) {
  last_speed_mps_ = can_speed_mps;
  for (std::size_t k = 0; k < bank_.size(); ++k)
    if (active(k)) bank_[k].push_speed(t_s, can_speed_mps);
}

void DriveMonitor::push_heading_rate(double t_s, double heading_rate_radps) {
  for (std::size_t k = 0; k < bank_.size(); ++k)
    if (active(k)) bank_[k].push_heading_rate(t_s, heading_rate_radps);
}

void DriveMonitor::push_heading_rate(double t_s, double heading_rate_radps, double sigma_radps) {
  for (std::size_t k = 0; k < bank_.size(); ++k)
    if (active(k)) bank_[k].push_heading_rate(t_s, heading_rate_radps, sigma_radps);
}

MonitorScore DriveMonitor::push_fix(double t_s, double lat_deg, double lon_deg) {
  if (bank_.size() == 1) return bank_.front().push_fix(t_s, lat_deg, lon_deg);
  if (chosen_made_) {  // the chosen filter and the noisiest, until the chosen one scores
    const MonitorScore chosen = bank_.front().push_fix(t_s, lat_deg, lon_deg);
    const MonitorScore noisiest = bank_.back().push_fix(t_s, lat_deg, lon_deg);
    if (!chosen.evaluated) return noisiest;
    bank_.pop_back();
    return chosen;
  }
  MonitorScore noisiest;
  bool updated = false;
  for (std::size_t k = 0; k < bank_.size(); ++k) {
    if (!active(k)) continue;
    const MonitorScore s = bank_[k].push_fix(t_s, lat_deg, lon_deg);
    updated = updated || s.log_likelihood != 0.0;
    if (last_speed_mps_ >= standstill_speed_mps_) log_likelihood_[k] += s.log_likelihood;
    if (k + 1 == bank_.size()) noisiest = s;
  }
  const bool moving_update = updated && last_speed_mps_ >= standstill_speed_mps_;
  if (moving_update) ++moving_updates_;
  if (moving_update && moving_updates_ < selection_fixes_ && moving_updates_ >= kFirstPruneUpdates &&
      moving_updates_ % kPruneEveryUpdates == 0)
    prune();
  if (moving_update && moving_updates_ >= selection_fixes_) {
    chosen_ = best_active();
    // Overbound, as integrity monitors do: the next larger wobble than the most likely one, since
    // 15 s of driving leaves the choice uncertain by a grid step either way.
    if (chosen_ + candidates_per_wobble_ < bank_.size()) chosen_ += candidates_per_wobble_;
    chosen_made_ = true;
    ConsistencyMonitor kept = bank_[chosen_];
    ConsistencyMonitor last = bank_.back();
    const bool kept_is_last = chosen_ + 1 == bank_.size();
    bank_.clear();
    bank_.push_back(std::move(kept));
    if (!kept_is_last) {
      bank_.front().start_scoring_after(warmup_fixes_);
      bank_.push_back(std::move(last));
    }
  }
  return noisiest;  // before the choice, the noisiest candidate's score
}

}  // namespace gnssguard
