// WGS-84 geodetic/ECEF conversions and the local ENU frame (sources in enu.hpp).
#include "geo/enu.hpp"

#include <cmath>
#include <numbers>

namespace gnssguard {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kA = kWgs84SemiMajorAxisM;
constexpr double kB = kA * (1.0 - kWgs84Flattening);                                  // semi-minor axis, m
constexpr double kE2 = kWgs84Flattening * (2.0 - kWgs84Flattening);                   // first eccentricity^2
constexpr double kEp2 = kE2 / ((1.0 - kWgs84Flattening) * (1.0 - kWgs84Flattening));  // second^2

}  // namespace

Eigen::Vector3d ecef_from_geodetic(const Geodetic& position) {
  const double lat = position.lat_deg * kRadPerDeg;
  const double lon = position.lon_deg * kRadPerDeg;
  const double sin_lat = std::sin(lat);
  const double cos_lat = std::cos(lat);
  const double prime_vertical_radius_m = kA / std::sqrt(1.0 - kE2 * sin_lat * sin_lat);
  const double horizontal_m = (prime_vertical_radius_m + position.height_m) * cos_lat;
  return {horizontal_m * std::cos(lon), horizontal_m * std::sin(lon),
          (prime_vertical_radius_m * (1.0 - kE2) + position.height_m) * sin_lat};
}

Geodetic geodetic_from_ecef(const Eigen::Vector3d& ecef_m) {
  const double x = ecef_m.x();
  const double y = ecef_m.y();
  const double z = ecef_m.z();
  const double p = std::hypot(x, y);  // distance from the polar axis, m
  // Bowring: iterate on the reduced (parametric) latitude beta.
  double beta = std::atan2(z * kA, p * kB);
  double lat = 0.0;
  for (int iteration = 0; iteration < 3; ++iteration) {
    const double sin_beta = std::sin(beta);
    const double cos_beta = std::cos(beta);
    lat = std::atan2(z + kEp2 * kB * sin_beta * sin_beta * sin_beta,
                     p - kE2 * kA * cos_beta * cos_beta * cos_beta);
    beta = std::atan2((1.0 - kWgs84Flattening) * std::sin(lat), std::cos(lat));
  }
  const double sin_lat = std::sin(lat);
  // Height formula valid at every latitude, poles included (no division by cos(lat)).
  const double height_m = p * std::cos(lat) + z * sin_lat - kA * std::sqrt(1.0 - kE2 * sin_lat * sin_lat);
  return {lat / kRadPerDeg, std::atan2(y, x) / kRadPerDeg, height_m};
}

EnuFrame::EnuFrame(const Geodetic& origin) : origin_(origin), origin_ecef_m_(ecef_from_geodetic(origin)) {
  const double lat = origin.lat_deg * kRadPerDeg;
  const double lon = origin.lon_deg * kRadPerDeg;
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  enu_from_ecef_ << -so, co, 0.0,  // east
      -sl * co, -sl * so, cl,      // north
      cl * co, cl * so, sl;        // up
}

Eigen::Vector3d EnuFrame::enu_from_ecef(const Eigen::Vector3d& ecef_m) const {
  return enu_from_ecef_ * (ecef_m - origin_ecef_m_);
}

Eigen::Vector3d EnuFrame::ecef_from_enu(const Eigen::Vector3d& enu_m) const {
  return origin_ecef_m_ + enu_from_ecef_.transpose() * enu_m;
}

Eigen::Vector3d EnuFrame::enu_from_geodetic(const Geodetic& position) const {
  return enu_from_ecef(ecef_from_geodetic(position));
}

Geodetic EnuFrame::geodetic_from_enu(const Eigen::Vector3d& enu_m) const {
  return geodetic_from_ecef(ecef_from_enu(enu_m));
}

}  // namespace gnssguard
