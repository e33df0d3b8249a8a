// Units are spelled in names (speed_mps, accel_forward_mps2): this turns such a suffix into the
// physical unit written to each dataset's `units` attribute.
#pragma once

#include <string>
#include <vector>

namespace gnssguard {

/// "can_speed_mps" -> "m/s", "accel_forward_mps2" -> "m/s^2", "steering_deg" -> "deg", "dt_s" -> "s";
/// a name without a known unit suffix -> "1".
std::string units_from_name(const std::string& name);

/// The units of each name, joined by commas (for a 2-D dataset with one unit per column).
std::string units_from_names(const std::vector<std::string>& names);

}  // namespace gnssguard
