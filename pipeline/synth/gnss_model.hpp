// The u-blox live_gnss_ublox fixes and the global_pose truth of the synthetic drives. The fix error
// is a first-order Gauss-Markov bias (metres, minutes) plus centimetre white noise, the usual model
// of single-frequency GNSS position error (Groves, Principles of GNSS, Inertial, and Multisensor
// Integrated Navigation Systems, 2nd ed., 2013, section 9.4); its size is measured on the real segment.
#pragma once

#include <cstdint>
#include <optional>

#include "geo/enu.hpp"
#include "synth/sensors.hpp"

namespace gnssguard::synth {

/// Relation of the device boot clock (every `t`) to UTC for one drive: utc_s = t_boot_s + offset.
struct RouteClock {
  double utc_minus_boot_s = 0.0;
};

/// GPS-UTC leap seconds in 2018-2024, used to write frame_gps_times.
inline constexpr double kGpsMinusUtcS = 18.0;
inline constexpr double kGpsEpochUnixS = 315964800.0;  // 1980-01-06T00:00:00Z

/// u-blox fixes on the receiver's UTC grid (gnss_period_s) and global_pose frames at 20 Hz; state
/// carries on across segments.
class GnssAndPoseModel {
 public:
  GnssAndPoseModel(SensorParameters parameters, std::uint64_t seed, const Geodetic& origin, RouteClock clock,
                   double start_time_s);
  /// Adds processed_log/GNSS/live_gnss_ublox and global_pose/* for samples before t_end_s. The truth
  /// window must start at least 0.3 s before the first fix's log time (the log lags the fix).
  void generate(const TrajectoryWindow& truth, double t_end_s, SegmentArrays& out);

 private:
  void generate_gnss(const TrajectoryWindow& truth, double t_end_s, SegmentArrays& out);
  void generate_pose(const TrajectoryWindow& truth, double t_end_s, SegmentArrays& out);
  bool fix_dropped(std::uint64_t index) const;

  SensorParameters parameters_;
  EnuFrame frame_;
  RouteClock clock_;
  RandomStream rng_;
  std::uint64_t timing_seed_;
  SmoothGaussMarkov bias_east_m_;
  SmoothGaussMarkov bias_north_m_;
  SmoothGaussMarkov bias_up_m_;
  double period_ms_;  ///< the epoch, whole ms (gnss_period_s)
  double first_fix_utc_ms_;
  std::uint64_t next_fix_ = 0;
  double last_bearing_deg_ = 0.0;
  std::optional<Geodetic> held_fix_;  ///< the last fix, repeated while the car stands (static hold)
  StreamClock pose_clock_;
};

}  // namespace gnssguard::synth
