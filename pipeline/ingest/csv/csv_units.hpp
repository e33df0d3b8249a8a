// The units a CSV column may be written in, and the factor that turns each into the unit ingest
// stores (m/s, deg, m/s^2, rad/s, m): comma2k19's units, so later stages see no difference.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gnssguard {

/// What a column measures; each has one stored unit.
enum class Quantity {
  speed,         ///< stored in m/s; written as mph, km/h, m/s
  angle,         ///< stored in deg; written as deg, rad
  acceleration,  ///< stored in m/s^2; written as g, m/s^2
  angular_rate,  ///< stored in rad/s; written as rad/s, deg/s
  length,        ///< stored in m; written as m, ft
  ratio,         ///< stored as is (a unit vector's component, e.g. a gravity column in g); written as 1, g
};

/// The manifest's unit names for `quantity`.
const std::vector<std::string>& unit_names(Quantity quantity);

/// The stored unit of `quantity` ("m/s", "deg", ...).
std::string stored_unit(Quantity quantity);

/// Stored value per unit of `unit` (mph -> 0.44704); nullopt when `unit` is not one of unit_names(quantity).
std::optional<double> unit_factor(Quantity quantity, std::string_view unit);

/// The unit a header writes in parentheses at its end ("Speed (MPH)", "locationCourse(°)",
/// "Latitude / Y Position (Degrees)"), spelled as the manifest spells it ("mph", "deg"); empty
/// when the header has no parenthesis. Unknown spellings are returned as written, lower-cased.
std::string unit_in_header(std::string_view header);

}  // namespace gnssguard
