// Tests of reading and writing spoofed-route files (KML, GPX, CSV).
#include "io/route_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "io/kml_route.hpp"

namespace gnssguard {
namespace {

using ::testing::HasSubstr;

class RouteFile : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& name, const std::string& text) {
    const std::filesystem::path path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() /
        ("gnssguard_route_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string message_of(const std::filesystem::path& path) {
    try {
      read_route(path);
    } catch (const DataError& e) {
      return e.what();
    }
    return "no error";
  }
  std::filesystem::path dir_;
};

constexpr const char* kGoogleMapsKml = R"(<?xml version="1.0" encoding="UTF-8"?>
<kml xmlns="http://www.opengis.net/kml/2.2"><Document><Placemark><name>exit</name>
<LineString><tessellate>1</tessellate><coordinates>
  -122.4723,37.7210,0 -122.4720,37.7215,0
  -122.4712,37.7219
</coordinates></LineString></Placemark></Document></kml>)";

TEST_F(RouteFile, ReadsKmlLonLatTuplesWithAndWithoutAltitude) {
  const std::vector<LatLonDeg> route = read_route(write("exit.KML", kGoogleMapsKml));
  ASSERT_EQ(route.size(), 3u);
  EXPECT_DOUBLE_EQ(route[0].lat_deg, 37.7210);
  EXPECT_DOUBLE_EQ(route[0].lon_deg, -122.4723);
  EXPECT_DOUBLE_EQ(route[2].lat_deg, 37.7219);
  EXPECT_DOUBLE_EQ(route[2].lon_deg, -122.4712);
}

TEST_F(RouteFile, ReadsGpxTrackPointsAndFallsBackToRoutePoints) {
  const auto track = read_route(write("t.gpx", R"(<gpx><trk><trkseg><trkpt lat="37.1" lon="-122.1"/>
    <trkpt lat="37.2" lon="-122.2"/></trkseg></trk><rte><rtept lat="1" lon="1"/></rte></gpx>)"));
  ASSERT_EQ(track.size(), 2u);
  EXPECT_DOUBLE_EQ(track[1].lat_deg, 37.2);
  const auto rte = read_route(
      write("r.gpx", R"(<gpx><rte><rtept lat="1.5" lon="2.5"/><rtept lat="3" lon="4"/></rte></gpx>)"));
  ASSERT_EQ(rte.size(), 2u);
  EXPECT_DOUBLE_EQ(rte[0].lon_deg, 2.5);
}

TEST_F(RouteFile, ReadsCsvByHeaderNamesInAnyColumnOrder) {
  const auto route = read_route(write("r.csv", "name,Longitude,Latitude\na,-122.5,37.5\nb,-122.6,37.6\n"));
  ASSERT_EQ(route.size(), 2u);
  EXPECT_DOUBLE_EQ(route[1].lat_deg, 37.6);
  EXPECT_DOUBLE_EQ(route[1].lon_deg, -122.6);
}

TEST_F(RouteFile, WrittenKmlReadsBackBitIdentical) {
  const std::vector<LatLonDeg> route = {{37.72099771234567, -122.47230512345678}, {37.7215, -122.472}};
  const auto path = dir_ / "out.kml";
  write_kml_route(path, route, "fake exit");
  const auto back = read_route(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].lat_deg, route[0].lat_deg);
  EXPECT_EQ(back[0].lon_deg, route[0].lon_deg);
}

TEST_F(RouteFile, KmlTextNamesDocumentAndPlacemarkAndDescribesTheDocument) {
  const std::string text = kml_route_text({{37.5, -122.25}, {37.5001, -122.25}}, "exit-spoof", "the ramp");
  EXPECT_NE(text.find("<Document>\n    <name>exit-spoof</name>\n    <description>the ramp</description>"),
            std::string::npos);
  EXPECT_NE(text.find("<Placemark>\n      <name>exit-spoof</name>"), std::string::npos);
  EXPECT_NE(text.find("<coordinates>-122.25,37.5,0 -122.25,37.500100000000003,0</coordinates>"),
            std::string::npos);
  EXPECT_EQ(kml_route_text({{1.0, 2.0}, {3.0, 4.0}}, "r").find("<description>"), std::string::npos);
}

TEST_F(RouteFile, BrokenXmlNamesFileAndOffset) {
  const auto path = write("bad.kml", "<kml><Document><LineString></Document></kml>");
  EXPECT_THAT(message_of(path), HasSubstr(path.string() + ": broken XML at byte offset"));
}

TEST_F(RouteFile, MissingLineStringIsAnError) {
  EXPECT_THAT(message_of(write("p.kml", "<kml><Point><coordinates>1,2</coordinates></Point></kml>")),
              HasSubstr("LineString/coordinates: no LineString with coordinates"));
  EXPECT_THAT(message_of(write("e.gpx", "<gpx></gpx>")), HasSubstr("no trkpt or rtept points"));
}

TEST_F(RouteFile, FewerThanTwoPointsIsAnError) {
  EXPECT_THAT(
      message_of(write("one.kml", "<kml><LineString><coordinates>1,2,0</coordinates></LineString></kml>")),
      HasSubstr("route: expected at least 2 points, got 1"));
}

TEST_F(RouteFile, OutOfRangeOrNanCoordinatesAreErrors) {
  EXPECT_THAT(message_of(write("far.csv", "lat,lon\n37,-122\n91,-122\n")),
              HasSubstr("point 1: lat 91 lon -122 out of range"));
  EXPECT_THAT(message_of(write("nan.kml",
                               "<kml><LineString><coordinates>1,2 nan,3</coordinates></LineString></kml>")),
              HasSubstr("point 1: lat 3 lon nan out of range"));
  EXPECT_THAT(message_of(write("txt.csv", "lat,lon\n37,-122\n37x,-122\n")),
              HasSubstr("line 3: expected a number, got '37x'"));
}

TEST_F(RouteFile, ReadsTheShippedExitRampRoute) {
  const auto route =
      read_route(std::filesystem::path(GNSSGUARD_SOURCE_DIR) / "data/routes/freeway-exit-spoof.kml");
  ASSERT_GE(route.size(), 2u);
  EXPECT_NEAR(route[0].lat_deg, 37.3273299, 1e-7);
  EXPECT_NEAR(route[0].lon_deg, -122.0673631, 1e-7);
}

TEST_F(RouteFile, UnknownExtensionIsAnError) {
  EXPECT_THAT(message_of(write("r.json", "{}")),
              HasSubstr("unknown route extension '.json', expected .kml, .gpx or .csv"));
}

TEST_F(RouteFile, CsvWithoutLatLonHeaderIsAnError) {
  EXPECT_THAT(message_of(write("h.csv", "x,y\n1,2\n3,4\n")),
              HasSubstr("header: expected lat and lon columns, got 'x,y'"));
}

}  // namespace
}  // namespace gnssguard
