// WGS-84 geodetic <-> Earth-centred Earth-fixed (ECEF) coordinates and a local east/north/up
// tangent frame about a reference point. Formulas: NIMA TR8350.2 (WGS-84 definition), Bowring
// (1976) iteration for ECEF -> geodetic; the ENU rotation as in Misra & Enge, "Global Positioning
// System", section 4.2.
#pragma once

#include <Eigen/Core>

#include "geo/lat_lon.hpp"

namespace gnssguard {

/// WGS-84 semi-major axis, m, and flattening (NIMA TR8350.2).
constexpr double kWgs84SemiMajorAxisM = 6378137.0;
constexpr double kWgs84Flattening = 1.0 / 298.257223563;

/// A geodetic position on the WGS-84 ellipsoid: the shared LatLonDeg (geodetic latitude; longitude
/// in (-180, 180] from geodetic_from_ecef) plus the height, so a Geodetic passes wherever a
/// horizontal position is wanted. Brace-initialised as Geodetic{lat_deg, lon_deg, height_m}.
struct Geodetic : LatLonDeg {
  double height_m = 0.0;  ///< height above the ellipsoid, m
};

/// ECEF position (x, y, z), m, of a geodetic position.
Eigen::Vector3d ecef_from_geodetic(const Geodetic& position);

/// Geodetic position of an ECEF point, m. Sub-millimetre for heights from -10 km to 1000 km
/// (three Bowring iterations); at the poles the longitude is 0.
Geodetic geodetic_from_ecef(const Eigen::Vector3d& ecef_m);

/// A local east/north/up frame whose origin is a geodetic reference point. Exact (no flat-Earth
/// approximation): positions go through ECEF, so it stays millimetre-accurate over tens of km.
class EnuFrame {
 public:
  explicit EnuFrame(const Geodetic& origin);

  const Geodetic& origin() const { return origin_; }
  const Eigen::Vector3d& origin_ecef_m() const { return origin_ecef_m_; }
  /// Rows are the east, north and up unit vectors in ECEF.
  const Eigen::Matrix3d& enu_from_ecef_rotation() const { return enu_from_ecef_; }

  Eigen::Vector3d enu_from_ecef(const Eigen::Vector3d& ecef_m) const;
  Eigen::Vector3d ecef_from_enu(const Eigen::Vector3d& enu_m) const;
  Eigen::Vector3d enu_from_geodetic(const Geodetic& position) const;
  Geodetic geodetic_from_enu(const Eigen::Vector3d& enu_m) const;

 private:
  Geodetic origin_;
  Eigen::Vector3d origin_ecef_m_;
  Eigen::Matrix3d enu_from_ecef_;
};

}  // namespace gnssguard
