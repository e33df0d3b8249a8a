// The detector rows: the manifest accepts every row's name and no other, the defaults are the rows
// on by default, and every spec a row builds points back at it and carries its rules.
#include "detection/registry/detector_registry.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/manifest.hpp"
#include "detection/registry/detect_options.hpp"
#include "detection/registry/detector_spec.hpp"

namespace gnssguard {
namespace {

DetectOptions parsed(const std::string& detect_table) {
  return DetectOptions::from_manifest(
      Manifest::parse("[detect]\n" + detect_table, "m.toml").section("detect"));
}

TEST(DetectorRegistry, EveryRowsNameIsAcceptedAndBuildsSpecsOfThatRow) {
  for (const DetectorRow& row : detector_rows()) {
    const DetectOptions options = parsed("detectors = [\"" + std::string(row.name) + "\"]\n");
    const std::vector<DetectorSpec> specs = detector_specs(options, 0.1);
    ASSERT_FALSE(specs.empty()) << row.name;
    for (const DetectorSpec& spec : specs) {
      EXPECT_EQ(spec.row, &row);
      EXPECT_EQ(spec.id.rfind(std::string(row.name), 0), 0u) << spec.id;
      EXPECT_EQ(spec.units, row.units);
      // A row with a rule key has its rule; one without keeps its published threshold.
      EXPECT_EQ(spec.threshold_rule.has_value(), !row.rule_key.empty()) << spec.id;
    }
  }
}

TEST(DetectorRegistry, ANameNoRowHasIsAConfigErrorListingTheRows) {
  try {
    parsed("detectors = [\"paper\", \"sonar\"]\n");
    FAIL() << "accepted a detector no row has";
  } catch (const ConfigError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("m.toml"), std::string::npos) << message;
    for (const std::string& name : detector_names())
      EXPECT_NE(message.find(name), std::string::npos) << message;
  }
}

TEST(DetectorRegistry, TheDefaultDetectorsAreTheRowsOnByDefault) {
  std::vector<std::string> on;
  for (const DetectorRow& row : detector_rows()) {
    if (row.on_by_default) on.emplace_back(row.name);
  }
  EXPECT_EQ(DetectOptions{}.detectors, on);
  EXPECT_EQ(parsed("").detectors, on);
}

TEST(DetectOptions, ThresholdRulesAreParsedOnceWithTheirText) {
  const DetectOptions options =
      parsed("calibrated_rules = [\"percentile:99.5*1.1\"]\nmotion_threshold_rule = \"max*2\"\n");
  ASSERT_EQ(options.thresholds.calibrated_rules.size(), 1u);
  EXPECT_EQ(options.thresholds.calibrated_rules[0].kind, ThresholdRule::Kind::percentile);
  EXPECT_DOUBLE_EQ(options.thresholds.calibrated_rules[0].percentile, 99.5);
  EXPECT_DOUBLE_EQ(options.thresholds.calibrated_rules[0].margin, 1.1);
  EXPECT_EQ(options.thresholds.calibrated_rules[0].text, "percentile:99.5*1.1");
  EXPECT_DOUBLE_EQ(options.thresholds.motion_threshold_rule.margin, 2.0);
  const std::vector<DetectorSpec> specs = detector_specs(options, 0.1);
  bool found = false;
  for (const DetectorSpec& spec : specs) found = found || spec.id == "calibrated_p99_5x1_1";
  EXPECT_TRUE(found);
}

TEST(DetectOptions, ABadRuleOrModeNamesTheManifestTheKeyAndTheAllowedNames) {
  const auto message = [](const std::string& table) {
    try {
      parsed(table);
    } catch (const ConfigError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  const std::string rule = message("cusum_drift_rule = \"median\"\n");
  EXPECT_NE(rule.find("m.toml: detect.cusum_drift_rule (line 2)"), std::string::npos) << rule;
  const std::string mode = message("noise_learning = \"car\"\n");
  EXPECT_NE(mode.find("m.toml: detect.noise_learning (line 2)"), std::string::npos) << mode;
  EXPECT_NE(mode.find("\"training\""), std::string::npos) << mode;
  EXPECT_NE(mode.find("\"drive\""), std::string::npos) << mode;
  const std::string gap = message("gap_policy = \"drop\"\n");
  for (const char* name : {"skip", "scale_prediction", "as_is"})
    EXPECT_NE(gap.find(name), std::string::npos) << gap;
}

}  // namespace
}  // namespace gnssguard
