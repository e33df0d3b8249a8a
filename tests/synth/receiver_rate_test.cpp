// Receivers at 5, 10 and 20 Hz: synth writes their fixes on their own UTC grid (gnss_rate_hz), and
// ingest -> align -> label runs on such a tree with no receiver setting, the epoch measured.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "align/align.hpp"
#include "core/error.hpp"
#include "ingest/ingest_file.hpp"
#include "io/hdf5_reader.hpp"
#include "label/label.hpp"
#include "schema/align_file.hpp"
#include "support/test_support.hpp"
#include "synth/synthetic_tree.hpp"

namespace gnssguard::synth {
namespace {

namespace fs = std::filesystem;

SynthProfile profile_at(double rate_hz) {
  Manifest manifest = Manifest::parse(fmt::format("[synth]\ngnss_rate_hz = {}\n", rate_hz), "m.toml");
  ManifestSection section = manifest.section("synth");
  return SynthOptions::from_manifest(section).profile;
}

class ReceiverRate : public ::testing::TestWithParam<double> {};

TEST_P(ReceiverRate, IngestAlignAndLabelRunWithTheEpochMeasured) {
  const double rate_hz = GetParam();
  const testing::ScratchDir dir(fmt::format("receiver-rate-{}", rate_hz));
  SynthOptions options;
  options.output_dir = dir / "tree";
  options.segments = 2;
  options.segments_per_route = 2;
  options.duration_s = 20.0;
  options.profile = profile_at(rate_hz);
  write_synthetic_tree(options);
  run_ingest(dir / "tree", dir / "ingest.h5", IngestOptions{}, Provenance{}, {});
  run_align(dir / "ingest.h5", dir / "align.h5", AlignOptions{}, Provenance{});

  const std::vector<AlignedSegment> segments = read_aligned_file(dir / "align.h5");
  ASSERT_EQ(segments.size(), 2u);
  const double epoch_s = 1.0 / rate_hz;
  EXPECT_EQ(Hdf5Reader(dir / "align.h5").number_attribute("/segments/0", "epoch_s"), epoch_s);
  for (const AlignedSegment& segment : segments) {
    // About 20 s of fixes at the rate, 3.4 % of epochs dropped.
    EXPECT_NEAR(static_cast<double>(segment.fix_count()), 20.0 * rate_hz, 0.1 * 20.0 * rate_hz);
    int gaps = 0;
    for (Eigen::Index k = 0; k + 1 < segment.fix_count(); ++k) {
      EXPECT_NEAR(std::fmod(segment.dt_s[k] + 1e-4, epoch_s), 1e-4, 1e-3) << k;  // whole epochs
      gaps += segment.gap[static_cast<std::size_t>(k)];
    }
    EXPECT_LT(gaps, segment.fix_count() / 10);
  }
  const LabelSet labels = make_labels(segments, LabelOptions{}, "m.toml");
  EXPECT_GT(labels.count(kSplitTrain), static_cast<std::size_t>(20.0 * rate_hz));
  EXPECT_GT(labels.count(kSplitValidation), 0u);
}

INSTANTIATE_TEST_SUITE_P(FiveTenTwentyHertz, ReceiverRate, ::testing::Values(5.0, 10.0, 20.0));

TEST(ReceiverRateManifest, ARateWithoutAWholeMillisecondEpochIsRefused) {
  Manifest manifest = Manifest::parse("[synth]\ngnss_rate_hz = 3\n", "m.toml");
  ManifestSection section = manifest.section("synth");
  try {
    SynthOptions::from_manifest(section);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_NE(error.dataset().find("synth.gnss_rate_hz"), std::string::npos) << error.dataset();
    EXPECT_NE(error.reason().find("whole-millisecond"), std::string::npos) << error.reason();
  }
}

TEST(ReceiverRateManifest, TenHertzIsTheDefaultEpoch) {
  EXPECT_EQ(profile_at(10.0).sensors.gnss_period_s, SynthProfile{}.sensors.gnss_period_s);
  EXPECT_EQ(profile_at(5.0).sensors.gnss_period_s, 0.2);
  EXPECT_EQ(profile_at(20.0).sensors.gnss_period_s, 0.05);
}

}  // namespace
}  // namespace gnssguard::synth
