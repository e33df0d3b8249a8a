// Tests of drawn onsets: reproducible, stratified over standing / straight / turning, only on test
// fixes with room after them, shared by every strength of a table, and a bad `onsets` named.
#include "attack/onset_draw.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "attack/drawn_scenarios.hpp"
#include "attack/synthetic_drive.hpp"
#include "core/error.hpp"
#include "core/manifest.hpp"
#include "experiment/experiment.hpp"

namespace gnssguard {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Three 60 s drives (a right-hand arc from 20 to 30 s), the car standing from 40 to 50 s; drive 1
// is not a test drive.
struct Drives {
  std::vector<AlignedSegment> segments;
  std::vector<std::vector<std::uint8_t>> test;
};

Drives three_drives() {
  Drives drives;
  for (int s = 0; s < 3; ++s) {
    testing::DriveOptions options;
    options.seed = 7 + static_cast<std::uint64_t>(s);
    AlignedSegment segment = testing::synthetic_drive(options);
    for (Eigen::Index i = 0; i < segment.fix_count(); ++i) {
      const double t = segment.t_boot_s[i] - segment.t_boot_s[0];
      if (t >= 40.0 && t < 50.0) segment.can_speed_mps[i] = 0.0;
    }
    drives.test.emplace_back(segment.fix_count(), s == 1 ? 0 : 1);
    drives.segments.push_back(std::move(segment));
  }
  return drives;
}

OnsetDrawSettings settings(std::size_t onsets, const std::string& name, std::uint64_t seed = 1) {
  return {onsets, 10.0, 5.0, seed, name};
}

TEST(OnsetDraw, IsStratifiedOverConditionsOnTestFixesWithRoomAfterThem) {
  const Drives drives = three_drives();
  const std::vector<DrawnOnset> onsets = draw_onsets(drives.segments, drives.test, settings(31, "drift"));
  ASSERT_EQ(onsets.size(), 31U);
  std::map<DriveCondition, int> per_class;
  for (std::size_t k = 0; k < onsets.size(); ++k) {
    const DrawnOnset& onset = onsets[k];
    EXPECT_EQ(onset.draw, k);
    EXPECT_NE(onset.segment, 1U) << "not a test drive";
    EXPECT_GE(onset.onset_s, 10.0 - 1e-9);
    EXPECT_LE(onset.onset_s, 55.0);
    const AlignedSegment& segment = drives.segments[onset.segment];
    EXPECT_EQ(drive_condition(segment, onset.fix), onset.condition);
    ++per_class[onset.condition];
  }
  // 31 = 11 + 10 + 10: the remainder goes to the first class (straight).
  EXPECT_EQ(per_class[DriveCondition::straight], 11);
  EXPECT_EQ(per_class[DriveCondition::turning], 10);
  EXPECT_EQ(per_class[DriveCondition::standing], 10);
}

TEST(OnsetDraw, ClassesFollowSpeedAndYawRateThresholds) {
  const AlignedSegment segment = three_drives().segments[0];
  auto at = [&](double t_s) {
    Eigen::Index i = 0;
    while (segment.t_boot_s[i] - segment.t_boot_s[0] < t_s) ++i;
    return drive_condition(segment, i);
  };
  EXPECT_EQ(at(12.0), DriveCondition::straight);
  EXPECT_EQ(at(25.0), DriveCondition::turning);  // 0.1 rad/s > kTurningYawRateRadps
  EXPECT_EQ(at(45.0), DriveCondition::standing);
  AlignedSegment without_gyro = segment;  // the course's rate of change stands in for the gyro
  without_gyro.gyro_down_radps.resize(0);
  Eigen::Index i = 0;
  while (without_gyro.t_boot_s[i] - without_gyro.t_boot_s[0] < 25.0) ++i;
  EXPECT_EQ(drive_condition(without_gyro, i), DriveCondition::turning);
}

TEST(OnsetDraw, IsReproducibleAndDependsOnSeedAndName) {
  const Drives drives = three_drives();
  auto fixes = [&](const OnsetDrawSettings& s) {
    std::vector<std::pair<std::size_t, Eigen::Index>> out;
    for (const DrawnOnset& onset : draw_onsets(drives.segments, drives.test, s))
      out.emplace_back(onset.segment, onset.fix);
    return out;
  };
  EXPECT_EQ(fixes(settings(12, "drift")), fixes(settings(12, "drift")));
  EXPECT_NE(fixes(settings(12, "drift")), fixes(settings(12, "rotate")));
  EXPECT_NE(fixes(settings(12, "drift")), fixes(settings(12, "drift", 2)));
}

TEST(OnsetDraw, WithoutRoomAnywhereDrawsNothing) {
  const Drives drives = three_drives();
  OnsetDrawSettings s = settings(5, "drift");
  s.room_s = 59.0;
  EXPECT_TRUE(draw_onsets(drives.segments, drives.test, s).empty());
}

std::vector<ScenarioPlan> plans_of(const std::string& scenario_lines) {
  const Manifest manifest =
      Manifest::parse("[attack-inject]\n[[attack-inject.scenario]]\n" + scenario_lines, "m.toml");
  return read_scenarios(manifest.section("attack-inject"));
}

TEST(DrawnScenarios, EveryStrengthSharesItsTablesOnsetsAndRecordsItsDraw) {
  const Drives drives = three_drives();
  const std::vector<ScenarioPlan> plans =
      plans_of("type = \"drift\"\nrate_mps = [0.1, 0.5]\nonsets = 6\nonset_room_s = 5.0\n");
  const std::vector<ScenarioPlan> expanded =
      expand_drawn_scenarios(plans, drives.segments, drives.test, 1, "l");
  ASSERT_EQ(expanded.size(), 12U);
  for (std::size_t k = 0; k < 6; ++k) {
    const ScenarioPlan& slow = expanded[k];
    const ScenarioPlan& fast = expanded[6 + k];
    EXPECT_EQ(slow.spec.name, "drift@rate_mps=0.1#" + std::to_string(k));
    ASSERT_TRUE(slow.drawn && fast.drawn);
    EXPECT_EQ(slow.drawn->base_name, "drift@rate_mps=0.1");
    EXPECT_EQ(fast.drawn->base_name, "drift@rate_mps=0.5");
    EXPECT_EQ(slow.drawn->draw, k);
    EXPECT_EQ(slow.spec.segment, fast.spec.segment);
    EXPECT_DOUBLE_EQ(slow.spec.onset_s, fast.spec.onset_s);
    EXPECT_EQ(slow.drawn->condition, fast.drawn->condition);
    EXPECT_EQ(slow.segment_rule, SegmentRule::given);
  }
  EXPECT_DOUBLE_EQ(cross_track_rate_mps(expanded[6].spec), 0.5);
}

TEST(DrawnScenarios, PlansWithoutOnsetsStayAsTheyAre) {
  const std::vector<ScenarioPlan> plans = plans_of("type = \"drift\"\nrate_mps = [0.1, 0.5]\n");
  const std::vector<ScenarioPlan> expanded = expand_drawn_scenarios(plans, {}, std::filesystem::path(), 1);
  ASSERT_EQ(expanded.size(), 2U);
  EXPECT_EQ(expanded[0].spec.name, "drift@rate_mps=0.1");
  EXPECT_FALSE(expanded[0].drawn);
}

TEST(DrawnScenarios, ABadOnsetsValueIsAConfigErrorNamingTheKey) {
  EXPECT_THAT([] { plans_of("type = \"drift\"\nonsets = 0\n"); },
              ThrowsMessage<ConfigError>(HasSubstr("m.toml: attack-inject.scenario[0].onsets (line 4)")));
  EXPECT_THAT([] { plans_of("type = \"drift\"\nonsets = 2.5\n"); },
              ThrowsMessage<ConfigError>(
                  HasSubstr("attack-inject.scenario[0].onsets (line 4): expected an integer")));
  EXPECT_THAT([] { plans_of("type = \"drift\"\nonsets = 5\nsegment = 2\n"); },
              ThrowsMessage<ConfigError>(HasSubstr("attack-inject.scenario[0].onsets (line 4)")));
  EXPECT_THAT(
      [] { plans_of("type = \"drift\"\nonset_room_s = 5.0\n"); },
      ThrowsMessage<ConfigError>(HasSubstr("attack-inject.scenario[0].onset_room_s (line 4): only with")));
}

TEST(DrawnScenarios, OnsetsWithoutALabelFileNameTheKey) {
  const std::vector<ScenarioPlan> plans = plans_of("type = \"drift\"\nonsets = 5\n");
  EXPECT_THAT(
      [&] { expand_drawn_scenarios(plans, {}, std::filesystem::path(), 1); },
      ThrowsMessage<ConfigError>(HasSubstr("attack-inject.scenario[0].onsets (line 4): drawn onsets need")));
}

std::vector<std::string> attack_inject_roles(const std::string& scenario_lines) {
  const Manifest manifest = Manifest::parse(
      "[experiment]\nstages = [\"align\", \"label\", \"attack-inject\"]\n[[attack-inject.scenario]]\n" +
          scenario_lines,
      "m.toml");
  ExperimentOverrides overrides;
  overrides.data_root = "data";
  std::vector<std::string> roles;
  for (const StagePlan& plan : plan_experiment(read_experiment(manifest, overrides)))
    if (plan.stage == "attack-inject")
      for (const PlannedInput& input : plan.inputs) roles.push_back(input.role);
  return roles;
}

TEST(DrawnScenarios, TheDriverPassesLabelToAttackInjectOnlyForDrawnOnsets) {
  EXPECT_EQ(attack_inject_roles("type = \"drift\"\n"), std::vector<std::string>{"align"});
  EXPECT_EQ(attack_inject_roles("type = \"drift\"\nonsets = 5\n"),
            (std::vector<std::string>{"align", "label"}));
}

}  // namespace
}  // namespace gnssguard
