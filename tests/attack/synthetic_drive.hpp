// A synthetic clean drive for attack and detector tests: 10 Hz fixes along a straight road, a
// right-hand arc and another straight, with a few dropped epochs (0.2 s steps) and consistent CAN
// speed, gyro yaw rate and steering (bicycle model).
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "core/vehicle_geometry.hpp"
#include "geo/haversine.hpp"
#include "schema/aligned_segment.hpp"

namespace gnssguard::testing {

struct DriveOptions {
  double duration_s = 60.0;
  double arc_start_s = 20.0;
  double arc_end_s = 30.0;
  double arc_yaw_rate_radps = 0.1;  ///< clockwise heading rate on the arc
  double gyro_bias_radps = 0.0;
  double position_noise_m = 0.0;                               ///< white noise on each fix (east and north)
  std::vector<int> dropped_epochs = {57, 123, 250, 290, 480};  ///< epoch numbers left out
  std::uint64_t seed = 7;
};

inline double drive_speed_mps(double t_s) { return 12.0 + 2.0 * std::sin(0.2 * t_s); }

inline double drive_yaw_rate_radps(const DriveOptions& o, double t_s) {
  return (t_s >= o.arc_start_s && t_s < o.arc_end_s) ? o.arc_yaw_rate_radps : 0.0;
}

inline AlignedSegment synthetic_drive(const DriveOptions& o = {}) {
  constexpr double kDt = 0.1, kSub = 0.001;
  const double kRadToDeg = 180.0 / M_PI;
  std::mt19937_64 engine(o.seed);
  auto normal = [&] {
    const double u1 = (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53;
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
  };
  struct Fix {
    double t, lat, lon, heading;
  };
  std::vector<Fix> fixes;
  double lat = 37.72, lon = -122.47, heading_rad = 0.2;  // starts heading a little east of north
  const int epochs = static_cast<int>(std::lround(o.duration_s / kDt));
  for (int e = 0; e <= epochs; ++e) {
    const double t = e * kDt;
    bool dropped = false;
    for (int d : o.dropped_epochs) dropped = dropped || d == e;
    if (!dropped) fixes.push_back({t, lat, lon, heading_rad});
    for (int s = 0; s < static_cast<int>(std::lround(kDt / kSub)); ++s) {  // midpoint integration
      const double tm = t + (s + 0.5) * kSub;
      const double hm = heading_rad + 0.5 * kSub * drive_yaw_rate_radps(o, tm);
      const LatLonDeg next = destination_point(lat, lon, hm * kRadToDeg, drive_speed_mps(tm) * kSub);
      lat = next.lat_deg;
      lon = next.lon_deg;
      heading_rad += kSub * drive_yaw_rate_radps(o, tm);
    }
  }
  const auto n = static_cast<Eigen::Index>(fixes.size());
  AlignedSegment seg;
  seg.source = "synthetic";
  for (Eigen::VectorXd* v : {&seg.t_boot_s, &seg.t_utc_s, &seg.dt_s, &seg.lat_deg, &seg.lon_deg,
                             &seg.gnss_speed_mps, &seg.bearing_deg, &seg.can_speed_mps, &seg.steering_deg,
                             &seg.accel_forward_mps2, &seg.accel_right_mps2, &seg.accel_down_mps2,
                             &seg.gyro_forward_radps, &seg.gyro_right_radps, &seg.gyro_down_radps}) {
    v->setZero(n);
  }
  seg.gap.assign(n, 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Fix& f = fixes[i];
    const double yaw = drive_yaw_rate_radps(o, f.t);
    seg.t_utc_s[i] = 1533226490.0 + f.t;
    seg.t_boot_s[i] = 1000.0 + f.t;
    seg.dt_s[i] = i + 1 < n ? fixes[i + 1].t - f.t : NAN;
    seg.gap[i] = i + 1 < n && fixes[i + 1].t - f.t > 0.15;
    const double north = o.position_noise_m * normal(), east = o.position_noise_m * normal();
    seg.lat_deg[i] = f.lat + north / kMeanEarthRadiusM * kRadToDeg;
    seg.lon_deg[i] = f.lon + east / (kMeanEarthRadiusM * std::cos(f.lat / kRadToDeg)) * kRadToDeg;
    seg.gnss_speed_mps[i] = seg.can_speed_mps[i] = drive_speed_mps(f.t);
    seg.bearing_deg[i] = std::fmod(f.heading * kRadToDeg + 360.0, 360.0);
    seg.gyro_down_radps[i] = yaw + o.gyro_bias_radps;
    // comma2k19 steering is positive to the left, i.e. counter-clockwise.
    seg.steering_deg[i] = -kSteeringRatio * std::atan(yaw * kWheelbaseM / drive_speed_mps(f.t)) * kRadToDeg;
    seg.accel_forward_mps2[i] = 0.4 * std::cos(0.2 * f.t);
  }
  return seg;
}

}  // namespace gnssguard::testing
