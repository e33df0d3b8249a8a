// A heading-rate filter that fuses every heading-rate source the car has, none of them GNSS: the
// gyro (sources/gyro), the steering angle through the bicycle model (sources/steering) and the
// rear-wheel speed difference (sources/wheel_speed). Laid out as PX4's EKF2 lays out its aiding
// sources: one folder and one measurement function per source, one status record per source
// (source_status.hpp), propagation, its Jacobian and process noise in separate functions.
//
// The state is the true heading rate (a random walk driven by a passenger car's yaw acceleration)
// and each source's constants (heading_state.hpp): the gyro's bias, scale error and wobble, the
// steering model's offset, gain and understeer gradient, the rear tyres' radius difference. Each
// source's white noise is learnt per drive from its own innovations, slowly and within bounds;
// every source is checked against the rate the others give (its innovation against the state fused
// from every other source: a cross-check, leave-one-out), gated and Huber-weighted on it (a heavy
// tail does not pull the rate), and a source that keeps failing its gate is held out for a while.
// At standstill the car cannot turn: a zero-rate update makes the gyro's bias observable.
//
// Why it runs apart from the GNSS filter: no input here is a GNSS signal, so a spoofer can neither
// move the fused heading rate nor make the fusion believe it is noisier. The monitor and the motion
// detectors that divide by its sigma take it as given, not as something the fixes can argue with.
// Streaming: push one sample per fix, read the estimate. Models and priors: docs/heading-sources.md.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "detection/heading/heading_state.hpp"
#include "detection/heading/source_status.hpp"
#include "detection/heading/sources/gyro/gyro_source.hpp"
#include "detection/heading/sources/steering/steering_source.hpp"
#include "detection/heading/sources/wheel_speed/wheel_speed_source.hpp"
#include "detection/signals/detector_io.hpp"

namespace gnssguard {

struct HeadingFusionOptions {
  /// The true rate's random walk: a passenger car's yaw acceleration, rad/s^2 per sqrt(Hz). Turning
  /// into a corner takes it from 0 to 0.3 rad/s in about a second.
  double yaw_acceleration_radps2_per_sqrt_hz = 0.3;
  double initial_yaw_rate_sigma_radps = 0.3;
  /// Below this CAN speed the car stands: the rate is 0 within standstill_rate_sigma_radps.
  double standstill_speed_mps = 0.2;
  double standstill_rate_sigma_radps = 0.002;
  double gate_sigmas =
      5.0;  ///< a sample whose innovation exceeds this many sigmas is not fused (EKF2's gate)
  double huber_sigmas = 2.0;  ///< beyond this, an innovation's variance grows with it (Huber weight)
  /// Each source's noise moves towards what its innovations say with this time constant, far
  /// slower than a turn; bounded by the source's min and max.
  double noise_learning_time_s = 60.0;
  double time_out_s = 2.0;   ///< a source that has failed its gate this long is held out ...
  double hold_out_s = 30.0;  ///< ... for this long (a stuck or broken sensor rarely heals sooner)
  /// How long the fused rate's error stays correlated, s, for a consumer that integrates it (the
  /// monitor): its heading variance grows by 2 x this x sigma^2 per second. Chosen on the transfer
  /// car's tuning seed among 0, 0.3 and 1 s (docs/heading-sources.md): 0 alarmed twice the design,
  /// 1 s twentieth of it and missed more slow drifts.
  double rate_error_correlation_s = 0.3;
  GyroSourceOptions gyro;
  SteeringSourceOptions steering;
  WheelSpeedSourceOptions wheel_speed;

  /// "<field>: expected <range>, got <value>" as std::invalid_argument.
  void validate() const;
};

/// One sample per source at one time; NaN where a source has none.
struct HeadingSample {
  double dt_s = 0.0;  ///< since the previous sample
  double speed_mps = 0.0;
  double gyro_radps = NAN;
  double steering_deg = NAN;  ///< + = left
  double rear_left_mps = NAN, rear_right_mps = NAN;
};

struct HeadingEstimate {
  double rate_radps = 0.0;  ///< clockwise from north
  double sigma_radps = 0.0;
  HeadingSourceStatus gyro, steering, wheel_speed;
};

/// The state propagated over dt_s: the wobble decays, everything else is a random walk.
HeadingState::Vector propagate_heading_state(const HeadingState::Vector& x, double dt_s,
                                             const HeadingFusionOptions& options);
/// d(propagated state) / d(state) over dt_s.
HeadingState::Matrix heading_transition_jacobian(double dt_s, const HeadingFusionOptions& options);
/// The process noise added over dt_s.
HeadingState::Matrix heading_process_noise(double dt_s, const HeadingFusionOptions& options);
/// The state's prior mean and covariance.
HeadingState::Vector heading_prior_state(const HeadingFusionOptions& options);
HeadingState::Matrix heading_prior_covariance(const HeadingFusionOptions& options);

class HeadingFusion {
 public:
  explicit HeadingFusion(HeadingFusionOptions options);

  /// Propagates over sample.dt_s, fuses each source present, returns the estimate.
  HeadingEstimate push(const HeadingSample& sample);

  const HeadingState::Vector& state() const { return x_; }
  const HeadingState::Matrix& covariance() const { return p_; }

 private:
  struct Source {
    HeadingSourceStatus status;
    double noise_variance = 0.0;
    double min_variance = 0.0, max_variance = 0.0;
    double last_pass_s = 0.0;
    double held_until_s = -1.0;
  };
  /// One source's observation at this sample: what it read, the extra variance of its model here.
  struct Observation {
    Source* source = nullptr;
    int kind = 0;  // 0 gyro, 1 steering, 2 wheel speed
    double value = 0.0, extra_variance = 0.0;
    double huber_weight = 1.0;
    bool reset = false;  // its offset was reset at this sample
  };
  SourcePrediction predict(const Observation& o, const HeadingState::Vector& x) const;
  struct CrossCheck {
    double innovation = 0.0, variance = 0.0, test_ratio = 0.0;
  };
  /// The source's innovation against the state fused from every other source but `excluded` (and
  /// the dynamics): what its gate tests and its noise learns from.
  CrossCheck cross_check(const Observation& o, const std::vector<Observation>& all,
                         const Observation* excluded) const;
  /// The gate, the time-out and the noise learning on a cross-check.
  void judge(Observation& o, const CrossCheck& check);
  void fuse(const Observation& o);
  /// Sets the source's offset state (gyro bias, steering offset, wheel radius difference) so that
  /// `innovation` vanishes, its variance back to the prior.
  void reset_offset(const Observation& o, double innovation);
  void fuse_zero_rate();
  void clamp_state();

  HeadingFusionOptions options_;
  HeadingState::Vector x_;
  HeadingState::Matrix p_;
  double time_s_ = 0.0;
  double last_dt_s_ = 0.0;
  HeadingSample sample_;
  Source gyro_, steering_, wheel_speed_;
};

/// The fused rate at every fix of a drive, with its sigma and each source's status per fix.
struct FusedHeadingRate {
  Eigen::VectorXd rate_radps, sigma_radps;
  std::vector<HeadingSourceStatus> gyro, steering, wheel_speed;
  HeadingState::Vector final_state = HeadingState::Vector::Zero();  ///< after the last fix
};

/// The per-fix samples of `input` (speed x speed_scale; gyro, steering and rear wheels where present).
HeadingSample heading_sample(const DetectorInput& input, Eigen::Index fix, double speed_scale = 1.0);

/// Runs HeadingFusion over the drive, one sample per fix.
FusedHeadingRate fuse_heading_rate(const DetectorInput& input, const HeadingFusionOptions& options,
                                   double speed_scale = 1.0);

}  // namespace gnssguard
