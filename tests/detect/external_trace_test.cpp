// External spoofed traces: a route file maps to one vertex per fix from the onset, an injected
// track written out as a route comes back as the same track, and bad traces are errors naming the
// file and what is wrong.
#include "detection/tracks/external_trace.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "attack/synthetic_drive.hpp"
#include "core/error.hpp"
#include "io/hdf5_writer.hpp"
#include "io/kml_route.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

std::vector<LatLonDeg> spoofed_from_onset(const SpoofedTrack& track) {
  std::vector<LatLonDeg> route;
  for (Eigen::Index i = track.onset_fix; i < track.lat_deg.size(); ++i)
    route.push_back({track.lat_deg[i], track.lon_deg[i]});
  return route;
}

SpoofedTrack rotate_attack(const AlignedSegment& drive) {
  ScenarioSpec spec;
  spec.name = "rotate";
  spec.parameters = RotateParameters{.rate_degps = 5.0};
  spec.onset_s = 20.0;
  return inject_attack(drive, spec, nullptr);
}

std::string error_text(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(ExternalTrace, InjectedTrackWrittenAsKmlComesBackAsTheSameTrack) {
  const AlignedSegment drive = testing::synthetic_drive();
  const SpoofedTrack injected = rotate_attack(drive);
  testing::ScratchDir dir("trace");
  write_kml_route(dir / "rotate.kml", spoofed_from_onset(injected));
  const std::vector<ScenarioTrack> traces = read_external_trace({dir / "rotate.kml", 0, 20.0, ""}, {drive});
  ASSERT_EQ(traces.size(), 1u);
  const SpoofedTrack& trace = traces[0].track;
  EXPECT_EQ(traces[0].name, "trace:rotate");
  EXPECT_EQ(trace.onset_fix, injected.onset_fix);
  EXPECT_EQ(trace.attacked, injected.attacked);
  EXPECT_EQ(trace.lat_deg, injected.lat_deg);  // 17 significant digits: exact
  EXPECT_EQ(trace.lon_deg, injected.lon_deg);
  EXPECT_TRUE(trace.speed_mps.isApprox(injected.speed_mps, 1e-9));
}

TEST(ExternalTrace, ShortRouteIsOneVertexPerFixThenTheReceiverIsCleanAgain) {
  const AlignedSegment drive = testing::synthetic_drive();
  const std::vector<LatLonDeg> route = {{37.73, -122.46}, {37.7301, -122.46}, {37.7302, -122.46}};
  const SpoofedTrack track = route_trace_track(drive, route, 100, "three.kml");
  for (Eigen::Index i = 0; i < drive.fix_count(); ++i) {
    const bool on_trace = i >= 100 && i < 103;
    EXPECT_EQ(track.attacked[static_cast<std::size_t>(i)], on_trace ? 1 : 0) << i;
    if (on_trace) {
      EXPECT_EQ(track.lat_deg[i], route[static_cast<std::size_t>(i - 100)].lat_deg);
    } else {
      EXPECT_EQ(track.lat_deg[i], drive.lat_deg[i]);
    }
  }
  // The reported speed is the fake's own step / dt: 0.0001 deg of latitude (11.1 m) per 0.1 s.
  EXPECT_NEAR(track.speed_mps[100], haversine_distance_m(37.73, -122.46, 37.7301, -122.46) / drive.dt_s[100],
              1e-9);
}

TEST(ExternalTrace, RouteLongerThanTheRestOfTheSegmentIsAnErrorNamingTheFile) {
  const AlignedSegment drive = testing::synthetic_drive();
  std::vector<LatLonDeg> route;
  for (int k = 0; k < 50; ++k) route.push_back({37.73 + 1e-5 * k, -122.46});
  const std::string message =
      error_text([&] { route_trace_track(drive, route, drive.fix_count() - 20, "long.gpx"); });
  EXPECT_NE(message.find("long.gpx"), std::string::npos) << message;
  EXPECT_NE(message.find("50 vertices"), std::string::npos) << message;
  EXPECT_NE(message.find("20 fixes"), std::string::npos) << message;
  EXPECT_THROW(route_trace_track(drive, {{37.73, -122.46}}, 10, "one.kml"),
               DataError);  // fewer than 2 vertices
}

TEST(ExternalTrace, OnsetIsTheFixNearestTheFirstVertexUnlessGivenAndFarStartsAreRefused) {
  const AlignedSegment drive = testing::synthetic_drive();
  const std::vector<LatLonDeg> on_road = {{drive.lat_deg[250], drive.lon_deg[250]},
                                          {drive.lat_deg[251], drive.lon_deg[251]}};
  EXPECT_EQ(route_trace_onset_fix(drive, on_road, std::nullopt, "r.kml"), 250);
  EXPECT_EQ(route_trace_onset_fix(drive, on_road, 0.0, "r.kml"), 0);
  const std::vector<LatLonDeg> elsewhere = {{38.5, -121.0}, {38.5001, -121.0}};
  const std::string message =
      error_text([&] { route_trace_onset_fix(drive, elsewhere, std::nullopt, "far.kml"); });
  EXPECT_NE(message.find("far.kml"), std::string::npos) << message;
  EXPECT_NE(message.find("--onset-s"), std::string::npos) << message;
  EXPECT_THROW(route_trace_onset_fix(drive, on_road, 1000.0, "r.kml"), DataError);  // past the last fix
}

TEST(ExternalTrace, RouteFileWithOutOfRangeCoordinatesIsAnErrorNamingTheFile) {
  const AlignedSegment drive = testing::synthetic_drive();
  testing::ScratchDir dir("trace");
  std::ofstream(dir / "bad.csv") << "lat,lon\n37.73,-122.46\n97.0,-122.46\n";
  const std::string message = error_text([&] {
    read_external_trace({dir / "bad.csv", 0, 20.0, ""}, {drive});
  });
  EXPECT_NE(message.find("bad.csv"), std::string::npos) << message;
  EXPECT_THROW(read_external_trace({dir / "bad.csv", std::nullopt, 20.0, ""}, {drive}),
               ConfigError);                                                                // no segment
  EXPECT_THROW(read_external_trace({dir / "bad.csv", 3, 20.0, ""}, {drive}), ConfigError);  // no such segment
  EXPECT_THROW(read_external_trace({dir / "missing.kml", 0, 20.0, ""}, {drive}), DataError);
}

/// An attacks.h5-layout file with one scenario on segment 0, spoiled by `spoil`.
fs::path write_attack_layout(const fs::path& path, const AlignedSegment& drive, const SpoofedTrack& track,
                             const std::function<void(Hdf5Writer&, Eigen::VectorXd&)>& spoil = {}) {
  Hdf5Writer writer(path);
  Eigen::VectorXd lat = track.lat_deg;
  if (spoil) spoil(writer, lat);
  writer.write("/scenarios/0/spoofed_lat_deg", lat, {"deg", {}, ""});
  writer.write("/scenarios/0/spoofed_lon_deg", track.lon_deg, {"deg", {}, ""});
  writer.write("/scenarios/0/attacked", track.attacked, {"1", {}, ""});
  writer.write("/scenarios/0/t_boot_s", drive.t_boot_s, {"s", {}, ""});
  writer.set_attribute("/scenarios/0", "name", std::string("mine"));
  writer.set_attribute("/scenarios/0", "segment", std::int64_t{0});
  writer.set_attribute("/scenarios/0", "onset_fix", static_cast<std::int64_t>(track.onset_fix));
  writer.commit();
  return path;
}

TEST(ExternalTrace, AttackLayoutFileReadsBackItsTrackWithoutTheOptionalDatasets) {
  const AlignedSegment drive = testing::synthetic_drive();
  const SpoofedTrack injected = rotate_attack(drive);
  testing::ScratchDir dir("trace");
  const std::vector<ScenarioTrack> traces = read_external_trace(
      {write_attack_layout(dir / "mine.h5", drive, injected), std::nullopt, std::nullopt, ""}, {drive});
  ASSERT_EQ(traces.size(), 1u);
  EXPECT_EQ(traces[0].name, "trace:mine/mine");
  EXPECT_EQ(traces[0].track.lat_deg, injected.lat_deg);
  EXPECT_EQ(traces[0].track.onset_fix, injected.onset_fix);
  EXPECT_TRUE(
      traces[0].track.speed_mps.isApprox(injected.speed_mps, 1e-9));  // computed as inject_attack does
  // Segment and onset belong to the file: giving them is a mistake, not silently ignored.
  EXPECT_THROW(read_external_trace({dir / "mine.h5", 0, std::nullopt, ""}, {drive}), ConfigError);
}

TEST(ExternalTrace, AttackLayoutFilesWithTheWrongLayoutAreErrorsNamingFileAndDataset) {
  const AlignedSegment drive = testing::synthetic_drive();
  const SpoofedTrack injected = rotate_attack(drive);
  testing::ScratchDir dir("trace");
  auto message_for = [&](const std::string& name,
                         const std::function<void(Hdf5Writer&, Eigen::VectorXd&)>& spoil) {
    const fs::path file = write_attack_layout(dir / name, drive, injected, spoil);
    return error_text([&] { read_attack_tracks(file, {drive}); });
  };
  const std::string short_trace = message_for(
      "short.h5", [](Hdf5Writer&, Eigen::VectorXd& lat) { lat.conservativeResize(lat.size() - 5); });
  EXPECT_NE(short_trace.find("short.h5"), std::string::npos) << short_trace;
  EXPECT_NE(short_trace.find("/scenarios/0/spoofed_lat_deg"), std::string::npos) << short_trace;
  const std::string out_of_range =
      message_for("range.h5", [](Hdf5Writer&, Eigen::VectorXd& lat) { lat[300] = 91.0; });
  EXPECT_NE(out_of_range.find("range.h5"), std::string::npos) << out_of_range;
  EXPECT_NE(out_of_range.find("fix 300"), std::string::npos) << out_of_range;
  const std::string not_a_number =
      message_for("nan.h5", [](Hdf5Writer&, Eigen::VectorXd& lat) { lat[10] = NAN; });
  EXPECT_NE(not_a_number.find("fix 10"), std::string::npos) << not_a_number;

  AlignedSegment other_drive = drive;
  other_drive.t_boot_s.array() += 50.0;
  const fs::path good = write_attack_layout(dir / "good.h5", drive, injected);
  const std::string other = error_text([&] { read_attack_tracks(good, {other_drive}); });
  EXPECT_NE(other.find("another drive"), std::string::npos) << other;
  const std::string no_segment = error_text([&] { read_attack_tracks(good, {}); });
  EXPECT_NE(no_segment.find("segment 0 not in align.h5"), std::string::npos) << no_segment;

  {
    Hdf5Writer writer(dir / "empty.h5");
    writer.write("/positions", drive.lat_deg, {"deg", {}, ""});
    writer.commit();
  }
  const std::string no_scenarios = error_text([&] { read_attack_tracks(dir / "empty.h5", {drive}); });
  EXPECT_NE(no_scenarios.find("empty.h5"), std::string::npos) << no_scenarios;
  EXPECT_NE(no_scenarios.find("attacks.h5 layout"), std::string::npos) << no_scenarios;
}

}  // namespace
}  // namespace gnssguard
