// Cost per GNSS fix of the consistency monitor's streaming API (target: under 2 us): a 10 Hz
// drive on a weaving road, pushed fix by fix, with one CAN and one gyro sample per fix (detect's
// batch run) or with the real segment's rates (about 9 CAN and 10 gyro samples per fix); one
// filter (ConsistencyMonitor) and the drive's monitor that detect runs (DriveMonitor: a bank of
// filters for the first 150 moving updates, then one), over a 10-minute drive.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "detection/detectors/monitor/consistency_monitor.hpp"
#include "detection/detectors/monitor/drive_monitor.hpp"
#include "detection/thresholds/monitor_thresholds.hpp"
#include "geo/enu.hpp"

namespace {

struct Drive {
  std::vector<double> t_s, lat_deg, lon_deg;
};

Drive weaving_drive(int fixes) {
  const gnssguard::EnuFrame frame(gnssguard::Geodetic{{37.4, -122.1}, 0.0});
  Drive drive;
  double east = 0.0, north = 0.0, heading = 0.3;
  for (int i = 0; i < fixes; ++i) {
    const double t = 0.1 * i;
    const gnssguard::Geodetic fix = frame.geodetic_from_enu({east, north, 0.0});
    drive.t_s.push_back(t);
    drive.lat_deg.push_back(fix.lat_deg);
    drive.lon_deg.push_back(fix.lon_deg);
    east += 1.2 * std::sin(heading);
    north += 1.2 * std::cos(heading);
    heading += 0.1 * 0.15 * std::sin(2.0 * M_PI * t / 40.0);
  }
  return drive;
}

double yaw_rate(double t) { return 0.15 * std::sin(2.0 * M_PI * t / 40.0); }

template <class Monitor>
void BM_MonitorPerFix(benchmark::State& state) {
  const int samples_per_fix = static_cast<int>(state.range(0));
  constexpr int kFixes = 6000;
  const Drive drive = weaving_drive(kFixes);
  gnssguard::MonitorOptions options;
  options.thresholds = gnssguard::monitor_thresholds_for_rate(options, 1.0, 10.0);
  double alarms = 0.0;
  for (auto _ : state) {
    Monitor monitor(options);
    for (int i = 0; i < kFixes; ++i) {
      const double t = drive.t_s[static_cast<std::size_t>(i)];
      for (int k = samples_per_fix - 1; k >= 0; --k) {
        const double ts = t - 0.1 * k / samples_per_fix;
        monitor.push_speed(ts, 12.0);
        monitor.push_heading_rate(ts, yaw_rate(ts));
      }
      alarms += monitor
                    .push_fix(t, drive.lat_deg[static_cast<std::size_t>(i)],
                              drive.lon_deg[static_cast<std::size_t>(i)])
                    .alarm;
    }
  }
  benchmark::DoNotOptimize(alarms);
  state.SetItemsProcessed(state.iterations() * kFixes);
  // CPU seconds per fix (shown with an SI prefix: 300n = 0.3 us).
  state.counters["s_per_fix"] =
      benchmark::Counter(kFixes, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_TEMPLATE(BM_MonitorPerFix, gnssguard::ConsistencyMonitor)
    ->Arg(1)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_MonitorPerFix, gnssguard::DriveMonitor)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
