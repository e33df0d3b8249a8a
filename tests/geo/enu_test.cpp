// Tests of WGS-84 geodetic/ECEF conversion and the ENU frame: defining points, round trips, and
// comma2k19's own ECEF ground truth beside the u-blox fix.
#include "geo/enu.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/npy.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

constexpr double kSemiMinorAxisM = 6356752.314245179;  // WGS-84 b, NIMA TR8350.2 table 3.1

TEST(Ecef, MatchesEllipsoidAxesAtDefiningPoints) {
  EXPECT_LT((ecef_from_geodetic({0, 0, 0}) - Eigen::Vector3d(6378137.0, 0, 0)).norm(), 1e-9);
  EXPECT_LT((ecef_from_geodetic({0, 90, 0}) - Eigen::Vector3d(0, 6378137.0, 0)).norm(), 1e-9);
  EXPECT_LT((ecef_from_geodetic({90, 0, 0}) - Eigen::Vector3d(0, 0, kSemiMinorAxisM)).norm(), 1e-6);
  EXPECT_LT((ecef_from_geodetic({-90, 0, 100}) - Eigen::Vector3d(0, 0, -kSemiMinorAxisM - 100)).norm(), 1e-6);
  EXPECT_LT((ecef_from_geodetic({0, 180, 1000}) - Eigen::Vector3d(-6379137.0, 0, 0)).norm(), 1e-6);
}

TEST(Ecef, RoundTripsToSubMillimetre) {
  for (double lat_deg = -90.0; lat_deg <= 90.0; lat_deg += 7.5) {
    for (double lon_deg : {-179.0, -122.47, 0.0, 45.0, 180.0}) {
      for (double height_m : {-430.0, 0.0, 28.14, 8848.0, 400e3}) {
        const Geodetic back = geodetic_from_ecef(ecef_from_geodetic({lat_deg, lon_deg, height_m}));
        const Eigen::Vector3d error_m =
            ecef_from_geodetic(back) - ecef_from_geodetic({lat_deg, lon_deg, height_m});
        EXPECT_LT(error_m.norm(), 1e-4) << lat_deg << " " << lon_deg << " " << height_m;
        EXPECT_NEAR(back.lat_deg, lat_deg, 1e-9);
        EXPECT_NEAR(back.height_m, height_m, 1e-4);
        if (std::fabs(lat_deg) < 90.0) {
          EXPECT_NEAR(std::remainder(back.lon_deg - lon_deg, 360.0), 0.0, 1e-9);
        }
      }
    }
  }
}

TEST(Ecef, UbloxFixLiesNearCommaGroundTruth) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  // global_pose/frame_positions is comma's fused ECEF pose; the README puts the u-blox fix about
  // 2 m from it. Compare fix 100 with the frame closest in boot time.
  const auto segment = testing::real_segment_dir();
  const auto fixes = read_npy(segment / "processed_log/GNSS/live_gnss_ublox/value");
  const auto fix_t = read_npy(segment / "processed_log/GNSS/live_gnss_ublox/t");
  const auto frame_t = read_npy(segment / "global_pose/frame_times");
  const auto frames = read_npy(segment / "global_pose/frame_positions");
  std::size_t nearest = 0;
  for (std::size_t i = 0; i < frame_t.rows(); ++i) {
    if (std::fabs(frame_t.at(i) - fix_t.at(100)) < std::fabs(frame_t.at(nearest) - fix_t.at(100)))
      nearest = i;
  }
  const Eigen::Vector3d fix_ecef_m =
      ecef_from_geodetic({fixes.at(100, 0), fixes.at(100, 1), fixes.at(100, 4)});
  const Eigen::Vector3d truth_ecef_m(frames.at(nearest, 0), frames.at(nearest, 1), frames.at(nearest, 2));
  EXPECT_LT((fix_ecef_m - truth_ecef_m).norm(), 5.0);
  const Geodetic truth = geodetic_from_ecef(truth_ecef_m);
  EXPECT_NEAR(truth.lat_deg, fixes.at(100, 0), 1e-4);
  EXPECT_NEAR(truth.lon_deg, fixes.at(100, 1), 1e-4);
}

TEST(EnuFrame, PutsOriginAtZeroAndUpAlongHeight) {
  const EnuFrame frame({37.7209977, -122.4723053, 33.37});
  EXPECT_LT(frame.enu_from_geodetic(frame.origin()).norm(), 1e-9);
  const Eigen::Vector3d up = frame.enu_from_geodetic({37.7209977, -122.4723053, 43.37});
  EXPECT_LT((up - Eigen::Vector3d(0, 0, 10)).norm(), 1e-8);
  EXPECT_LT((frame.enu_from_ecef_rotation() * frame.enu_from_ecef_rotation().transpose() -
             Eigen::Matrix3d::Identity())
                .norm(),
            1e-15);
}

TEST(EnuFrame, AxesPointEastAndNorth) {
  const EnuFrame frame({45.0, 10.0, 0.0});
  const Eigen::Vector3d north = frame.enu_from_geodetic({45.001, 10.0, 0.0});
  EXPECT_GT(north.y(), 110.0);
  EXPECT_NEAR(north.x(), 0.0, 1e-9);
  const Eigen::Vector3d east = frame.enu_from_geodetic({45.0, 10.001, 0.0});
  EXPECT_GT(east.x(), 78.0);
  EXPECT_NEAR(east.y(), 0.0, 1e-3);  // the parallel curves away from the east axis (~0.8 mm here)
  EXPECT_LT(east.z(), 0.0);          // and drops below the tangent plane
}

TEST(EnuFrame, RoundTripsTensOfKilometresToMillimetres) {
  const EnuFrame frame({37.7209977, -122.4723053, 33.37});
  for (const Eigen::Vector3d& enu_m :
       {Eigen::Vector3d(30e3, -20e3, 50.0), Eigen::Vector3d(-45e3, 45e3, -80.0),
        Eigen::Vector3d(0.01, 0.02, 0.0)}) {
    const Geodetic position = frame.geodetic_from_enu(enu_m);
    EXPECT_LT((frame.enu_from_geodetic(position) - enu_m).norm(), 1e-3);
    // A rotation keeps distances: |enu| equals the ECEF distance from the origin.
    EXPECT_NEAR(enu_m.norm(), (ecef_from_geodetic(position) - frame.origin_ecef_m()).norm(), 1e-3);
  }
}

}  // namespace
}  // namespace gnssguard
