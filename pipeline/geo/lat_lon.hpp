// The one latitude/longitude pair of the tool: route vertices, fake fixes, great-circle results, and
// (with a height, as Geodetic in geo/enu.hpp) WGS-84 positions.
#pragma once

namespace gnssguard {

/// A horizontal position, degrees: latitude north, longitude east. Functions that produce one say
/// how they wrap the longitude.
struct LatLonDeg {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

}  // namespace gnssguard
