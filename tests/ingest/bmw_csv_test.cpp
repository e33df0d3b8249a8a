// The BMW M235i drive read from its two CSV files (experiments/bmw-m235i-csv.toml) gives the align.h5
// that the comma2k19 tree made from them by hand does (experiments/bmw-m235i-comma2k19.toml): the same
// values on every fix both hold, within 1e-6 deg, 1e-3 m/s, 1e-3 m/s^2 and 1e-3 rad/s. The drive is
// not in the repository: the test skips, saying what is missing, without it beside the source tree
// (or where GNSSGUARD_BMW_DATA says).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "align/align.hpp"
#include "core/manifest.hpp"
#include "ingest/csv/csv_drive.hpp"
#include "ingest/ingest_file.hpp"
#include "ingest/segment_reader.hpp"
#include "schema/align_file.hpp"
#include "signal/interpolate.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

/// Every aligned fix of a drive, by its UTC time in ms.
std::map<long long, std::pair<const AlignedSegment*, Eigen::Index>> by_utc_ms(
    const std::vector<AlignedSegment>& segments) {
  std::map<long long, std::pair<const AlignedSegment*, Eigen::Index>> fixes;
  for (const AlignedSegment& segment : segments)
    for (Eigen::Index i = 0; i < segment.fix_count(); ++i)
      fixes[std::llround(segment.t_utc_s[i] * 1000.0)] = {&segment, i};
  return fixes;
}

TEST(BmwCsv, TheCsvDriveAlignsAsItsComma2k19TreeDoes) {
  const fs::path root = testing::bmw_data_root();
  if (!fs::is_regular_file(root / "raw" / "dataset1_car.csv") || !fs::is_directory(root / "comma2k19"))
    GTEST_SKIP() << "the BMW drive is missing: no " << (root / "raw" / "dataset1_car.csv").string() << " or "
                 << (root / "comma2k19").string() << " (set GNSSGUARD_BMW_DATA)";
  const Manifest csv_manifest =
      Manifest::load(fs::path(GNSSGUARD_SOURCE_DIR) / "experiments/bmw-m235i-csv.toml");
  const Manifest tree_manifest =
      Manifest::load(fs::path(GNSSGUARD_SOURCE_DIR) / "experiments/bmw-m235i-comma2k19.toml");
  const IngestOptions csv_options = IngestOptions::from_manifest(csv_manifest.section("ingest"));
  ASSERT_EQ(csv_options.format, IngestFormat::csv);
  const AlignOptions align_options = AlignOptions::from_manifest(csv_manifest.section("align"));
  ASSERT_EQ(tree_manifest.section("align").canonical_text(), csv_manifest.section("align").canonical_text());

  // In memory: the same segments, cut as the tree was.
  const std::vector<SegmentStreams> csv_segments =
      cut_csv_drive(read_csv_drive_streams(root / "raw", csv_options.csv), csv_options.csv, "bmw");
  const std::vector<fs::path> tree_folders = find_segments(root / "comma2k19");
  ASSERT_EQ(csv_segments.size(), tree_folders.size());
  for (std::size_t k = 0; k < csv_segments.size(); ++k)
    EXPECT_EQ(csv_segments[k].gnss_ublox.size(), read_segment(tree_folders[k]).gnss_ublox.size()) << k;

  // Through the files, as the stages go: ingest.h5, then align.h5, from each.
  const testing::ScratchDir dir("bmw-csv");
  const IngestOptions tree_options = IngestOptions::from_manifest(tree_manifest.section("ingest"));
  run_ingest(root / "raw", dir / "csv-ingest.h5", csv_options, Provenance{}, {});
  run_ingest(root / "comma2k19", dir / "tree-ingest.h5", tree_options, Provenance{}, {});
  run_align(dir / "csv-ingest.h5", dir / "csv-align.h5", align_options, Provenance{});
  run_align(dir / "tree-ingest.h5", dir / "tree-align.h5", align_options, Provenance{});
  const std::vector<AlignedSegment> csv_aligned = read_aligned_file(dir / "csv-align.h5");
  const std::vector<AlignedSegment> tree_aligned = read_aligned_file(dir / "tree-align.h5");
  const auto csv_fixes = by_utc_ms(csv_aligned);
  const auto tree_fixes = by_utc_ms(tree_aligned);
  std::size_t compared = 0;
  struct Field {
    const char* name;
    Eigen::VectorXd AlignedSegment::*values;
    double tolerance;
  };
  const std::vector<Field> fields = {
      {"lat_deg", &AlignedSegment::lat_deg, 1e-6},
      {"lon_deg", &AlignedSegment::lon_deg, 1e-6},
      {"bearing_deg", &AlignedSegment::bearing_deg, 1e-6},
      {"steering_deg", &AlignedSegment::steering_deg, 1e-6},
      {"gnss_speed_mps", &AlignedSegment::gnss_speed_mps, 1e-3},
      {"can_speed_mps", &AlignedSegment::can_speed_mps, 1e-3},
      {"accel_forward_mps2", &AlignedSegment::accel_forward_mps2, 1e-3},
      {"accel_right_mps2", &AlignedSegment::accel_right_mps2, 1e-3},
      {"accel_down_mps2", &AlignedSegment::accel_down_mps2, 1e-3},
      {"gyro_forward_radps", &AlignedSegment::gyro_forward_radps, 1e-3},
      {"gyro_right_radps", &AlignedSegment::gyro_right_radps, 1e-3},
      {"gyro_down_radps", &AlignedSegment::gyro_down_radps, 1e-3},
  };
  std::map<std::string, double> worst;
  for (const auto& [utc_ms, tree_fix] : tree_fixes) {
    const auto csv_fix = csv_fixes.find(utc_ms);
    if (csv_fix == csv_fixes.end()) continue;
    ++compared;
    for (const Field& field : fields) {
      const double a = (tree_fix.first->*field.values)[tree_fix.second];
      const double b = (csv_fix->second.first->*field.values)[csv_fix->second.second];
      if (std::isnan(a) && std::isnan(b)) continue;
      const double difference = std::abs(a - b);
      worst[field.name] = std::max(worst[field.name], std::isnan(difference) ? INFINITY : difference);
      EXPECT_LE(difference, field.tolerance)
          << field.name << " at utc " << utc_ms << " ms: tree " << a << ", csv " << b;
    }
  }
  EXPECT_GE(compared, 3400u);  // of the tree's 3421 fixes
  EXPECT_EQ(csv_fixes.size(), tree_fixes.size());
  for (const auto& [name, difference] : worst)
    std::cout << "largest difference in " << name << ": " << difference << "\n";
}

/// The BMW drive's phone stood upright in the dash (its x axis down): its accelerometer, turned by
/// the mounting estimated from the drive itself, must see the car's forward acceleration that the
/// logger measured.
TEST(BmwCsv, ThePhonesEstimatedMountingTurnsItsAccelerometerIntoTheCarsAxes) {
  const fs::path root = testing::bmw_data_root();
  if (!fs::is_regular_file(root / "raw" / "dataset1_phone.csv"))
    GTEST_SKIP() << "the BMW drive is missing: no " << (root / "raw" / "dataset1_phone.csv").string()
                 << " (set GNSSGUARD_BMW_DATA)";
  const Manifest manifest = Manifest::load(fs::path(GNSSGUARD_SOURCE_DIR) / "experiments/bmw-m235i-csv.toml");
  const IngestOptions logger = IngestOptions::from_manifest(manifest.section("ingest"));
  const std::string text = R"toml([ingest]
format = "csv"
[[ingest.stream]]
kind = "accelerometer"
file = "dataset1_phone.csv"
time = "loggingTime(txt)"
time_format = "wall_clock"
mounting = "estimate"
x = { column = "accelerometerAccelerationX(G)", scale = -1.0 }
y = { column = "accelerometerAccelerationY(G)", scale = -1.0 }
z = { column = "accelerometerAccelerationZ(G)", scale = -1.0 }
)toml";
  const Manifest phone_manifest = Manifest::parse(text, "phone.toml");
  ManifestSection phone_section = phone_manifest.section("ingest");
  CsvDriveSettings phone = logger.csv;
  for (CsvStreamDefinition& stream : phone.streams) {
    if (stream.kind == CsvStreamKind::accelerometer)
      stream = CsvStreamDefinition::from_manifest(phone_section.tables("stream").front());
  }
  const auto accelerometer = [](const std::vector<CsvDriveStream>& streams) {
    for (const CsvDriveStream& stream : streams)
      if (stream.kind == CsvStreamKind::accelerometer) return stream;
    return CsvDriveStream{};
  };
  const CsvDriveStream car = accelerometer(read_csv_drive_streams(root / "raw", logger.csv));
  const CsvDriveStream turned = accelerometer(read_csv_drive_streams(root / "raw", phone));
  // Forward acceleration of both, the logger's at the phone's times; their correlation.
  const Eigen::VectorXd car_forward =
      interpolate_linear_sorted(car.t_s, car.value.col(0), turned.t_s).unaryExpr([](double v) {
        return std::isnan(v) ? 0.0 : v;
      });
  const Eigen::VectorXd phone_forward = turned.value.col(0);
  const auto centred = [](const Eigen::VectorXd& v) { return (v.array() - v.mean()).matrix(); };
  const double correlation = centred(car_forward).dot(centred(phone_forward)) /
                             (centred(car_forward).norm() * centred(phone_forward).norm());
  std::cout << "phone forward against the logger's: correlation " << correlation << ", mean down "
            << turned.value.col(2).mean() << " m/s^2\n";
  EXPECT_GT(correlation, 0.8);
  EXPECT_NEAR(turned.value.col(2).mean(), -9.8, 0.2);  // gravity on the car's down axis
}

}  // namespace
}  // namespace gnssguard
