// validate() of the experiment's settings: a bad value is one ConfigError naming the manifest and
// the real manifest key ([experiment.slurm] keys with their line; a sweep axis by its key_name).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/manifest.hpp"
#include "experiment/slurm_settings.hpp"
#include "experiment/sweep.hpp"

namespace gnssguard {
namespace {

TEST(SlurmSettingsValidate, AnOutOfRangeValueIsOneConfigErrorNamingTheKeyAndItsLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"cpus", "cpus = 0"}, {"cpus", "cpus = 2000"}, {"max_parallel", "max_parallel = -1"}};
  for (const auto& [key, line] : cases) {
    const Manifest manifest = Manifest::parse("[experiment.slurm]\n" + line + "\n", "m.toml");
    try {
      read_slurm_settings(manifest.section("experiment").table("slurm"));
      ADD_FAILURE() << line << ": no error";
    } catch (const ConfigError& error) {
      EXPECT_EQ(error.file(), "m.toml") << line;
      EXPECT_EQ(error.dataset(), "experiment.slurm." + key + " (line 2)") << line;
      EXPECT_NE(error.reason().find("is outside"), std::string::npos) << error.reason();
    }
  }
  SlurmSettings{}.validate("m.toml");  // the defaults pass
}

TEST(SweepSpecValidate, RepeatedValueTextsOrZipAxesOfTwoLengthsNameTheAxis) {
  SweepSpec repeated;
  repeated.axes.push_back(
      {"train.epochs", "sweep.axes.\"train.epochs\" (line 3)", toml::array{5, 5}, {"5", "5"}});
  SweepSpec zip;
  zip.mode = SweepMode::zip;
  zip.axes.push_back({"train.epochs", "sweep.axes.\"train.epochs\" (line 3)", toml::array{1, 2}, {"1", "2"}});
  zip.axes.push_back({"train.seed", "sweep.axes.\"train.seed\" (line 4)", toml::array{1}, {"1"}});
  for (const SweepSpec& spec : {repeated, zip}) {
    try {
      spec.validate("m.toml");
      ADD_FAILURE() << "no error";
    } catch (const ConfigError& error) {
      EXPECT_EQ(error.file(), "m.toml");
      EXPECT_EQ(error.dataset(), spec.axes.back().key_name);
    }
  }
  zip.axes.back().values.push_back(2);
  zip.axes.back().value_texts.push_back("2");
  zip.validate("m.toml");  // one length, distinct texts
}

}  // namespace
}  // namespace gnssguard
