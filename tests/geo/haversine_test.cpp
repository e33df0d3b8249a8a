// Tests of the great-circle functions against published values and the real segment's steps.
#include "geo/haversine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "io/npy.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

constexpr double kPi = std::numbers::pi;

// Degrees from degrees, arc minutes and arc seconds.
double dms(double deg, double min, double sec) { return deg + min / 60.0 + sec / 3600.0; }

TEST(Haversine, MatchesRosettaCodeNashvilleToLosAngeles) {
  // Rosetta Code "Haversine formula": BNA (36.12, -86.67) to LAX (33.94, -118.40), R = 6372.8 km.
  EXPECT_NEAR(haversine_distance_m(36.12, -86.67, 33.94, -118.40, 6372800.0), 2887259.9506071106, 1e-3);
}

TEST(Haversine, MatchesVenessLandsEndToJohnOGroats) {
  // movable-type.co.uk worked example: 50 03 59 N 005 42 53 W to 58 38 38 N 003 04 12 W is
  // 968.9 km (R = 6371 km) on an initial bearing of 009 07 11.
  const double lat1 = dms(50, 3, 59), lon1 = -dms(5, 42, 53), lat2 = dms(58, 38, 38), lon2 = -dms(3, 4, 12);
  EXPECT_NEAR(haversine_distance_m(lat1, lon1, lat2, lon2, 6371000.0), 968.9e3, 50.0);
  EXPECT_NEAR(initial_bearing_deg(lat1, lon1, lat2, lon2), dms(9, 7, 11), 1.0 / 3600.0);
}

TEST(Haversine, OneDegreeOfLatitudeIsRadiusTimesPiOver180) {
  EXPECT_NEAR(haversine_distance_m(10.0, 20.0, 11.0, 20.0), kMeanEarthRadiusM * kPi / 180.0, 1e-6);
  EXPECT_NEAR(haversine_distance_m(0.0, 0.0, 1.0, 0.0), 111195.08, 0.01);
  // One degree of longitude shrinks with cos(latitude) (to first order along the parallel).
  EXPECT_NEAR(haversine_distance_m(60.0, 0.0, 60.0, 0.001), 0.5 * kMeanEarthRadiusM * kPi / 180.0 * 0.001,
              1e-6);
}

TEST(Haversine, IsZeroSymmetricAndHalfCircumferenceForAntipodes) {
  EXPECT_EQ(haversine_distance_m(37.72, -122.47, 37.72, -122.47), 0.0);
  EXPECT_DOUBLE_EQ(haversine_distance_m(37.72, -122.47, 37.73, -122.48),
                   haversine_distance_m(37.73, -122.48, 37.72, -122.47));
  EXPECT_NEAR(haversine_distance_m(30.0, 40.0, -30.0, -140.0), kPi * kMeanEarthRadiusM, 1e-6);
  EXPECT_NEAR(haversine_distance_m(0.0, 0.0, 0.0, 90.0), kPi / 2.0 * kMeanEarthRadiusM, 1e-6);
}

TEST(Haversine, ResolvesCentimetreSteps) {
  const double one_cm_deg = 0.01 / (kMeanEarthRadiusM * kPi / 180.0);
  EXPECT_NEAR(haversine_distance_m(37.72, -122.47, 37.72 + one_cm_deg, -122.47), 0.01, 1e-9);
}

TEST(Haversine, RealSegmentStepsSpanPublishedRange) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  // README of the segment: u-blox steps are 0.81 m to 3.99 m.
  const auto fixes = read_npy(testing::real_segment_dir() / "processed_log/GNSS/live_gnss_ublox/value");
  double min_step_m = INFINITY, max_step_m = 0.0;
  for (std::size_t i = 0; i + 1 < fixes.rows(); ++i) {
    const double step_m =
        haversine_distance_m(fixes.at(i, 0), fixes.at(i, 1), fixes.at(i + 1, 0), fixes.at(i + 1, 1));
    min_step_m = std::min(min_step_m, step_m);
    max_step_m = std::max(max_step_m, step_m);
  }
  EXPECT_NEAR(min_step_m, 0.81, 0.005);
  EXPECT_NEAR(max_step_m, 3.99, 0.005);
}

TEST(InitialBearing, PointsToCardinalDirections) {
  EXPECT_NEAR(initial_bearing_deg(0, 0, 1, 0), 0.0, 1e-12);
  EXPECT_NEAR(initial_bearing_deg(0, 0, 0, 1), 90.0, 1e-12);
  EXPECT_NEAR(initial_bearing_deg(0, 0, -1, 0), 180.0, 1e-12);
  EXPECT_NEAR(initial_bearing_deg(0, 0, 0, -1), 270.0, 1e-12);
  EXPECT_EQ(initial_bearing_deg(12.0, 34.0, 12.0, 34.0), 0.0);
  // Across the antimeridian, going east.
  EXPECT_NEAR(initial_bearing_deg(0, 179.5, 0, -179.5), 90.0, 1e-9);
}

TEST(DestinationPoint, MatchesVenessWorkedExample) {
  // movable-type.co.uk: from 53 19 14 N 001 43 47 W on 096 01 18 for 124.8 km (R = 6371 km)
  // the destination is 53 11 18 N 000 08 00 E.
  const LatLonDeg end =
      destination_point(dms(53, 19, 14), -dms(1, 43, 47), dms(96, 1, 18), 124.8e3, 6371000.0);
  EXPECT_NEAR(end.lat_deg, dms(53, 11, 18), 1.0 / 3600.0);
  EXPECT_NEAR(end.lon_deg, dms(0, 8, 0), 1.0 / 3600.0);
}

TEST(DestinationPoint, InvertsDistanceAndBearing) {
  const double cases[][4] = {{37.7209977, -122.4723053, 37.7223852, -122.472234},
                             {-33.86, 151.21, 51.5, -0.12},
                             {0.0, 0.0, 0.0, 10.0},
                             {70.0, 20.0, 69.9, 21.0}};
  for (const auto& c : cases) {
    const double distance_m = haversine_distance_m(c[0], c[1], c[2], c[3]);
    const LatLonDeg end =
        destination_point(c[0], c[1], initial_bearing_deg(c[0], c[1], c[2], c[3]), distance_m);
    EXPECT_LT(haversine_distance_m(end.lat_deg, end.lon_deg, c[2], c[3]), 1e-3) << c[0] << " " << c[1];
  }
}

TEST(DestinationPoint, WrapsLongitudeAcrossAntimeridian) {
  const LatLonDeg end = destination_point(0.0, 179.99, 90.0, 5000.0);
  EXPECT_NEAR(end.lon_deg, 179.99 + 5000.0 / (kMeanEarthRadiusM * kPi / 180.0) - 360.0, 1e-9);
  EXPECT_NEAR(end.lat_deg, 0.0, 1e-12);
}

}  // namespace
}  // namespace gnssguard
