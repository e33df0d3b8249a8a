// Geometry of the car, shared by the synthetic car (synth/vehicle) and the detectors' bicycle model
// (detect/motion_detector), so the steering angle the one writes is the angle the other reads.
#pragma once

namespace gnssguard {

/// Steering-wheel angle / road-wheel angle. The synthetic car was built with 15 and the detector
/// assumed 15.3 (close to the comma2k19 car's); 15 keeps every synthetic drive, and with it every
/// published number, as it was. The detectors read it only where a drive has no gyro, which is why
/// this changes no output of the shipped experiments (comma2k19 and the synthetic car both have one).
constexpr double kSteeringRatio = 15.0;

/// Front-to-rear axle distance, m.
constexpr double kWheelbaseM = 2.7;

/// Distance between the rear wheels' contact patches, m: the synthetic car's (its inner and outer
/// wheels differ by half of it x the yaw rate each) and what signal/wheel_yaw_rate divides by.
/// Passenger cars have 1.5-1.6 m; comma2k19's car's rear wheels give 1.57 m against its gyro
/// (the slope of their 1 s means, docs/noise-models.md "Rear wheel speeds").
constexpr double kRearTrackWidthM = 1.6;

}  // namespace gnssguard
