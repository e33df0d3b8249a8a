// ingest's on_bad_segment = "skip": a segment that fails its read or checks is skipped, but an
// error writing ingest.h5 is not (skipping it would leave a half-written /segments/<k>).
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/manifest.hpp"
#include "ingest/ingest_file.hpp"
#include "ingest/segment_reader.hpp"
#include "io/hdf5_reader.hpp"
#include "schema/ingest_file.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

IngestOptions skip_options() {
  IngestOptions options;
  options.on_bad_segment = BadSegmentPolicy::skip;
  return options;
}

TEST(IngestSkip, OnBadSegmentIsParsedOnceIntoItsEnum) {
  const Manifest manifest = Manifest::parse("[ingest]\non_bad_segment = \"skip\"\n", "m.toml");
  EXPECT_EQ(IngestOptions::from_manifest(manifest.section("ingest")).on_bad_segment, BadSegmentPolicy::skip);
  EXPECT_EQ(IngestOptions::from_manifest(ManifestSection::empty("ingest", "m.toml")).on_bad_segment,
            BadSegmentPolicy::fail);
  EXPECT_EQ(to_string(BadSegmentPolicy::skip), "skip");
}

TEST(IngestSkip, ABadSegmentIsSkippedAndTheNextTakesItsNumber) {
  const testing::ScratchDir dir("ingest-skip-read");
  const SegmentStreams good = read_segment(testing::real_segment_dir());
  auto read = [&](const fs::path& segment) -> SegmentStreams {
    if (segment == "bad") throw DataError("bad", "", "corrupted");
    return good;
  };
  IngestFileWriter writer(dir / "ingest.h5");
  const IngestSummary summary = ingest_segments(writer, {"bad", "good"}, read, skip_options(), {});
  writer.finish(summary, Provenance{});
  EXPECT_EQ(summary.segments_ingested, 1u);
  ASSERT_EQ(summary.skipped.size(), 1u);
  EXPECT_NE(summary.skipped[0].find("corrupted"), std::string::npos);
  EXPECT_EQ(Hdf5Reader(dir / "ingest.h5").members("/segments"), std::vector<std::string>{"0"});
}

TEST(IngestSkip, AnErrorWritingTheSegmentIsNotSkipped) {
  const testing::ScratchDir dir("ingest-skip-write");
  SegmentStreams unwritable = read_segment(testing::real_segment_dir());
  unwritable.can_speed.columns = {"speed_mps",
                                  "extra"};  // one column of values: the writer refuses two names
  IngestFileWriter writer(dir / "ingest.h5");
  EXPECT_THROW(
      ingest_segments(writer, {"segment"}, [&](const fs::path&) { return unwritable; }, skip_options(), {}),
      DataError);
}

}  // namespace
}  // namespace gnssguard
