// The side-by-side Markdown table of segment statistics (real versus synthetic).
#include <fmt/format.h>

#include <functional>

#include "synth/calibration.hpp"

namespace gnssguard::synth {
namespace {

using Getter = std::function<std::string(const SegmentStatistics&)>;

std::string timing_text(const StreamTiming& t) {
  return fmt::format("{:.2f} Hz; dt {:.1f}/{:.1f}/{:.1f} ms (sd {:.1f})", t.rate_hz, t.dt_min_s * 1e3,
                     t.dt_median_s * 1e3, t.dt_max_s * 1e3, t.dt_std_s * 1e3);
}

std::string error_text(const ErrorSummary& e, double scale, const char* unit) {
  return fmt::format("{:+.1f} / {:.1f} / {:.1f} / {:.1f} {}", e.mean * scale, e.abs_mean * scale,
                     e.p99 * scale, e.max * scale, unit);
}

std::string triple(const std::vector<double>& v, const char* format) {
  if (v.size() < 3) return "-";
  return fmt::format(fmt::runtime(format), v[0], v[1], v[2]);
}

const std::vector<std::pair<std::string, Getter>>& rows() {
  static const std::vector<std::pair<std::string, Getter>> table = {
      {"u-blox rate; dt min/median/max of log t", [](auto& s) { return timing_text(s.gnss); }},
      {"dropped epochs (utc step 200 ms)",
       [](auto& s) { return fmt::format("{:.1f} %", 100 * s.dropped_epoch_fraction); }},
      {"log t minus fix time (frame clock), mean / sd",
       [](auto& s) {
         return fmt::format("{:.1f} / {:.1f} ms", s.gnss_log_lag_mean_s * 1e3, s.gnss_log_lag_std_s * 1e3);
       }},
      {"step error, truth at fix UTC: mean / abs mean / p99 / max",
       [](auto& s) { return error_text(s.step_error_utc_m, 100, "cm"); }},
      {"step error, truth at log t: mean / abs mean / p99 / max",
       [](auto& s) { return error_text(s.step_error_log_time_m, 100, "cm"); }},
      {"horizontal error vs truth: mean / abs / p99 / max",
       [](auto& s) { return error_text(s.horizontal_error_m, 1, "m"); }},
      {"GNSS speed min..max",
       [](auto& s) { return fmt::format("{:.1f}..{:.1f} m/s", s.gnss_speed_min_mps, s.gnss_speed_max_mps); }},
      {"GNSS step min..max",
       [](auto& s) { return fmt::format("{:.2f}..{:.2f} m", s.gnss_step_min_m, s.gnss_step_max_m); }},
      {"CAN speed rate; dt", [](auto& s) { return timing_text(s.can_speed); }},
      {"CAN steering rate; dt", [](auto& s) { return timing_text(s.steering); }},
      {"CAN / GNSS speed ratio", [](auto& s) { return fmt::format("{:.4f}", s.can_gnss_speed_ratio); }},
      {"CAN speed noise (sd minus 21-sample mean)",
       [](auto& s) { return fmt::format("{:.4f} m/s", s.can_speed_noise_mps); }},
      {"steering noise (same)", [](auto& s) { return fmt::format("{:.3f} deg", s.steering_noise_deg); }},
      {"IMU rate; dt", [](auto& s) { return timing_text(s.accelerometer); }},
      {"accelerometer mean F/R/D",
       [](auto& s) { return triple(s.accel_mean_mps2, "{:.2f} / {:.2f} / {:.2f} m/s2"); }},
      {"accelerometer noise F/R/D",
       [](auto& s) { return triple(s.accel_noise_mps2, "{:.2f} / {:.2f} / {:.2f} m/s2"); }},
      {"gyro mean F/R/D",
       [](auto& s) { return triple(s.gyro_mean_radps, "{:.5f} / {:.5f} / {:.5f} rad/s"); }},
      {"gyro noise F/R/D",
       [](auto& s) { return triple(s.gyro_noise_radps, "{:.4f} / {:.4f} / {:.4f} rad/s"); }},
      {"corr(-gyro down, truth yaw rate), 1 s",
       [](auto& s) { return fmt::format("{:.2f}", s.yaw_rate_gyro_correlation); }},
      {"global_pose rate; dt", [](auto& s) { return timing_text(s.pose); }},
  };
  return table;
}

}  // namespace

std::string format_statistics_table(const std::vector<std::string>& names,
                                    const std::vector<SegmentStatistics>& statistics) {
  std::string text = "| statistic |";
  std::string rule = "|---|";
  for (const auto& name : names) {
    text += fmt::format(" {} |", name);
    rule += "---|";
  }
  text += fmt::format("\n{}\n", rule);
  for (const auto& [label, getter] : rows()) {
    text += fmt::format("| {} |", label);
    for (const auto& s : statistics) text += fmt::format(" {} |", getter(s));
    text += "\n";
  }
  return text;
}

}  // namespace gnssguard::synth
