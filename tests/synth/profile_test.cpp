// Receiver and vehicle profiles: each property a profile sets is in the files written, the
// default profile changes nothing, and the manifest keys are read and checked.
#include "synth/profile.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <numeric>

#include "core/error.hpp"
#include "ingest/segment_reader.hpp"
#include "io/npy.hpp"
#include "support/test_support.hpp"
#include "synth/calibration.hpp"
#include "synth/synthetic_tree.hpp"

namespace gnssguard::synth {
namespace {

namespace fs = std::filesystem;

// A straight drive at a constant yaw rate and speed (or a speed ramp), on the internal 200 Hz grid.
TrajectoryWindow constant_motion(double speed_mps, double accel_mps2, double yaw_rate_radps, double seconds) {
  std::vector<TrueState> states;
  for (int k = 0; k <= static_cast<int>(seconds * 200.0); ++k) {
    TrueState s;
    s.t_s = 100.0 + k / 200.0;
    s.speed_mps = speed_mps + accel_mps2 * (s.t_s - 100.0);
    s.accel_forward_mps2 = accel_mps2;
    s.yaw_rate_radps = yaw_rate_radps;
    s.pose.yaw_rad = yaw_rate_radps * (s.t_s - 100.0);
    s.pose.east_m = speed_mps * (s.t_s - 100.0);
    states.push_back(s);
  }
  return TrajectoryWindow(std::move(states));
}

SynthProfile phone() { return named_profile("phone-urban", "m.toml", "synth.profile"); }

std::vector<double> column(const NpyArray& array, std::size_t col) {
  std::vector<double> values;
  for (std::size_t r = 0; r < array.shape[0]; ++r) values.push_back(array.at(r, col));
  return values;
}

double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

TEST(SynthProfile, CommaProfileIsTheDefaultParameters) {
  const SynthProfile comma = named_profile("comma", "m.toml", "synth.profile");
  const SensorParameters defaults;
  EXPECT_EQ(comma.sensors.position_decimals, 7);
  EXPECT_EQ(comma.sensors.gyro_rate_hz, 0.0);
  EXPECT_EQ(comma.sensors.gyro_scale, 1.0);
  EXPECT_EQ(comma.sensors.can_latency_s, 0.0);
  EXPECT_EQ(comma.sensors.can_speed_scale, defaults.can_speed_scale);
  EXPECT_EQ(comma.driver.stop_duration_max_s, DriverParameters{}.stop_duration_max_s);
}

TEST(SynthProfile, PhoneGyroSamplesAtTenHertzOnItsOwnClockAndTheAccelerometerStaysAt104) {
  SegmentArrays out;
  VehicleSensors sensors(phone().sensors, 3, 100.0);
  sensors.generate(constant_motion(8.0, 0.0, 0.2, 30.0), 100.0, 129.0, out);
  const NpyArray& gyro_t = out.streams.at("processed_log/IMU/gyro").t;
  const NpyArray& accel_t = out.streams.at("processed_log/IMU/accelerometer").t;
  EXPECT_NEAR(static_cast<double>(gyro_t.shape[0]), 290.0, 1.0);
  EXPECT_NEAR(static_cast<double>(accel_t.shape[0]), 29.0 / 0.0096, 2.0);
  EXPECT_EQ(out.streams.at("processed_log/IMU/gyro").value.shape,
            (std::vector<std::size_t>{gyro_t.shape[0], 3}));
}

TEST(SynthProfile, GyroReadsTheYawRateTimesItsScalePlusItsBias) {
  SensorParameters p = phone().sensors;
  p.gyro_scale_sigma = 0.0;
  p.gyro_wobble_radps = 0.0;
  p.gyro_scale = 0.8;
  p.gyro_bias_radps[2] = 0.002;
  SegmentArrays out;
  VehicleSensors sensors(p, 5, 100.0);
  sensors.generate(constant_motion(8.0, 0.0, 0.3, 60.0), 100.0, 159.0, out);
  // Down axis: clockwise positive, so a counter-clockwise 0.3 rad/s reads -0.24 + bias.
  EXPECT_NEAR(mean(column(out.streams.at("processed_log/IMU/gyro").value, 2)), -0.8 * 0.3 + 0.002, 0.002);
}

TEST(SynthProfile, PhoneGyroErrorGrowsWithTheTurnAndItsBiasIsATenthOfADegreePerSecond) {
  const SensorParameters p = phone().sensors;
  EXPECT_NEAR(p.gyro_bias_radps[2], -0.1 * M_PI / 180.0, 1e-12);
  EXPECT_GE(p.gyro_scale, 0.8);
  EXPECT_LE(p.gyro_scale, 0.9);
  SegmentArrays out;
  VehicleSensors sensors(p, 7, 100.0);
  sensors.generate(constant_motion(8.0, 0.0, 0.3, 300.0), 100.0, 399.0, out);
  const std::vector<double> down = column(out.streams.at("processed_log/IMU/gyro").value, 2);
  // Mean: the set scale and bias; the spread: far beyond the comma gyro's 0.003 rad/s.
  EXPECT_NEAR(mean(down), -p.gyro_scale * 0.3 + p.gyro_bias_radps[2], 0.02);
  double square_sum = 0.0;
  for (double d : down) square_sum += (d - mean(down)) * (d - mean(down));
  EXPECT_GT(std::sqrt(square_sum / static_cast<double>(down.size())), 0.03);
}

TEST(SynthProfile, CanSpeedIsScaledAndLate) {
  SensorParameters p = phone().sensors;
  p.can_speed_scale = 0.98;
  p.can_latency_s = 0.1;
  SegmentArrays out;
  VehicleSensors sensors(p, 9, 100.0);
  sensors.generate(constant_motion(5.0, 0.5, 0.0, 20.0), 100.5, 119.0, out);  // speed 5 + 0.5 (t - 100)
  const NpyArray& t = out.streams.at("processed_log/CAN/speed").t;
  const NpyArray& v = out.streams.at("processed_log/CAN/speed").value;
  double late = 0.0, on_time = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < t.shape[0]; ++k) {
    if (t.values[k] < 101.0) continue;  // the truth window starts at 100 s
    late += v.values[k] - 0.98 * (5.0 + 0.5 * (t.values[k] - 0.1 - 100.0));
    on_time += v.values[k] - 0.98 * (5.0 + 0.5 * (t.values[k] - 100.0));
    ++n;
  }
  EXPECT_NEAR(late / static_cast<double>(n), 0.0, 0.005);
  EXPECT_NEAR(on_time / static_cast<double>(n), -0.98 * 0.5 * 0.1, 0.005);
}

// The standing and moving fixes of one phone-urban and one comma drive of the urban road.
class ProfileTree : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new gnssguard::testing::ScratchDir("synth_profile");
    for (const std::string profile : {"phone-urban", "comma"}) {
      SynthOptions options;
      options.road = "urban";
      options.profile = named_profile(profile, "m.toml", "synth.profile");
      options.output_dir = scratch_->path() / profile;
      options.segments = 6;
      options.segments_per_route = 6;
      options.seed = 2;
      segments_[profile] = write_synthetic_tree(options).segment_dirs;
    }
  }
  static void TearDownTestSuite() { delete scratch_; }
  static gnssguard::testing::ScratchDir* scratch_;
  static std::map<std::string, std::vector<fs::path>> segments_;
};
gnssguard::testing::ScratchDir* ProfileTree::scratch_ = nullptr;
std::map<std::string, std::vector<fs::path>> ProfileTree::segments_;

// Fixes while the truth stands (|v| < 0.01 m/s on the nearest frame) and how many repeat the previous fix
// exactly.
struct StandingFixes {
  std::size_t fixes = 0, standing = 0, standing_repeats = 0, standing_pairs = 0;
};

StandingFixes standing_fixes(const std::vector<fs::path>& segments) {
  StandingFixes result;
  for (const fs::path& dir : segments) {
    const SegmentStreams streams = read_segment(dir);
    const auto& fixes = streams.gnss_ublox;
    const auto& pose = *streams.global_pose;
    bool previous_standing = false;
    for (Eigen::Index i = 0; i < fixes.value.rows(); ++i) {
      const double utc_s = fixes.value(i, 3) / 1000.0;
      // Truth speed at the fix: the frame nearest its GPS time.
      Eigen::Index nearest = 0;
      double best = 1e9;
      for (Eigen::Index k = 0; k < pose.gps_time_s.size(); ++k) {
        const double d = std::abs(pose.gps_time_s(k) + kGpsEpochUnixS - kGpsMinusUtcS - utc_s);
        if (d < best) best = d, nearest = k;
      }
      const bool standing = pose.velocity_ecef_mps.row(nearest).norm() < 0.01;
      ++result.fixes;
      if (standing) ++result.standing;
      if (standing && previous_standing) {
        ++result.standing_pairs;
        if (fixes.value(i, 0) == fixes.value(i - 1, 0) && fixes.value(i, 1) == fixes.value(i - 1, 1))
          ++result.standing_repeats;
      }
      previous_standing = standing;
    }
  }
  return result;
}

TEST_F(ProfileTree, QuantisedFixesAreMultiplesOfOneMicrodegree) {
  for (const fs::path& dir : segments_["phone-urban"]) {
    const SegmentStreams streams = read_segment(dir);
    for (Eigen::Index i = 0; i < streams.gnss_ublox.value.rows(); ++i) {
      for (int c : {0, 1}) {
        const double micro = streams.gnss_ublox.value(i, c) * 1e6;
        ASSERT_NEAR(micro, std::round(micro), 1e-6) << dir << " fix " << i;
      }
    }
  }
  // The comma receiver writes 1e-7 deg: most of its fixes are not whole microdegrees.
  const SegmentStreams comma = read_segment(segments_["comma"][0]);
  int whole = 0;
  for (Eigen::Index i = 0; i < comma.gnss_ublox.value.rows(); ++i) {
    const double micro = comma.gnss_ublox.value(i, 0) * 1e6;
    whole += std::abs(micro - std::round(micro)) < 1e-6 ? 1 : 0;
  }
  EXPECT_LT(whole, comma.gnss_ublox.value.rows() / 5);
}

TEST_F(ProfileTree, StandingFixesRepeatExactlyOnlyWithThePhoneProfile) {
  const StandingFixes phone_fixes = standing_fixes(segments_["phone-urban"]);
  ASSERT_GT(phone_fixes.standing_pairs, 100u);
  EXPECT_EQ(phone_fixes.standing_repeats, phone_fixes.standing_pairs);
  const StandingFixes comma_fixes = standing_fixes(segments_["comma"]);
  ASSERT_GT(comma_fixes.standing_pairs, 10u);
  EXPECT_LT(comma_fixes.standing_repeats, comma_fixes.standing_pairs / 2);
}

TEST_F(ProfileTree, PhoneUrbanDriveStandsAboutAQuarterOfTheTime) {
  const StandingFixes fixes = standing_fixes(segments_["phone-urban"]);
  const double fraction = static_cast<double>(fixes.standing) / static_cast<double>(fixes.fixes);
  EXPECT_GT(fraction, 0.15);
  EXPECT_LT(fraction, 0.38);
  const StandingFixes comma_fixes = standing_fixes(segments_["comma"]);
  EXPECT_LT(static_cast<double>(comma_fixes.standing) / static_cast<double>(comma_fixes.fixes),
            fraction * 0.6);
}

TEST_F(ProfileTree, PhoneGyroCorrelatesWithTheYawRateAsAPhoneDoes) {
  double correlation = 0.0, comma_correlation = 0.0;
  for (std::size_t k = 0; k < segments_["phone-urban"].size(); ++k) {
    correlation += measure_segment_statistics(segments_["phone-urban"][k]).yaw_rate_gyro_correlation / 6.0;
    comma_correlation += measure_segment_statistics(segments_["comma"][k]).yaw_rate_gyro_correlation / 6.0;
  }
  EXPECT_GT(correlation, 0.78);
  EXPECT_LT(correlation, 0.93);
  EXPECT_GT(comma_correlation, 0.97);
}

TEST_F(ProfileTree, PhoneCanSpeedReadsOnePointFivePercentLow) {
  const SegmentStatistics statistics = measure_segment_statistics(segments_["phone-urban"][1]);
  EXPECT_NEAR(statistics.can_gnss_speed_ratio, 0.985, 0.006);
}

TEST(SynthProfileManifest, ProfileAndOverridesAreReadFromSynth) {
  Manifest manifest = Manifest::parse(
      "[synth]\nprofile = \"phone-urban\"\ngyro_scale = 0.9\ncan_latency_s = 0.02\n", "m.toml");
  ManifestSection section = manifest.section("synth");
  const SynthOptions options = SynthOptions::from_manifest(section);
  EXPECT_EQ(options.profile.name, "phone-urban");
  EXPECT_EQ(options.profile.sensors.position_decimals, 6);
  EXPECT_EQ(options.profile.sensors.gyro_scale, 0.9);
  EXPECT_EQ(options.profile.sensors.can_latency_s, 0.02);
  EXPECT_EQ(options.profile.sensors.gyro_rate_hz, 10.0);
}

TEST(SynthProfileManifest, UnknownProfileAndDriveWithoutSegmentsNameTheirKeys) {
  Manifest unknown = Manifest::parse("[synth]\nprofile = \"tractor\"\n", "m.toml");
  ManifestSection a = unknown.section("synth");
  EXPECT_THROW(SynthOptions::from_manifest(a), ConfigError);
  Manifest no_segments = Manifest::parse("[synth]\n[[synth.drive]]\nroad = \"urban\"\n", "m.toml");
  ManifestSection b = no_segments.section("synth");
  try {
    SynthOptions::from_manifest(b);
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("segments"), std::string::npos) << error.what();
  }
  Manifest bad_dongle =
      Manifest::parse("[synth]\n[[synth.drive]]\nsegments = 1\ndongle = \"xyz\"\n", "m.toml");
  ManifestSection c = bad_dongle.section("synth");
  EXPECT_THROW(SynthOptions::from_manifest(c), ConfigError);
}

TEST(SynthProfileManifest, ValidateNamesTheManifestAndTheDriveOfADongleGivenTwice) {
  Manifest twice = Manifest::parse(
      "[synth]\n[[synth.drive]]\nsegments = 1\ndongle = \"00000000000000aa\"\n"
      "[[synth.drive]]\nsegments = 1\ndongle = \"00000000000000aa\"\n",
      "m.toml");
  ManifestSection section = twice.section("synth");
  EXPECT_THAT([&] { SynthOptions::from_manifest(section); },
              ::testing::ThrowsMessage<ConfigError>(::testing::StrEq(
                  "m.toml: synth.drive[1].dongle: \"00000000000000aa\" is given to two drives")));
  SynthOptions options;
  options.manifest_file = "m.toml";
  options.segments = 0;  // as a --segments on the command line could set it
  EXPECT_THAT([&] { options.validate(); }, ::testing::ThrowsMessage<ConfigError>(::testing::StrEq(
                                               "m.toml: synth.segments: 0 is outside [1, 100000]")));
}

TEST(SynthProfileManifest, DrivesWriteTheirCarsRoutesOneAfterAnother) {
  gnssguard::testing::ScratchDir scratch("synth_drives");
  Manifest manifest = Manifest::parse(
      "[synth]\nsegments_per_route = 2\nduration_s = 10\n"
      "[[synth.drive]]\nsegments = 3\ndongle = \"00000000000000aa\"\n"
      "[[synth.drive]]\nroad = \"urban\"\nprofile = \"phone-urban\"\nsegments = 2\ndongle = "
      "\"00000000000000bb\"\n",
      "m.toml");
  ManifestSection section = manifest.section("synth");
  SynthOptions options = SynthOptions::from_manifest(section);
  options.output_dir = scratch / "tree";
  const SynthSummary summary = write_synthetic_tree(options);
  ASSERT_EQ(summary.segment_dirs.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    const std::string route = summary.segment_dirs[k].parent_path().filename().string();
    EXPECT_EQ(route.substr(0, 17), k < 3 ? "00000000000000aa|" : "00000000000000bb|") << route;
  }
  // The urban car's fixes are whole microdegrees, the freeway car's are not; both read by ingest.
  const SegmentStreams urban = read_segment(summary.segment_dirs[4]);
  const double micro = urban.gnss_ublox.value(3, 0) * 1e6;
  EXPECT_NEAR(micro, std::round(micro), 1e-6);
  EXPECT_TRUE(urban.gyro.has_value());
}

}  // namespace
}  // namespace gnssguard::synth
