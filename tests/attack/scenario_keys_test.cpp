// Tests of [[attack-inject.scenario]] parsing: each attack type takes its own keys, and a key of
// another type is a ConfigError naming the manifest, the key and the type, as an unknown key is.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <variant>

#include "attack/attack_parameters.hpp"
#include "attack/attack_stage.hpp"
#include "core/error.hpp"
#include "core/manifest.hpp"

namespace gnssguard {
namespace {

using ::testing::HasSubstr;
using ::testing::StrEq;
using ::testing::ThrowsMessage;

std::vector<ScenarioPlan> plans_of(const std::string& scenario_lines) {
  const Manifest manifest =
      Manifest::parse("[attack-inject]\n[[attack-inject.scenario]]\n" + scenario_lines, "m.toml");
  return read_scenarios(manifest.section("attack-inject"));
}

// A route scenario needs its route file named; the others need nothing beyond their type.
std::string type_lines(const std::string& type) {
  return fmt::format("type = \"{}\"\n", type) + (type == "route" ? "route = \"exit.kml\"\n" : "");
}

TEST(ScenarioKeys, OffsetOnAFreezeScenarioIsAConfigErrorNamingTheKey) {
  EXPECT_THAT([] { plans_of("type = \"freeze\"\noffset_m = 3.0\n"); },
              ThrowsMessage<ConfigError>(StrEq(
                  "m.toml: attack-inject.scenario[0].offset_m (line 4): not a parameter of a freeze scenario "
                  "(it takes type, name, segment, onset, seed, onset_s, duration_s, noise_m)")));
}

TEST(ScenarioKeys, EveryTypeRejectsAKeyOfAnotherType) {
  for (const std::string& type : attack_type_names()) {
    const AttackType attack = parse_attack_type(type, "type", "m.toml");
    const std::vector<std::string_view> own_numbers = attack_number_keys(attack);
    const std::vector<std::string_view> own_choices = attack_choice_keys(attack);
    int rejected = 0;
    for (std::string_view key : all_attack_keys()) {
      const bool own = std::find(own_numbers.begin(), own_numbers.end(), key) != own_numbers.end() ||
                       std::find(own_choices.begin(), own_choices.end(), key) != own_choices.end();
      if (own) continue;
      const std::string value = key == "route" || key == "route_mode" || key == "direction" ? "\"along\""
                                : key == "anchor_route"                                     ? "true"
                                                                                            : "1.0";
      const std::string lines = type_lines(type) + fmt::format("{} = {}\n", key, value);
      EXPECT_THAT([&] { plans_of(lines); }, ThrowsMessage<ConfigError>(HasSubstr(fmt::format(
                                                "m.toml: attack-inject.scenario[0].{} (line ", key))))
          << type << " with " << key;
      EXPECT_THAT(
          [&] { plans_of(lines); },
          ThrowsMessage<ConfigError>(HasSubstr(fmt::format("not a parameter of a {} scenario", type))))
          << type << " with " << key;
      ++rejected;
    }
    EXPECT_GT(rejected, 0) << type;
  }
}

TEST(ScenarioKeys, EveryTypeTakesItsOwnNumbersAndExpandsALaterList) {
  for (const std::string& type : attack_type_names()) {
    const AttackType attack = parse_attack_type(type, "type", "m.toml");
    std::string lines = type_lines(type);
    for (std::string_view key : attack_number_keys(attack)) lines += fmt::format("{} = 2.5\n", key);
    lines += "noise_m = [0.0, 1.0]\n";
    const std::vector<ScenarioPlan> plans = plans_of(lines);
    ASSERT_EQ(plans.size(), 2u) << type;
    EXPECT_EQ(plans[1].spec.name, type + "@noise_m=1") << type;
    EXPECT_EQ(plans[1].spec.type(), attack);
    EXPECT_EQ(plans[1].spec.noise_m, 1.0);
  }
}

TEST(ScenarioKeys, ParametersGoToTheirType) {
  const std::vector<ScenarioPlan> jump = plans_of("type = \"jump\"\noffset_m = 3.0\nbearing_deg = 45.0\n");
  ASSERT_EQ(jump.size(), 1u);
  const auto& p = std::get<JumpParameters>(jump[0].spec.parameters);
  EXPECT_EQ(p.offset_m, 3.0);
  EXPECT_EQ(p.bearing_deg, 45.0);
  const std::vector<ScenarioPlan> drift =
      plans_of("type = \"drift\"\ndirection = \"along\"\nrate_mps = [0.1, 0.2]\n");
  ASSERT_EQ(drift.size(), 2u);
  EXPECT_EQ(std::get<DriftParameters>(drift[1].spec.parameters).rate_mps, 0.2);
  EXPECT_EQ(std::get<DriftParameters>(drift[1].spec.parameters).direction, DriftDirection::along);
  EXPECT_EQ(drift[1].spec.name, "drift@rate_mps=0.2");
}

TEST(ScenarioKeys, AnUnknownKeyIsStillAnUnknownKey) {
  EXPECT_THAT(
      [] { plans_of("type = \"jump\"\nofset_m = 3.0\n"); },
      ThrowsMessage<ConfigError>(StrEq("m.toml: attack-inject.scenario[0].ofset_m (line 4): unknown key")));
}

TEST(ScenarioKeys, ARouteStartRuleWithoutARouteIsRejectedWhenParsed) {
  EXPECT_THAT(
      [] { plans_of("type = \"jump\"\nonset = \"route_start\"\n"); },
      ThrowsMessage<ConfigError>(HasSubstr(
          "m.toml: attack-inject.scenario[0].onset (line 4): \"route_start\" rules need a route file")));
}

TEST(ScenarioKeys, SegmentIsAnIndexOrARuleParsedOnce) {
  EXPECT_EQ(plans_of("type = \"jump\"\n")[0].segment_rule, SegmentRule::last);
  const std::vector<ScenarioPlan> given = plans_of("type = \"jump\"\nsegment = 2\n");
  EXPECT_EQ(given[0].segment_rule, SegmentRule::given);
  EXPECT_EQ(given[0].spec.segment, 2u);
  EXPECT_EQ(plans_of(type_lines("route") + "segment = \"last_passing_route_start\"\n")[0].segment_rule,
            SegmentRule::last_passing_route_start);
  EXPECT_THAT(
      [] { plans_of("type = \"jump\"\nsegment = \"first\"\n"); },
      ThrowsMessage<ConfigError>(StrEq("m.toml: attack-inject.scenario[0].segment (line 4): \"first\" is not "
                                       "one of \"last\", \"last_passing_route_start\"")));
  EXPECT_THAT([] { plans_of("type = \"jump\"\nsegment = -1\n"); },
              ThrowsMessage<ConfigError>(
                  HasSubstr("m.toml: attack-inject.scenario[0].segment (line 4): -1 is outside")));
}

TEST(ScenarioKeys, TypeNamesRoundTripThroughTheTable) {
  for (const std::string& type : attack_type_names()) {
    const AttackType attack = parse_attack_type(type, "type", "m.toml");
    EXPECT_EQ(to_string(attack), type);
    EXPECT_EQ(attack_type(default_parameters(attack)), attack);
  }
  EXPECT_EQ(attack_type_names().size(), std::variant_size_v<AttackParameters>);
}

}  // namespace
}  // namespace gnssguard
