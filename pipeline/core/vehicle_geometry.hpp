// Geometry of the car, shared by the synthetic car (synth/vehicle) and the detectors' bicycle model
// (detect/motion_detector), so the steering angle the one writes is the angle the other reads.
#pragma once

namespace gnssguard {

/// Steering-wheel angle / road-wheel angle. 15.3 is the value the motion detector was set to for the
/// real comma2k19 car; the synthetic car (which had a round 15) is calibrated against that car too.
constexpr double kSteeringRatio = 15.3;

/// Front-to-rear axle distance, m.
constexpr double kWheelbaseM = 2.7;

}  // namespace gnssguard
