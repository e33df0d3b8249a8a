// The synthetic car writes steering angles with the geometry the detectors' bicycle model reads.
#include <gtest/gtest.h>

#include "detection/detectors/motion/motion_detectors.hpp"
#include "synth/vehicle.hpp"

namespace gnssguard {
namespace {

TEST(VehicleGeometry, SyntheticCarAndDetectorBicycleModelShareSteeringRatioAndWheelbase) {
  const synth::VehicleParameters car;
  const SteeringModel model;
  EXPECT_EQ(car.steering_ratio, model.steering_ratio);
  EXPECT_EQ(car.wheelbase_m, model.wheelbase_m);
  EXPECT_EQ(car.steering_ratio, kSteeringRatio);
}

}  // namespace
}  // namespace gnssguard
