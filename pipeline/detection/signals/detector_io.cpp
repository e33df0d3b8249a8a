// Building the per-fix detector input from aligned sensor data and a (possibly spoofed) track.
#include "detection/signals/detector_io.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "geo/haversine.hpp"

namespace gnssguard {

void DetectorInput::validate(const std::string& source) const {
  const Eigen::Index n = fix_count();
  const std::pair<const char*, Eigen::Index> columns[] = {{"t_boot_s", t_boot_s.size()},
                                                          {"dt_s", dt_s.size()},
                                                          {"lon_deg", lon_deg.size()},
                                                          {"gnss_step_m", gnss_step_m.size()},
                                                          {"can_speed_mps", can_speed_mps.size()},
                                                          {"steering_deg", steering_deg.size()},
                                                          {"gap", static_cast<Eigen::Index>(gap.size())}};
  for (const auto& [name, size] : columns) {
    if (size != n)
      throw DataError(source, name, fmt::format("expected {} values (one per fix), got {}", n, size));
  }
  if (predicted_step_m.size() != 0 && predicted_step_m.size() != n) {
    throw DataError(source, "predicted_step_m",
                    fmt::format("expected {} values or none, got {}", n, predicted_step_m.size()));
  }
  if (gyro_down_radps.size() != 0 && gyro_down_radps.size() != n) {
    throw DataError(source, "gyro_down_radps",
                    fmt::format("expected {} values or none, got {}", n, gyro_down_radps.size()));
  }
  for (const auto& [name, column] : {std::pair<const char*, const Eigen::VectorXd*>{
                                         "wheel_speed_rear_left_mps", &wheel_speed_rear_left_mps},
                                     std::pair<const char*, const Eigen::VectorXd*>{
                                         "wheel_speed_rear_right_mps", &wheel_speed_rear_right_mps}}) {
    if (column->size() != 0 && column->size() != n)
      throw DataError(source, name, fmt::format("expected {} values or none, got {}", n, column->size()));
  }
  if ((wheel_speed_rear_left_mps.size() == 0) != (wheel_speed_rear_right_mps.size() == 0))
    throw DataError(source, "wheel_speed_rear_right_mps", "expected both rear wheel speeds or neither");
}

Eigen::VectorXd gnss_step_distances_m(const Eigen::VectorXd& lat_deg, const Eigen::VectorXd& lon_deg) {
  const Eigen::Index n = lat_deg.size();
  Eigen::VectorXd step = Eigen::VectorXd::Constant(n, NAN);
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    step[i] = haversine_distance_m(lat_deg[i], lon_deg[i], lat_deg[i + 1], lon_deg[i + 1]);
  }
  return step;
}

DetectorInput make_detector_input(const AlignedSegment& sensors, const Eigen::VectorXd& lat_deg,
                                  const Eigen::VectorXd& lon_deg, const Eigen::VectorXd& predicted_step_m) {
  DetectorInput input{sensors.t_boot_s,
                      sensors.dt_s,
                      lat_deg,
                      lon_deg,
                      gnss_step_distances_m(lat_deg, lon_deg),
                      predicted_step_m,
                      sensors.can_speed_mps,
                      sensors.has_gyro() ? sensors.gyro_down_radps : Eigen::VectorXd(),
                      sensors.steering_deg,
                      sensors.gap,
                      sensors.wheel_speed_rear_left_mps,
                      sensors.wheel_speed_rear_right_mps};
  input.validate(sensors.source);
  return input;
}

std::vector<std::uint8_t> alarms_above(const Eigen::VectorXd& score, double threshold) {
  std::vector<std::uint8_t> alarm(score.size(), 0);
  for (Eigen::Index i = 0; i < score.size(); ++i) alarm[i] = score[i] > threshold;
  return alarm;
}

}  // namespace gnssguard
