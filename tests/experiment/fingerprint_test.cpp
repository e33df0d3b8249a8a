// Input fingerprints decide whether a stage re-runs: a data folder's fingerprint must change when
// any file below it changes, appears or is renamed, and must not depend on listing order.
#include <gtest/gtest.h>

#include <fstream>

#include "core/manifest.hpp"
#include "experiment/experiment.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

void write_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

TEST(Fingerprint, FolderFingerprintFollowsEveryFileBelowIt) {
  testing::ScratchDir dir("fingerprint");
  write_file(dir / "route/0/processed_log/a.npy", "abc");
  write_file(dir / "route/1/processed_log/a.npy", "abc");
  const std::string original = fingerprint_input(dir.path());
  EXPECT_EQ(fingerprint_input(dir.path()), original);

  // A changed size alone: the modification time is put back, so only the size can tell.
  const fs::path resized_file = dir / "route/1/processed_log/a.npy";
  const fs::file_time_type written = fs::last_write_time(resized_file);
  write_file(resized_file, "abcd");
  fs::last_write_time(resized_file, written);
  const std::string resized = fingerprint_input(dir.path());
  EXPECT_NE(resized, original);

  write_file(dir / "route/2/processed_log/a.npy", "x");  // a new segment
  const std::string grown = fingerprint_input(dir.path());
  EXPECT_NE(grown, resized);

  fs::rename(dir / "route/2", dir / "route/3");  // a renamed folder
  EXPECT_NE(fingerprint_input(dir.path()), grown);
}

TEST(Fingerprint, SameTreeWrittenInAnotherOrderHasTheSameFingerprint) {
  testing::ScratchDir first("fingerprint");
  testing::ScratchDir second("fingerprint");
  for (const char* name : {"b/1", "a/2", "a/10", "c"}) write_file(first / name, name);
  for (const char* name : {"c", "a/10", "b/1", "a/2"}) write_file(second / name, name);
  // Same names and sizes; align the modification times so only the order of creation differs.
  for (const char* name : {"b/1", "a/2", "a/10", "c"})
    fs::last_write_time(second / name, fs::last_write_time(first / name));
  EXPECT_EQ(fingerprint_input(first.path()), fingerprint_input(second.path()));
}

TEST(Fingerprint, FileIsHashedByContentAndMissingPathSaysSo) {
  testing::ScratchDir dir("fingerprint");
  write_file(dir / "x.h5", "abc");
  EXPECT_EQ(fingerprint_input(dir / "x.h5"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(fingerprint_input(dir / "nothing.h5"), "missing");
}

// attack-inject reads its routes and detect its traces by name from the manifest: the driver must
// see an edited file as a changed setting, or it would keep results made from the old file.
TEST(Fingerprint, EditingARouteOrTraceFileChangesTheSettingsOfTheStageThatReadsIt) {
  testing::ScratchDir dir("fingerprint");
  write_file(dir / "ramp.kml", "<kml>one</kml>");
  write_file(dir / "fake.gpx", "<gpx>one</gpx>");
  const std::string text =
      "[[attack-inject.scenario]]\ntype = \"route\"\nroute = \"ramp.kml\"\n\n"
      "[[detect.trace]]\nfile = \"fake.gpx\"\nsegment = 0\n\n[label]\nsplit = \"fractions\"\n";
  const Manifest manifest = Manifest::parse(text, (dir / "m.toml").string());
  const std::string attack_before = stage_settings_text(&manifest, "attack-inject");
  const std::string detect_before = stage_settings_text(&manifest, "detect");
  const std::string label_before = stage_settings_text(&manifest, "label");
  EXPECT_NE(attack_before.find("ramp.kml"), std::string::npos);

  write_file(dir / "ramp.kml", "<kml>two</kml>");
  EXPECT_NE(stage_settings_text(&manifest, "attack-inject"), attack_before);
  EXPECT_EQ(stage_settings_text(&manifest, "detect"), detect_before);
  write_file(dir / "fake.gpx", "<gpx>two</gpx>");
  EXPECT_NE(stage_settings_text(&manifest, "detect"), detect_before);
  EXPECT_EQ(stage_settings_text(&manifest, "label"), label_before);
}

}  // namespace
}  // namespace gnssguard
