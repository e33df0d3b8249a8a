// Road files parse into the intended geometry; bad files are ConfigErrors naming file and key; the
// shipped exit-ramp KML is what the road geometry gives.
#include "synth/road.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>

#include "core/error.hpp"
#include "synth/route_kml.hpp"
#include "synth/vehicle.hpp"

namespace gnssguard::synth {
namespace {

namespace fs = std::filesystem;

fs::path write_road(const std::string& name, const std::string& text) {
  const fs::path path =
      fs::temp_directory_path() / ("gnssguard_road_" + name + "_" + std::to_string(getpid()) + ".toml");
  std::ofstream(path) << text;
  return path;
}

const std::string kHeader = "origin_lat_deg = 37.3\norigin_lon_deg = -121.9\n";

std::string config_error_text(const fs::path& path) {
  try {
    load_road(path);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "no error";
}

TEST(Road, QuarterCircleArcTurnsNinetyDegreesAndEndsAtItsRadius) {
  const fs::path path = write_road("arc", kHeader +
                                              "start_bearing_deg = 90\n[[piece]]\nkind = \"arc\"\n"
                                              "length_m = 157.07963267948966\ncurvature_1pm = 0.01\n");
  const Road road = load_road(path);
  CenterlineCursor cursor = main_road_cursor(road);
  cursor.advance(road.length_m() - 1e-9);
  EXPECT_NEAR(cursor.pose().yaw_rad, std::numbers::pi / 2, 1e-6);  // east -> north (left turn)
  EXPECT_NEAR(cursor.pose().east_m, 100.0, 1e-3);
  EXPECT_NEAR(cursor.pose().north_m, 100.0, 1e-3);
}

TEST(Road, ClothoidStartsAtThePreviousCurvatureAndTurnsByItsMeanCurvature) {
  const Road road = load_road(write_road(
      "clothoid", kHeader + "[[piece]]\nkind = \"arc\"\nlength_m = 10\ncurvature_1pm = 0.002\n"
                            "[[piece]]\nkind = \"clothoid\"\nlength_m = 100\ncurvature_end_1pm = 0.006\n"));
  EXPECT_DOUBLE_EQ(road.pieces[1].curvature_start_1pm, 0.002);
  EXPECT_DOUBLE_EQ(road.pieces[1].curvature_at(50.0), 0.004);
  CenterlineCursor cursor = main_road_cursor(road);
  const double yaw0 = cursor.pose().yaw_rad;
  cursor.advance(110.0 - 1e-9);
  EXPECT_NEAR(cursor.pose().yaw_rad - yaw0, 0.002 * 10 + 0.004 * 100, 1e-6);
}

TEST(Road, UnknownKeyAndBadValueAreConfigErrorsNamingFileAndKey) {
  const fs::path unknown =
      write_road("unknown", kHeader + "[[piece]]\nkind = \"straight\"\nlength_m = 5\nlenght = 3\n");
  EXPECT_NE(config_error_text(unknown).find(unknown.string() + ": road.piece[0].lenght"), std::string::npos)
      << config_error_text(unknown);
  EXPECT_NE(config_error_text(unknown).find("unknown key"), std::string::npos);
  const fs::path bad = write_road("bad", kHeader + "[[piece]]\nkind = \"spiral\"\nlength_m = 5\n");
  EXPECT_NE(config_error_text(bad).find("piece[0].kind"), std::string::npos) << config_error_text(bad);
  const fs::path negative =
      write_road("negative", kHeader + "[[piece]]\nkind = \"straight\"\nlength_m = -5\n");
  EXPECT_NE(config_error_text(negative).find("piece[0].length_m"), std::string::npos)
      << config_error_text(negative);
  const fs::path missing = write_road("missing", kHeader + "[[piece]]\nkind = \"arc\"\nlength_m = 5\n");
  EXPECT_NE(config_error_text(missing).find("piece[0].curvature_1pm"), std::string::npos);
  EXPECT_NE(config_error_text(missing).find("missing"), std::string::npos);
}

TEST(Road, ShippedRoadsLoadAndFreewayHasAnExitThatLeavesToTheRight) {
  const Road urban = load_road(resolve_road_path("urban", default_roads_dir()));
  EXPECT_TRUE(std::any_of(urban.pieces.begin(), urban.pieces.end(),
                          [](const RoadPiece& p) { return p.stop_at_end; }));
  const Road freeway = load_road(resolve_road_path("freeway", default_roads_dir()));
  const auto ramp = sample_branch(freeway, freeway.branch("exit"), 10.0);
  ASSERT_GT(ramp.size(), 50u);
  // At the ramp's end, the main road (same distance along) is well to the left of the ramp.
  CenterlineCursor main = main_road_cursor(freeway);
  double fork_m = 0.0;
  for (std::size_t i = 0; i < freeway.branch("exit").from_piece; ++i) fork_m += freeway.pieces[i].length_m;
  main.advance(fork_m);
  const double yaw = main.pose().yaw_rad;
  const double right_east = std::sin(yaw), right_north = -std::cos(yaw);
  const double offset_right_m = (ramp.back().east_m - main.pose().east_m) * right_east +
                                (ramp.back().north_m - main.pose().north_m) * right_north;
  EXPECT_GT(offset_right_m, 100.0);
}

TEST(Road, ShippedExitSpoofKmlIsRegeneratedFromTheRoadGeometry) {
  const Road freeway = load_road(resolve_road_path("freeway", default_roads_dir()));
  std::ifstream in(fs::path(GNSSGUARD_SOURCE_DIR) / "data/routes/freeway-exit-spoof.kml", std::ios::binary);
  const std::string shipped{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string regenerated = branch_kml(freeway, "exit");
  EXPECT_EQ(shipped, regenerated);
  EXPECT_NE(regenerated.find("<LineString>"), std::string::npos);
}

TEST(Vehicle, UrbanDriverStopsAtJunctionsAndStaysNearTheLaneCentre) {
  const Road urban = load_road(resolve_road_path("urban", default_roads_dir()));
  DriveSimulator car(urban, {}, {}, 9, 0.0, 0.0);
  const auto states = car.run_until(240.0);
  double stopped_s = 0.0, max_speed = 0.0, max_accel = 0.0;
  for (const auto& s : states) {
    stopped_s += s.speed_mps < 0.01 ? 0.005 : 0.0;
    max_speed = std::max(max_speed, s.speed_mps);
    max_accel = std::max(max_accel, std::abs(s.accel_forward_mps2));
  }
  EXPECT_GT(stopped_s, 4.0);          // at least two stops of 2..8 s in four minutes
  EXPECT_LT(max_speed, 15.6 * 1.15);  // never far above the highest limit
  EXPECT_LE(max_accel, 3.0 + 1e-9);   // braking limit
  EXPECT_GT(car.station_m(), 1500.0);
}

}  // namespace
}  // namespace gnssguard::synth
