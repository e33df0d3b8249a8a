// gnssguard's public API: scoring a whole drive with the consistency monitor, as gnssguard's
// detect stage does (the same scores a monitor in the car would have raised, fix by fix).
#pragma once

#include <vector>

#include "gnssguard/drive.hpp"
#include "gnssguard/monitor.hpp"

namespace gnssguard::api {

/// The monitor's score at every fix of `drive`: CAN speed and the heading rate (the gyro, or the
/// steering bicycle model without one) pushed at each fix's GNSS time, then the fix. The GNSS
/// receiver's quantisation is measured on the drive itself. Throws naming the drive's source for
/// series of different lengths or a step of dt <= 0.
std::vector<MonitorScore> score_drive(const Drive& drive, const MonitorOptions& options);

}  // namespace gnssguard::api
