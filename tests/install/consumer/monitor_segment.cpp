// monitor_segment SEGMENT_DIR: the consistency monitor of gnssguard's public API on one comma2k19
// segment, both fed sample by sample (StreamingMonitor) and over the whole drive (score_drive).
// Exits 0 when every fix of both has a finite score and the monitor scored most of them.
#include <cmath>
#include <cstddef>
#include <exception>
#include <gnssguard/gnssguard.hpp>
#include <iostream>
#include <vector>

namespace {

// How many scores are finite, and how many evaluated.
struct Tally {
  std::size_t finite = 0, evaluated = 0, alarms = 0;
};

Tally tally(const std::vector<gnssguard::api::MonitorScore>& scores) {
  Tally t;
  for (const auto& score : scores) {
    t.finite += std::isfinite(score.score) && std::isfinite(score.nis) && std::isfinite(score.windowed_nis) &&
                std::isfinite(score.cusum);
    t.evaluated += score.evaluated;
    t.alarms += score.alarm;
  }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: monitor_segment SEGMENT_DIR\n";
    return 2;
  }
  try {
    namespace api = gnssguard::api;
    const api::Drive drive = api::read_segment_drive(argv[1]);
    if (drive.gyro_down_radps.size() != drive.fix_count()) {
      std::cerr << "monitor_segment: " << argv[1] << " has no gyro\n";
      return 1;
    }
    api::MonitorOptions options;
    options.thresholds = api::monitor_thresholds_for_rate(options, 1.0, 10.0);

    // In the car: each sample as it comes, on the GNSS clock.
    api::StreamingMonitor monitor(options);
    std::vector<api::MonitorScore> streamed;
    double t_s = 0.0;
    for (std::size_t i = 0; i < drive.fix_count(); ++i) {
      if (i > 0) t_s += drive.dt_s[i - 1];
      monitor.push_speed(t_s, drive.can_speed_mps[i]);
      monitor.push_heading_rate(t_s, drive.gyro_down_radps[i]);
      streamed.push_back(monitor.push_fix(t_s, drive.lat_deg[i], drive.lon_deg[i]));
    }
    const std::vector<api::MonitorScore> batch = api::score_drive(drive, options);

    const Tally s = tally(streamed), b = tally(batch);
    std::cout << drive.fix_count() << " fixes; streamed: " << s.finite << " finite, " << s.evaluated
              << " evaluated, " << s.alarms << " alarms; score_drive: " << b.finite << " finite, "
              << b.evaluated << " evaluated, " << b.alarms << " alarms\n";
    const std::size_t n = drive.fix_count();
    const bool ok = n > 0 && streamed.size() == n && batch.size() == n && s.finite == n && b.finite == n &&
                    s.evaluated > n / 2 && b.evaluated > n / 2;
    return ok ? 0 : 1;
  } catch (const std::exception& error) {
    std::cerr << "monitor_segment: " << error.what() << "\n";
    return 1;
  }
}
