// A whole drive scored by the library's batch monitor run (what detect records for the monitor).
#include "gnssguard/score_drive.hpp"

#include "api/drive_conversion.hpp"
#include "api/monitor_conversion.hpp"
#include "detection/detectors/monitor/monitor_detector.hpp"
#include "detection/signals/motion_residuals.hpp"

namespace gnssguard::api {

std::vector<MonitorScore> score_drive(const Drive& drive, const MonitorOptions& options) {
  const std::vector<gnssguard::MonitorScore> library =
      run_monitor(to_detector_input(drive), to_library(options), MotionOptions{});
  std::vector<MonitorScore> scores;
  scores.reserve(library.size());
  for (const auto& score : library) scores.push_back(from_library(score));
  return scores;
}

}  // namespace gnssguard::api
