// The public streaming monitor over the library's DriveMonitor (the bank that chooses the drive's
// heading-rate noise, then the consistency monitor it chose), and the translation of its values.
#include "gnssguard/monitor.hpp"

#include "api/monitor_conversion.hpp"
#include "detection/detectors/monitor/drive_monitor.hpp"
#include "detection/thresholds/monitor_thresholds.hpp"

namespace gnssguard::api {
namespace {

// Field by field in both directions, so that a public value holds exactly the library's.
template <typename From, typename To>
void copy_noise(const From& from, To& to) {
  to.position_white_m = from.position_white_m;
  to.position_walk_m2ps = from.position_walk_m2ps;
  to.position_drift_mps = from.position_drift_mps;
  to.speed_scale_error = from.speed_scale_error;
  to.gyro_noise_rad_per_sqrt_s = from.gyro_noise_rad_per_sqrt_s;
  to.gyro_bias_error_radps = from.gyro_bias_error_radps;
  to.gyro_scale_error = from.gyro_scale_error;
  to.timing_error_s = from.timing_error_s;
  to.hold_release_m = from.hold_release_m;
  to.standstill_speed_mps = from.standstill_speed_mps;
}

template <typename From, typename To>
void copy_options(const From& from, To& to) {
  copy_noise(from.noise, to.noise);
  to.initial_speed_scale = from.initial_speed_scale;
  to.initial_gyro_bias_radps = from.initial_gyro_bias_radps;
  to.initial_heading_sigma_rad = from.initial_heading_sigma_rad;
  to.speed_scale_prior_sigma = from.speed_scale_prior_sigma;
  to.gyro_bias_prior_sigma_radps = from.gyro_bias_prior_sigma_radps;
  to.gyro_scale_prior_sigma = from.gyro_scale_prior_sigma;
  to.can_latency_prior_sigma_s = from.can_latency_prior_sigma_s;
  to.speed_scale_walk_per_sqrt_s = from.speed_scale_walk_per_sqrt_s;
  to.gyro_bias_walk_radps_per_sqrt_s = from.gyro_bias_walk_radps_per_sqrt_s;
  to.gyro_scale_walk_per_sqrt_s = from.gyro_scale_walk_per_sqrt_s;
  to.gyro_wobble_radps = from.gyro_wobble_radps;
  to.gyro_wobble_correlation_s = from.gyro_wobble_correlation_s;
  to.gyro_scale_correlation_s = from.gyro_scale_correlation_s;
  to.gnss_error_rate_correlation_s = from.gnss_error_rate_correlation_s;
  to.course_baseline_m = from.course_baseline_m;
  to.unmoved_fix_slack_m = from.unmoved_fix_slack_m;
  to.nis_window_fixes = from.nis_window_fixes;
  to.cusum_drift_k = from.cusum_drift_k;
  to.standstill_position_sigma_m = from.standstill_position_sigma_m;
  to.warmup_fixes = from.warmup_fixes;
  to.gyro_wobble_candidates_radps = from.gyro_wobble_candidates_radps;
  to.gyro_wobble_correlation_candidates_s = from.gyro_wobble_correlation_candidates_s;
  to.gyro_scale_error_candidates = from.gyro_scale_error_candidates;
  to.noise_selection_fixes = from.noise_selection_fixes;
  to.thresholds.windowed_nis = from.thresholds.windowed_nis;
  to.thresholds.cusum = from.thresholds.cusum;
}

}  // namespace

// The defaults are the library's own, not a second copy of them.
NoiseModel::NoiseModel() { copy_noise(gnssguard::NoiseModel{}, *this); }

MonitorOptions::MonitorOptions() { copy_options(gnssguard::MonitorOptions{}, *this); }

gnssguard::NoiseModel to_library(const NoiseModel& noise) {
  gnssguard::NoiseModel model;
  copy_noise(noise, model);
  return model;
}

NoiseModel from_library(const gnssguard::NoiseModel& model) {
  NoiseModel noise;
  copy_noise(model, noise);
  return noise;
}

gnssguard::MonitorOptions to_library(const MonitorOptions& options) {
  gnssguard::MonitorOptions library;
  copy_options(options, library);
  return library;
}

MonitorOptions from_library(const gnssguard::MonitorOptions& library) {
  MonitorOptions options;
  copy_options(library, options);
  return options;
}

MonitorScore from_library(const gnssguard::MonitorScore& library) {
  MonitorScore score;
  score.evaluated = library.evaluated;
  score.nis = library.nis;
  score.log_likelihood = library.log_likelihood;
  score.whitened_along = library.whitened[0];
  score.whitened_cross = library.whitened[1];
  score.windowed_nis = library.windowed_nis;
  score.cusum = library.cusum;
  score.score = library.score;
  score.alarm = library.alarm;
  return score;
}

MonitorThresholds monitor_thresholds_for_rate(const MonitorOptions& options, double false_alarms_per_hour,
                                              double fix_rate_hz) {
  const gnssguard::MonitorThresholds library =
      gnssguard::monitor_thresholds_for_rate(to_library(options), false_alarms_per_hour, fix_rate_hz);
  return {library.windowed_nis, library.cusum};
}

struct StreamingMonitor::State {
  gnssguard::DriveMonitor monitor;
};

StreamingMonitor::StreamingMonitor(const MonitorOptions& options)
    : state_(std::make_unique<State>(State{gnssguard::DriveMonitor(to_library(options))})) {}
StreamingMonitor::~StreamingMonitor() = default;
StreamingMonitor::StreamingMonitor(StreamingMonitor&&) noexcept = default;
StreamingMonitor& StreamingMonitor::operator=(StreamingMonitor&&) noexcept = default;

void StreamingMonitor::push_speed(double t_s, double can_speed_mps) {
  state_->monitor.push_speed(t_s, can_speed_mps);
}

void StreamingMonitor::push_heading_rate(double t_s, double heading_rate_radps) {
  state_->monitor.push_heading_rate(t_s, heading_rate_radps);
}

MonitorScore StreamingMonitor::push_fix(double t_s, double lat_deg, double lon_deg) {
  return from_library(state_->monitor.push_fix(t_s, lat_deg, lon_deg));
}

}  // namespace gnssguard::api
