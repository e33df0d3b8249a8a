// Great-circle distance, bearing and destination on a sphere (see haversine.hpp for sources).
#include "geo/haversine.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gnssguard {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

double hav(double angle_rad) {
  const double s = std::sin(angle_rad / 2.0);
  return s * s;
}

// Wraps degrees to [0, 360).
double wrap_360(double deg) {
  const double wrapped = std::fmod(deg, 360.0);
  return wrapped < 0.0 ? wrapped + 360.0 : (wrapped >= 360.0 ? 0.0 : wrapped);
}

}  // namespace

double haversine_distance_m(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg,
                            double earth_radius_m) {
  const double lat1 = lat1_deg * kRadPerDeg;
  const double lat2 = lat2_deg * kRadPerDeg;
  const double a =
      hav(lat2 - lat1) + std::cos(lat1) * std::cos(lat2) * hav((lon2_deg - lon1_deg) * kRadPerDeg);
  // Rounding can push a a hair above 1 for antipodal points; asin would return NaN.
  return 2.0 * earth_radius_m * std::asin(std::min(1.0, std::sqrt(a)));
}

double initial_bearing_deg(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg) {
  const double lat1 = lat1_deg * kRadPerDeg;
  const double lat2 = lat2_deg * kRadPerDeg;
  const double dlon = (lon2_deg - lon1_deg) * kRadPerDeg;
  const double y = std::sin(dlon) * std::cos(lat2);
  const double x = std::cos(lat1) * std::sin(lat2) - std::sin(lat1) * std::cos(lat2) * std::cos(dlon);
  if (x == 0.0 && y == 0.0) return 0.0;
  return wrap_360(std::atan2(y, x) / kRadPerDeg);
}

LatLonDeg destination_point(double lat_deg, double lon_deg, double bearing_deg, double distance_m,
                            double earth_radius_m) {
  const double lat1 = lat_deg * kRadPerDeg;
  const double bearing = bearing_deg * kRadPerDeg;
  const double delta = distance_m / earth_radius_m;  // angular distance, rad
  const double sin_lat2 =
      std::sin(lat1) * std::cos(delta) + std::cos(lat1) * std::sin(delta) * std::cos(bearing);
  const double lat2 = std::asin(std::clamp(sin_lat2, -1.0, 1.0));
  const double dlon = std::atan2(std::sin(bearing) * std::sin(delta) * std::cos(lat1),
                                 std::cos(delta) - std::sin(lat1) * sin_lat2);
  const double lon2_deg = wrap_360(lon_deg + dlon / kRadPerDeg + 180.0) - 180.0;
  return {lat2 / kRadPerDeg, lon2_deg};
}

}  // namespace gnssguard
