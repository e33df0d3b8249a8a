// Rear-wheel yaw rate at every fix.
#include "signal/wheel_yaw_rate.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace gnssguard {

Eigen::VectorXd rear_wheel_yaw_rate_radps(const Eigen::VectorXd& left_mps, const Eigen::VectorXd& right_mps,
                                          double track_width_m) {
  if (left_mps.size() != right_mps.size()) {
    throw DataError(
        "", "wheel_speed_rear_right_mps",
        fmt::format("{} rear-right wheel speeds for {} rear-left ones", right_mps.size(), left_mps.size()));
  }
  if (!(track_width_m > 0.0))
    throw NumericError("", "track_width_m", fmt::format("{} m: expected a positive width", track_width_m));
  return (left_mps - right_mps) / track_width_m;
}

}  // namespace gnssguard
