// ingest's CSV drives (format = "csv"): the table reader and its located errors, time formats,
// units, sample selection, the IMU mounting, and whole drives cut into comma2k19-shaped segments.
#include "ingest/csv/csv_drive.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include "core/error.hpp"
#include "core/manifest.hpp"
#include "ingest/csv/csv_table.hpp"
#include "ingest/csv/csv_time.hpp"
#include "ingest/csv/csv_units.hpp"
#include "ingest/csv/imu_mounting.hpp"
#include "ingest/csv/sample_selection.hpp"
#include "ingest/ingest_file.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(CsvTable, ReadsQuotedCellsAndSkipsBlankLines) {
  const CsvTable table = parse_csv_table("a,\"b, c\",d\r\n\n1,\"say \"\"hi\"\"\",3\n", "f.csv");
  ASSERT_EQ(table.header.size(), 3u);
  EXPECT_EQ(table.header[1], "b, c");
  ASSERT_EQ(table.rows.size(), 1u);
  EXPECT_EQ(table.rows[0][1], "say \"hi\"");
  EXPECT_EQ(table.line_of_row[0], 3u);
  EXPECT_EQ(table.number(0, table.column("d")), 3.0);
}

TEST(CsvTable, AMissingColumnNamesTheFileRowOneAndTheColumn) {
  const CsvTable table = parse_csv_table("a,b\n1,2\n", "drive.csv");
  EXPECT_EQ(error_of([&] { table.column("Speed (MPH)"); }),
            "drive.csv: row 1: no column \"Speed (MPH)\" in the header");
}

TEST(CsvTable, ANonNumberNamesTheFileRowAndColumn) {
  const CsvTable table = parse_csv_table("a,b\n1,2\n3,fast\n4,nan\n", "drive.csv");
  EXPECT_EQ(error_of([&] { table.number(1, 1); }),
            "drive.csv: row 3, column \"b\": \"fast\" is not a finite number");
  EXPECT_NE(error_of([&] { table.number(2, 1); }).find("row 4, column \"b\""), std::string::npos);
  EXPECT_EQ(table.number(1, 0), 3.0);
}

TEST(CsvTable, ARowWithAnotherCellCountIsAnError) {
  EXPECT_EQ(error_of([] { parse_csv_table("a,b\n1,2,3\n", "x.csv"); }),
            "x.csv: row 2: 3 cells, the header has 2");
  EXPECT_EQ(error_of([] { parse_csv_table("", "x.csv"); }), "x.csv: empty file: no header row");
}

TEST(CsvTime, WallClockAndIso8601AreUtcSeconds) {
  // 2018-04-08 10:31:37 UTC is 1523183497 s after the epoch.
  EXPECT_EQ(*parse_utc_seconds("2018-04-08 10:31:37.090666", TimeFormat::wall_clock),
            1523183497.0 + 0.090666);
  EXPECT_EQ(*parse_utc_seconds("2018-04-08T10:31:37Z", TimeFormat::iso8601), 1523183497.0);
  EXPECT_EQ(*parse_utc_seconds("2018-04-08T05:31:37.5-05:00", TimeFormat::iso8601), 1523183497.5);
  EXPECT_EQ(*parse_utc_seconds("2000-02-29 00:00:00", TimeFormat::wall_clock), 951782400.0);
}

TEST(CsvTime, NotATimeIsNullopt) {
  EXPECT_FALSE(parse_utc_seconds("2018-04-31 10:00:00", TimeFormat::wall_clock));  // no 31 April
  EXPECT_FALSE(parse_utc_seconds("2018-04-08 10:31", TimeFormat::wall_clock));
  EXPECT_FALSE(parse_utc_seconds("2018-04-08T10:31:37Z", TimeFormat::wall_clock));
  EXPECT_FALSE(parse_utc_seconds("1523183497.0", TimeFormat::iso8601));
}

TEST(CsvUnits, FactorsTurnUnitsIntoStoredOnes) {
  EXPECT_EQ(*unit_factor(Quantity::speed, "mph"), 0.44704);
  EXPECT_DOUBLE_EQ(*unit_factor(Quantity::speed, "km/h"), 1.0 / 3.6);
  EXPECT_EQ(*unit_factor(Quantity::acceleration, "g"), 9.80665);
  EXPECT_DOUBLE_EQ(*unit_factor(Quantity::angular_rate, "deg/s"), std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(*unit_factor(Quantity::angle, "rad"), 180.0 / std::numbers::pi);
  EXPECT_FALSE(unit_factor(Quantity::speed, "knots"));
  EXPECT_FALSE(unit_factor(Quantity::speed, "deg"));
}

TEST(CsvUnits, HeadersSpellTheirUnitInParentheses) {
  EXPECT_EQ(unit_in_header("Speed (MPH)"), "mph");
  EXPECT_EQ(unit_in_header("Latitude / Y Position (Degrees)"), "deg");
  EXPECT_EQ(unit_in_header("locationCourse(\xC2\xB0)"), "deg");
  EXPECT_EQ(unit_in_header("gyroRotationX(rad/s)"), "rad/s");
  EXPECT_EQ(unit_in_header("Steering Angle"), "");
}

TEST(SampleSelection, GridKeepsTheRowsOnTheGridAmongOtherStreamsEvents) {
  // A 10 Hz grid at phase 0.0907 s, with rows of other inputs in between.
  std::vector<double> t;
  std::mt19937 random(3);
  std::uniform_real_distribution<double> anywhere(0.0, 0.1);
  for (int k = 0; k < 200; ++k) {
    t.push_back(1000.0907 + 0.1 * k + (k % 7 == 0 ? 2e-4 : 0.0));
    if (k % 3 == 0) t.push_back(1000.0907 + 0.1 * k + 0.003 + anywhere(random) * 0.9);
  }
  std::sort(t.begin(), t.end());
  const Eigen::VectorXd times = Eigen::Map<Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
  SampleSelection grid;
  grid.rule = SampleRule::grid_s;
  const std::vector<std::size_t> kept = select_samples(times, Eigen::MatrixXd::Zero(times.size(), 1), grid);
  ASSERT_EQ(kept.size(), 200u);
  for (std::size_t k = 0; k < kept.size(); ++k)
    EXPECT_NEAR(times[static_cast<Eigen::Index>(kept[k])], 1000.0907 + 0.1 * static_cast<double>(k), 3e-4);
}

TEST(SampleSelection, RateAndValueChangedRules) {
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(11, 0.0, 1.0);  // 10 Hz rows
  Eigen::MatrixXd v(11, 1);
  v << 1, 1, 2, 2, 2, 3, 3, 1, 1, 1, 4;
  SampleSelection rate;
  rate.rule = SampleRule::rate_hz;
  rate.rate_hz = 5.0;
  EXPECT_EQ(select_samples(t, v, rate), (std::vector<std::size_t>{0, 2, 4, 6, 8, 10}));
  SampleSelection changed;
  changed.rule = SampleRule::value_changed;
  EXPECT_EQ(select_samples(t, v, changed), (std::vector<std::size_t>{0, 2, 5, 7, 10}));
  EXPECT_EQ(select_samples(t, v, SampleSelection{}).size(), 11u);
}

TEST(ImuMounting, RollPitchYawComposeInAerospaceOrder) {
  const CarFromDevice yaw90 = car_from_device_rpy(0.0, 0.0, 90.0);
  EXPECT_TRUE((yaw90 * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_NEAR(rotation_angle_between_deg(car_from_device_rpy(10, 20, 30), car_from_device_rpy(10, 20, 30)),
              0.0, 1e-6);
  EXPECT_NEAR(rotation_angle_between_deg(yaw90, CarFromDevice::Identity()), 90.0, 1e-9);
}

/// A drive in car axes (standing, speeding up, cruising through a turn, braking) seen by a device
/// turned by `car_from_device`, with accelerometer noise: specific force, m/s^2.
void synthetic_rotated_drive(const CarFromDevice& car_from_device, Eigen::MatrixXd& accel_device,
                             Eigen::VectorXd& speed, Eigen::VectorXd& rate) {
  const int n = 4000;  // 40 s at 100 Hz
  accel_device.resize(n, 3);
  speed.resize(n);
  rate.resize(n);
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  double v = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = i * 0.01;
    const double a = t < 5 ? 0.0 : t < 15 ? 2.0 : t < 25 ? 0.0 : t < 33 ? -2.5 : 0.0;
    const double lateral = (t > 15 && t < 25) ? 3.0 * std::sin(t) : 0.0;
    speed[i] = v;
    rate[i] = a;
    const Eigen::Vector3d car(a + noise(random), lateral + noise(random), -9.80665 + noise(random));
    accel_device.row(i) = (car_from_device.transpose() * car).transpose();
    v = std::max(0.0, v + a * 0.01);
  }
}

TEST(ImuMounting, TheEstimateRecoversAKnownRotationWithinHalfADegree) {
  for (const Eigen::Vector3d& rpy : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(-80, 5, 170),
                                     Eigen::Vector3d(30, -60, -45), Eigen::Vector3d(175, 10, 90)}) {
    const CarFromDevice truth = car_from_device_rpy(rpy[0], rpy[1], rpy[2]);
    Eigen::MatrixXd accel;
    Eigen::VectorXd speed;
    Eigen::VectorXd rate;
    synthetic_rotated_drive(truth, accel, speed, rate);
    const MountingEstimate estimate = estimate_mounting(accel, speed, rate, {}, "phone.csv");
    EXPECT_LT(rotation_angle_between_deg(estimate.car_from_device, truth), 0.5) << rpy.transpose();
    EXPECT_NEAR(estimate.gravity_mps2, 9.80665, 0.01);
    EXPECT_GT(estimate.standing_samples, 500u);
  }
}

TEST(ImuMounting, ADriveThatNeverStandsCannotBeEstimated) {
  Eigen::MatrixXd accel;
  Eigen::VectorXd speed;
  Eigen::VectorXd rate;
  synthetic_rotated_drive(CarFromDevice::Identity(), accel, speed, rate);
  speed.setConstant(10.0);
  EXPECT_NE(
      error_of([&] { estimate_mounting(accel, speed, rate, {}, "phone.csv"); }).find("0 samples standing"),
      std::string::npos);
}

/// A small two-file drive: a logger at 20 Hz with fixes on every other row, a phone at 50 Hz whose
/// clock runs 2 s behind, turned 90 degrees (its x to the car's right).
struct SmallDrive {
  testing::ScratchDir dir{"csv-drive"};
  std::string manifest;

  explicit SmallDrive(double seconds = 130.0) {
    std::ofstream car(dir / "car.csv");
    car << "time_s,lat,lon,Speed (km/h),steer,ax\n";
    for (int i = 0; i * 0.05 < seconds; ++i) {
      const double t = 100.0 + i * 0.05;
      car << fmt::format("{:.3f},{:.7f},{:.7f},{:.2f},{:.1f},{:.3f}\n", t, 48.0 + 1e-5 * i, 11.0,
                         36.0 + (i % 2), 5.0, 0.1);
    }
    std::ofstream phone(dir / "phone_1.csv");
    phone << "ts,gx,gy,gz,rx,ry,rz\n";
    for (int ms = 0; ms < seconds * 1000; ms += 20)
      phone << fmt::format("2020-01-01T00:{:02d}:{:02d}.{:03d}Z,0,0,1,0.1,0.2,0.3\n", ms / 60000,
                           ms % 60000 / 1000, ms % 1000);
    manifest = R"toml([ingest]
format = "csv"
[[ingest.stream]]
kind = "gnss"
file = "car.csv"
time = "time_s"
select = "rate_hz"
rate_hz = 10.0
tolerance_s = 0.01
lat = { column = "lat", unit = "deg" }
lon = { column = "lon", unit = "deg" }
speed = { from_track = true }
bearing = { from_track = true }
altitude = { value = 100.0, unit = "ft" }
[[ingest.stream]]
kind = "can_speed"
file = "car.csv"
time = "time_s"
speed = { column = "Speed (km/h)" }
[[ingest.stream]]
kind = "steering"
file = "car.csv"
time = "time_s"
angle = { column = "steer", unit = "deg", scale = -1.0 }
[[ingest.stream]]
kind = "accelerometer"
file = "car.csv"
time = "time_s"
forward = { column = "ax", unit = "g" }
right = { value = 0.0, unit = "g" }
down = { value = -1.0, unit = "g" }
[[ingest.stream]]
kind = "gyro"
file = "phone_*.csv"
time = "ts"
time_format = "iso8601"
clock_offset_s = -1577836700.0
mounting = "given"
mounting_rpy_deg = [0.0, 0.0, 90.0]
gravity = { x = "gx", y = "gy", z = "gz" }
x = { column = "rx", unit = "rad/s" }
y = { column = "ry", unit = "rad/s" }
z = { column = "rz", unit = "deg/s" }
)toml";
  }

  IngestOptions options(const std::string& text) const {
    const Manifest parsed = Manifest::parse(text, "m.toml");
    return IngestOptions::from_manifest(parsed.section("ingest"));
  }
  std::vector<SegmentStreams> segments(const std::string& text) const {
    const IngestOptions o = options(text);
    return cut_csv_drive(read_csv_drive_streams(dir.path(), o.csv), o.csv, "drive");
  }
};

TEST(CsvDrive, TheDriveIsCutIntoOneMinuteSegmentsOfCommaShape) {
  const SmallDrive drive;
  const std::vector<SegmentStreams> segments = drive.segments(drive.manifest);
  ASSERT_EQ(segments.size(), 3u);  // 130 s: 60 + 60 + 10
  EXPECT_EQ(segments[0].source, "drive#0");
  EXPECT_EQ(segments[0].gnss_ublox.size(), 600);
  EXPECT_EQ(segments[2].gnss_ublox.size(), 100);
  EXPECT_EQ(segments[0].gnss_ublox.columns, gnss_ublox_columns());
  EXPECT_EQ(segments[1].gnss_ublox.t_boot_s[0], 60.0);
  // CAN reaches 1 s past the fixes on both sides; boot time is seconds since the first sample.
  EXPECT_NEAR(segments[1].can_speed.t_boot_s[0], 59.0, 1e-9);
  EXPECT_NEAR(segments[1].can_speed.t_boot_s[segments[1].can_speed.size() - 1], 121.0, 1e-9);
  EXPECT_NEAR(segments[0].can_speed.value(1, 0), 37.0 / 3.6, 1e-12);
  EXPECT_EQ(segments[0].can_steering.value(0, 0), -5.0);
  EXPECT_NEAR(segments[0].accelerometer.value(0, 0), 0.980665, 1e-12);
  EXPECT_EQ(segments[0].accelerometer.value(0, 2), -9.80665);
  EXPECT_NEAR(segments[0].gnss_ublox.value(0, kGnssAltitude), 30.48, 1e-12);
  EXPECT_EQ(segments[0].gnss_ublox.value(0, kGnssUtcMs), 100000.0);
  // 2e-5 deg north per 0.1 s: 22 m/s on bearing 0.
  EXPECT_NEAR(segments[0].gnss_ublox.value(3, kGnssSpeed), 2e-5 * std::numbers::pi / 180 * 6371008.8 / 0.1,
              1e-6);
  EXPECT_NEAR(segments[0].gnss_ublox.value(3, kGnssBearing), 0.0, 1e-9);
  check_csv_segment(segments[0]);
}

TEST(CsvDrive, APhoneGyroIsTurnedAndItsDownRateIsTheProjectionOnGravity) {
  const SmallDrive drive;
  const std::vector<SegmentStreams> segments = drive.segments(drive.manifest);
  ASSERT_TRUE(segments[0].gyro.has_value());
  const SensorStream& gyro = *segments[0].gyro;
  // Phone clock: 2020-01-01 00:00:00 is 1577836800 s; offset -1577836700 puts it at t = 100 s.
  EXPECT_NEAR(gyro.t_boot_s[0], 0.0, 1e-6);
  const double z_radps = 0.3 * std::numbers::pi / 180.0;
  EXPECT_NEAR(gyro.value(0, 0), -0.2, 1e-12);     // yaw 90: the car's forward is the phone's -y
  EXPECT_NEAR(gyro.value(0, 1), 0.1, 1e-12);      // and its right the phone's x
  EXPECT_NEAR(gyro.value(0, 2), z_radps, 1e-12);  // gravity along the phone's z
}

/// `old` replaced by `with` in `text` (the first time), for manifest variants.
std::string replaced(std::string text, const std::string& old, const std::string& with) {
  const std::size_t at = text.find(old);
  EXPECT_NE(at, std::string::npos) << old;
  return at == std::string::npos ? text : text.replace(at, old.size(), with);
}

TEST(CsvDrive, AGyroOnTheAccelerometersDeviceTakesItsMountingAndWheelSpeedsAreRead) {
  const SmallDrive drive;
  std::string text = replaced(drive.manifest, R"(forward = { column = "ax", unit = "g" }
right = { value = 0.0, unit = "g" }
down = { value = -1.0, unit = "g" })",
                              R"(mounting = "given"
mounting_matrix = [0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
x = { column = "ax", unit = "g" }
y = { value = 0.0, unit = "g" }
z = { value = -1.0, unit = "g" })");
  text = replaced(text,
                  "mounting = \"given\"\nmounting_rpy_deg = [0.0, 0.0, 90.0]\ngravity = { x = \"gx\", y = "
                  "\"gy\", z = \"gz\" }",
                  "mounting = \"accelerometer\"");
  text += R"toml([[ingest.stream]]
kind = "wheel_speed"
file = "car.csv"
time = "time_s"
front_left = { column = "Speed (km/h)" }
front_right = { column = "Speed (km/h)" }
rear_left = { column = "Speed (km/h)", scale = 1.01 }
rear_right = { value = 10.0, unit = "m/s" }
)toml";
  const std::vector<SegmentStreams> segments = drive.segments(text);
  // The matrix is yaw 90: the device's x is the car's right, its y the car's backward.
  EXPECT_NEAR(segments[0].accelerometer.value(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(segments[0].accelerometer.value(0, 1), 0.980665, 1e-12);
  EXPECT_NEAR(segments[0].accelerometer.value(0, 2), -9.80665, 1e-12);
  ASSERT_TRUE(segments[0].gyro.has_value());
  EXPECT_NEAR(segments[0].gyro->value(0, 0), -0.2, 1e-12);
  EXPECT_NEAR(segments[0].gyro->value(0, 1), 0.1, 1e-12);
  EXPECT_NEAR(segments[0].gyro->value(0, 2), 0.3 * std::numbers::pi / 180.0, 1e-12);
  ASSERT_TRUE(segments[0].wheel_speed.has_value());
  EXPECT_NEAR(segments[0].wheel_speed->value(0, 2), 1.01 * 36.0 / 3.6, 1e-12);
  EXPECT_EQ(segments[0].wheel_speed->value(0, 3), 10.0);
  EXPECT_THROW(drive.options(replaced(text, "[0.0, -1.0, 0.0, 1.0", "[0.0, -1.0, 0.0, 0.5")), ConfigError);
}

TEST(CsvDrive, MillisecondTimesGiveTheSameSegments) {
  const SmallDrive drive;
  const std::vector<SegmentStreams> in_seconds = drive.segments(drive.manifest);
  {
    std::ifstream in(drive.dir / "car.csv");
    std::string line;
    std::getline(in, line);
    std::string rewritten = line + "\n";
    while (std::getline(in, line)) {
      const std::size_t comma = line.find(',');
      rewritten += fmt::format("{}", std::llround(std::stod(line.substr(0, comma)) * 1000.0)) +
                   line.substr(comma) + "\n";
    }
    std::ofstream(drive.dir / "car.csv") << rewritten;
  }
  std::string text = drive.manifest;
  for (std::size_t at = text.find("time = \"time_s\"\n"); at != std::string::npos;
       at = text.find("time = \"time_s\"\n", at + 1))
    text.insert(at + 16, "time_format = \"milliseconds\"\n");
  const std::vector<SegmentStreams> in_milliseconds = drive.segments(text);
  ASSERT_EQ(in_milliseconds.size(), in_seconds.size());
  EXPECT_EQ(in_milliseconds[1].gnss_ublox.value, in_seconds[1].gnss_ublox.value);
  EXPECT_EQ(in_milliseconds[1].can_speed.size(), in_seconds[1].can_speed.size());
}

TEST(CsvDrive, TimeGoingBackwardsNamesTheFileRowAndColumn) {
  const SmallDrive drive;
  {
    std::ofstream car(drive.dir / "car.csv", std::ios::app);
    car << "50.000,48.0,11.0,1,1,1\n";
  }
  const std::string message = error_of([&] { drive.segments(drive.manifest); });
  EXPECT_NE(message.find("car.csv: row "), std::string::npos) << message;
  EXPECT_NE(message.find(", column \"time_s\": time goes backwards"), std::string::npos) << message;
}

TEST(CsvDrive, AHeaderUnitItDoesNotKnowNamesTheFileRowOneAndTheColumn) {
  const SmallDrive drive;
  std::string text = drive.manifest;
  text.replace(text.find("Speed (km/h)"), 12, "Speed (kn)");
  {
    std::ifstream in(drive.dir / "car.csv");
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    all.replace(all.find("Speed (km/h)"), 12, "Speed (kn)");
    std::ofstream(drive.dir / "car.csv") << all;
  }
  const std::string message = error_of([&] { drive.segments(text); });
  EXPECT_NE(message.find("car.csv: row 1, column \"Speed (kn)\": unknown unit \"kn\""), std::string::npos)
      << message;
}

TEST(CsvDrive, ManifestMistakesAreConfigErrorsNamingTheKey) {
  const SmallDrive drive;
  std::string unit = drive.manifest;
  unit.replace(unit.find("unit = \"deg/s\""), 14, "unit = \"rpm\"");
  EXPECT_THROW(drive.options(unit), ConfigError);
  EXPECT_NE(error_of([&] { drive.options(unit); }).find("unknown unit \"rpm\""), std::string::npos);
  std::string no_steering = drive.manifest;
  const std::size_t steering = no_steering.find("[[ingest.stream]]\nkind = \"steering\"");
  no_steering.erase(steering, no_steering.find("[[ingest.stream]]", steering + 1) - steering);
  EXPECT_NE(error_of([&] {
              drive.options(no_steering);
            }).find("one [[ingest.stream]] of kind \"steering\", found 0"),
            std::string::npos);
  std::string typo = drive.manifest;
  typo.replace(typo.find("clock_offset_s"), 14, "clock_ofset_s");
  EXPECT_THROW(drive.options(typo), ConfigError);
  EXPECT_THROW(drive.options("[ingest]\nformat = \"xls\"\n"), ConfigError);
  EXPECT_EQ(drive.options("[ingest]\n").format, IngestFormat::comma2k19);
}

TEST(CsvDrive, RunIngestWritesOneSegmentPerMinuteAndNothingOnABadFile) {
  const SmallDrive drive;
  const IngestOptions options = drive.options(drive.manifest);
  const IngestSummary summary =
      run_ingest(drive.dir.path(), drive.dir / "ingest.h5", options, Provenance{}, {});
  EXPECT_EQ(summary.segments_ingested, 3u);
  EXPECT_TRUE(fs::exists(drive.dir / "ingest.h5"));
  std::ofstream(drive.dir / "car.csv", std::ios::app) << "300.0,48.0,11.0,fast,1,1\n";
  EXPECT_THROW(run_ingest(drive.dir.path(), drive.dir / "again.h5", options, Provenance{}, {}), DataError);
  EXPECT_FALSE(fs::exists(drive.dir / "again.h5"));
}

}  // namespace
}  // namespace gnssguard
