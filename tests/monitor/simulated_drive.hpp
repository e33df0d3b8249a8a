// A simulated drive with known noise for the monitor's tests: smooth speed and (optionally) a
// weaving yaw rate integrated at 1 ms; fixes at 10 Hz carry white noise plus a random-walk error;
// CAN reads a fixed fraction low and the gyro has a constant bias.
#pragma once

#include <cmath>
#include <random>

#include "detection/signals/detector_io.hpp"
#include "geo/enu.hpp"

namespace gnssguard::testing {

struct SimulatedDriveOptions {
  double duration_s = 600.0;
  double position_white_m = 0.01;
  double position_walk_m2ps = 1e-5;
  double can_reads = 0.99;  ///< CAN speed = true speed x this
  double gyro_bias_radps = 2e-3;
  double gyro_scale = 1.0;                 ///< the gyro reads the true yaw rate x this
  double gyro_noise_radps = 0.0;           ///< white noise of each gyro sample (one per fix)
  double gyro_wobble_radps = 0.0;          ///< first-order Gauss-Markov error of the gyro, this sigma ...
  double gyro_wobble_correlation_s = 1.0;  ///< ... and correlation time
  double can_latency_s = 0.0;              ///< CAN speed at t is the true speed at t - this
  bool turning = true;                     ///< yaw rate 0.15 rad/s x sin(2 pi t / 40 s), else straight
  double drift_mps = 0.0;                  ///< spoofer: fixes move away east at this rate from drift_onset_s
  double drift_onset_s = 1e300;
  std::uint64_t seed = 1;
};

inline double simulated_speed_mps(double t_s) { return 12.0 + 3.0 * std::sin(0.1 * t_s); }
inline double simulated_yaw_rate_radps(const SimulatedDriveOptions& o, double t_s) {
  return o.turning ? 0.15 * std::sin(2.0 * M_PI * t_s / 40.0) : 0.0;
}

inline DetectorInput simulated_drive(const SimulatedDriveOptions& o = {}) {
  constexpr double kDt = 0.1, kSub = 0.001;
  std::mt19937_64 engine(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const EnuFrame frame(Geodetic{{37.4, -122.1}, 0.0});
  const auto n = static_cast<Eigen::Index>(std::lround(o.duration_s / kDt)) + 1;
  DetectorInput in;
  for (Eigen::VectorXd* v : {&in.t_boot_s, &in.dt_s, &in.lat_deg, &in.lon_deg, &in.can_speed_mps,
                             &in.gyro_down_radps, &in.steering_deg}) {
    v->setZero(n);
  }
  in.gap.assign(static_cast<std::size_t>(n), 0);
  double east = 0.0, north = 0.0, heading = 0.3, walk_e = 0.0, walk_n = 0.0, wobble = 0.0;
  const double wobble_decay = std::exp(-kDt / o.gyro_wobble_correlation_s);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kDt;
    const double spoof_e = t > o.drift_onset_s ? o.drift_mps * (t - o.drift_onset_s) : 0.0;
    const Eigen::Vector3d enu(east + walk_e + o.position_white_m * normal(engine) + spoof_e,
                              north + walk_n + o.position_white_m * normal(engine), 0.0);
    const Geodetic fix = frame.geodetic_from_enu(enu);
    in.t_boot_s[i] = 100.0 + t;
    in.dt_s[i] = i + 1 < n ? kDt : NAN;
    in.lat_deg[i] = fix.lat_deg;
    in.lon_deg[i] = fix.lon_deg;
    in.can_speed_mps[i] = o.can_reads * simulated_speed_mps(t - o.can_latency_s);
    in.gyro_down_radps[i] = o.gyro_scale * simulated_yaw_rate_radps(o, t) + o.gyro_bias_radps +
                            o.gyro_noise_radps * normal(engine) + wobble;
    wobble = wobble_decay * wobble +
             o.gyro_wobble_radps * std::sqrt(1.0 - wobble_decay * wobble_decay) * normal(engine);
    for (int s = 0; s < 100; ++s) {  // midpoint integration of the true path to the next fix
      const double tm = t + (s + 0.5) * kSub;
      const double hm = heading + 0.5 * kSub * simulated_yaw_rate_radps(o, tm);
      east += simulated_speed_mps(tm) * kSub * std::sin(hm);
      north += simulated_speed_mps(tm) * kSub * std::cos(hm);
      heading += kSub * simulated_yaw_rate_radps(o, tm);
    }
    walk_e += std::sqrt(o.position_walk_m2ps * kDt) * normal(engine);
    walk_n += std::sqrt(o.position_walk_m2ps * kDt) * normal(engine);
  }
  in.gnss_step_m = gnss_step_distances_m(in.lat_deg, in.lon_deg);
  return in;
}

}  // namespace gnssguard::testing
