// Tests of attack injection: each attack type does what its definition says, on a synthetic drive.
#include "attack/scenario.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "attack/synthetic_drive.hpp"
#include "core/error.hpp"

namespace gnssguard {
namespace {

double offset_m(const AlignedSegment& clean, const SpoofedTrack& fake, Eigen::Index i) {
  return haversine_distance_m(clean.lat_deg[i], clean.lon_deg[i], fake.lat_deg[i], fake.lon_deg[i]);
}
double step_m(const Eigen::VectorXd& lat, const Eigen::VectorXd& lon, Eigen::Index i) {
  return haversine_distance_m(lat[i], lon[i], lat[i + 1], lon[i + 1]);
}
double course_deg(const Eigen::VectorXd& lat, const Eigen::VectorXd& lon, Eigen::Index i) {
  return initial_bearing_deg(lat[i], lon[i], lat[i + 1], lon[i + 1]);
}
double wrap_deg(double angle) { return std::remainder(angle, 360.0); }

ScenarioSpec spec_of(AttackParameters parameters) {
  ScenarioSpec spec;
  spec.name = "test";
  spec.parameters = parameters;
  spec.onset_s = 10.0;
  return spec;
}

class Scenario : public ::testing::Test {
 protected:
  AlignedSegment clean_ = testing::synthetic_drive();
};

TEST_F(Scenario, OnsetIsFirstFixAtOrAfterOnsetTimeAndPreOnsetIsUnchanged) {
  for (AttackType type : {AttackType::jump, AttackType::drift, AttackType::rotate, AttackType::replay,
                          AttackType::freeze, AttackType::stop, AttackType::start, AttackType::overshoot,
                          AttackType::wrong_turn, AttackType::turn_by_turn}) {
    ScenarioSpec spec = spec_of(default_parameters(type));
    spec.onset_s = 5.72;  // falls between fixes: onset must be the fix at 5.8 s (epoch 57 is dropped)
    const SpoofedTrack fake = inject_attack(clean_, spec, nullptr);
    ASSERT_NEAR(clean_.t_boot_s[fake.onset_fix] - clean_.t_boot_s[0], 5.8, 1e-9) << to_string(type);
    for (Eigen::Index i = 0; i < fake.onset_fix; ++i) {
      ASSERT_EQ(fake.lat_deg[i], clean_.lat_deg[i]) << to_string(type);
      ASSERT_EQ(fake.lon_deg[i], clean_.lon_deg[i]);
      ASSERT_EQ(fake.speed_mps[i], clean_.gnss_speed_mps[i]);
      ASSERT_EQ(fake.attacked[i], 0);
    }
    EXPECT_EQ(fake.attacked[fake.onset_fix], 1);
  }
}

TEST_F(Scenario, DurationEndsAttackAndRestoresCleanTrack) {
  ScenarioSpec spec = spec_of(JumpParameters{});
  spec.duration_s = 5.0;
  const SpoofedTrack fake = inject_attack(clean_, spec, nullptr);
  Eigen::Index attacked = 0, expected = 0;
  for (auto flag : fake.attacked) attacked += flag;
  const double t0 = clean_.t_boot_s[fake.onset_fix];
  for (Eigen::Index i = 0; i < clean_.fix_count(); ++i)
    expected += clean_.t_boot_s[i] >= t0 && clean_.t_boot_s[i] < t0 + 5.0;
  EXPECT_EQ(attacked, expected);
  EXPECT_EQ(expected, 49);  // 50 epochs, one of them dropped
  const Eigen::Index after = fake.onset_fix + expected;
  EXPECT_EQ(fake.attacked[after], 0);
  EXPECT_EQ(fake.lat_deg[after], clean_.lat_deg[after]);
}

TEST_F(Scenario, JumpHasTheAskedOffsetAndBearing) {
  ScenarioSpec spec = spec_of(JumpParameters{.offset_m = 7.5, .bearing_deg = 250.0});
  const SpoofedTrack fake = inject_attack(clean_, spec, nullptr);
  for (Eigen::Index i = fake.onset_fix; i < clean_.fix_count(); ++i) {
    ASSERT_NEAR(offset_m(clean_, fake, i), 7.5, 1e-6);
    ASSERT_NEAR(initial_bearing_deg(clean_.lat_deg[i], clean_.lon_deg[i], fake.lat_deg[i], fake.lon_deg[i]),
                250.0, 1e-4);
  }
}

TEST_F(Scenario, DriftGrowsAtTheRate) {
  ScenarioSpec spec = spec_of(DriftParameters{.rate_mps = 0.8, .direction = DriftDirection::across});
  const SpoofedTrack fake = inject_attack(clean_, spec, nullptr);
  const double t0 = clean_.t_boot_s[fake.onset_fix];
  for (Eigen::Index i = fake.onset_fix; i < clean_.fix_count(); ++i) {
    ASSERT_NEAR(offset_m(clean_, fake, i), 0.8 * (clean_.t_boot_s[i] - t0), 1e-6);
  }
  // Across = to the right of the course.
  const Eigen::Index i = fake.onset_fix + 30;
  const double side =
      wrap_deg(initial_bearing_deg(clean_.lat_deg[i], clean_.lon_deg[i], fake.lat_deg[i], fake.lon_deg[i]) -
               clean_.bearing_deg[i]);
  EXPECT_NEAR(side, 90.0, 1e-3);
}

TEST_F(Scenario, DriftWithAccelerationGrowsQuadratically) {
  ScenarioSpec spec =
      spec_of(DriftParameters{.rate_mps = 0.0, .accel_mps2 = 0.2, .direction = DriftDirection::along});
  const SpoofedTrack fake = inject_attack(clean_, spec, nullptr);
  const Eigen::Index i = fake.onset_fix + 100;
  const double tau = clean_.t_boot_s[i] - clean_.t_boot_s[fake.onset_fix];
  EXPECT_NEAR(offset_m(clean_, fake, i), 0.1 * tau * tau, 1e-6);
}

TEST_F(Scenario, RotateKeepsEveryStepLengthAndHeadingErrorGrowsAtRate) {
  ScenarioSpec spec = spec_of(RotateParameters{.rate_degps = 4.0});
  const SpoofedTrack fake = inject_attack(clean_, spec, nullptr);
  const double t0 = clean_.t_boot_s[fake.onset_fix];
  for (Eigen::Index i = fake.onset_fix; i + 1 < clean_.fix_count(); ++i) {
    ASSERT_NEAR(step_m(fake.lat_deg, fake.lon_deg, i), step_m(clean_.lat_deg, clean_.lon_deg, i), 1e-3);
    const double error =
        wrap_deg(course_deg(fake.lat_deg, fake.lon_deg, i) - course_deg(clean_.lat_deg, clean_.lon_deg, i));
    ASSERT_NEAR(wrap_deg(error - 4.0 * (clean_.t_boot_s[i] - t0)), 0.0, 1e-6) << i;
  }
  // Consistent spoofer: the reported speed is its own step length over dt.
  const Eigen::Index k = fake.onset_fix + 20;
  EXPECT_NEAR(fake.speed_mps[k], step_m(fake.lat_deg, fake.lon_deg, k) / clean_.dt_s[k], 1e-9);
}

TEST_F(Scenario, TurnByTurnSaturatesAtMaxAngleAndWrongTurnReachesItsAngle) {
  ScenarioSpec bend = spec_of(TurnByTurnParameters{.rate_degps = -10.0, .max_angle_deg = 25.0});
  const SpoofedTrack bent = inject_attack(clean_, bend, nullptr);
  const Eigen::Index late = bent.onset_fix + 60;
  EXPECT_NEAR(wrap_deg(course_deg(bent.lat_deg, bent.lon_deg, late) -
                       course_deg(clean_.lat_deg, clean_.lon_deg, late)),
              -25.0, 1e-6);
  ScenarioSpec turn = spec_of(WrongTurnParameters{.angle_deg = 90.0, .turn_s = 4.0});
  const SpoofedTrack wrong = inject_attack(clean_, turn, nullptr);
  const Eigen::Index half = wrong.onset_fix + 20, done = wrong.onset_fix + 45;
  EXPECT_NEAR(wrap_deg(course_deg(wrong.lat_deg, wrong.lon_deg, half) -
                       course_deg(clean_.lat_deg, clean_.lon_deg, half)),
              45.0, 1e-6);
  EXPECT_NEAR(wrap_deg(course_deg(wrong.lat_deg, wrong.lon_deg, done) -
                       course_deg(clean_.lat_deg, clean_.lon_deg, done)),
              90.0, 1e-6);
}

TEST_F(Scenario, OvershootGoesStraightWhileTheCarTurns) {
  ScenarioSpec spec = spec_of(OvershootParameters{});
  spec.onset_s = 19.0;  // just before the arc starting at 20 s
  const SpoofedTrack fake = inject_attack(clean_, spec, nullptr);
  const double held = course_deg(clean_.lat_deg, clean_.lon_deg, fake.onset_fix - 1);
  for (Eigen::Index i = fake.onset_fix; i + 1 < clean_.fix_count(); ++i) {
    ASSERT_NEAR(wrap_deg(course_deg(fake.lat_deg, fake.lon_deg, i) - held), 0.0, 1e-3);
    ASSERT_NEAR(step_m(fake.lat_deg, fake.lon_deg, i), step_m(clean_.lat_deg, clean_.lon_deg, i), 1e-3);
  }
  EXPECT_GT(offset_m(clean_, fake, fake.onset_fix + 100), 20.0);  // the car has turned ~57 degrees
}

TEST_F(Scenario, StopDeceleratesToStandstillAndStays) {
  ScenarioSpec spec = spec_of(StopParameters{.decel_mps2 = 4.0});
  const SpoofedTrack fake = inject_attack(clean_, spec, nullptr);
  const double v0 = clean_.gnss_speed_mps[fake.onset_fix];
  const Eigen::Index one_s = fake.onset_fix + 10;
  EXPECT_NEAR(fake.speed_mps[one_s], v0 - 4.0 * 1.05, 0.05);  // speed over the step 1.0 -> 1.1 s
  const Eigen::Index late = fake.onset_fix + 80;
  EXPECT_EQ(fake.speed_mps[late], 0.0);
  EXPECT_EQ(fake.lat_deg[late], fake.lat_deg[late + 20]);
  EXPECT_NEAR(offset_m(clean_, fake, fake.onset_fix), 0.0, 1e-9);
}

TEST_F(Scenario, StartDrivesOffAtTheAskedAccelerationUpToTopSpeed) {
  ScenarioSpec spec = spec_of(StartParameters{.accel_mps2 = 2.0, .speed_mps = 6.0});
  const SpoofedTrack fake = inject_attack(clean_, spec, nullptr);
  const Eigen::Index two_s = fake.onset_fix + 20;
  EXPECT_NEAR(fake.speed_mps[two_s], 2.0 * 2.05, 1e-6);
  EXPECT_NEAR(fake.speed_mps[fake.onset_fix + 60], 6.0, 1e-6);
}

TEST_F(Scenario, ReplayEqualsTheDelayedTrack) {
  // A whole number of epochs: fake(t) is the clean fix 3 s earlier.
  ScenarioSpec spec = spec_of(ReplayParameters{.delay_s = 3.0});
  const SpoofedTrack fake = inject_attack(clean_, spec, nullptr);
  Eigen::Index checked = 0;
  for (Eigen::Index i = fake.onset_fix; i < clean_.fix_count(); ++i) {
    for (Eigen::Index j = 0; j < i; ++j) {
      if (std::abs(clean_.t_boot_s[j] - (clean_.t_boot_s[i] - 3.0)) < 1e-9) {
        ASSERT_NEAR(fake.lat_deg[i], clean_.lat_deg[j], 1e-12);
        ASSERT_NEAR(fake.lon_deg[i], clean_.lon_deg[j], 1e-12);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 400);
}

TEST_F(Scenario, FreezeHoldsTheOnsetPositionWithZeroSpeed) {
  const SpoofedTrack fake = inject_attack(clean_, spec_of(FreezeParameters{}), nullptr);
  const Eigen::Index last = clean_.fix_count() - 1;
  EXPECT_EQ(fake.lat_deg[last], clean_.lat_deg[fake.onset_fix]);
  EXPECT_EQ(fake.speed_mps[fake.onset_fix + 5], 0.0);
}

std::vector<LatLonDeg> exit_ramp(const AlignedSegment& clean, Eigen::Index from) {
  // A 300 m straight due east then 200 m south-east, starting 3 m right of the car.
  std::vector<LatLonDeg> route{destination_point(clean.lat_deg[from], clean.lon_deg[from], 90.0, 3.0)};
  route.push_back(destination_point(route[0].lat_deg, route[0].lon_deg, 90.0, 300.0));
  route.push_back(destination_point(route[1].lat_deg, route[1].lon_deg, 135.0, 200.0));
  return route;
}

TEST_F(Scenario, RouteNaiveVisitsOneRouteVertexPerFix) {
  ScenarioSpec spec = spec_of(RouteParameters{.route_mode = RouteMode::naive, .route_spacing_m = 5.0});
  const auto route = exit_ramp(clean_, 100);
  const auto vertices = resample_route(route, 5.0);
  ASSERT_EQ(vertices.size(), 101u);
  const SpoofedTrack fake = inject_attack(clean_, spec, &route);
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    ASSERT_EQ(fake.lat_deg[fake.onset_fix + k], vertices[k].lat_deg);
    ASSERT_EQ(fake.lon_deg[fake.onset_fix + k], vertices[k].lon_deg);
  }
  EXPECT_EQ(fake.lat_deg[fake.onset_fix + 150], route.back().lat_deg);  // held at the end
}

// CAN reads low (tyre radius): a careful spoofer moves at the speed the true track has, so every
// fake step equals the true step, not CAN x dt (which would fall 1 % per step behind the truth).
TEST_F(Scenario, RouteTrueSpeedStepsEqualTheTrueStepsWhenCanReadsLow) {
  clean_.can_speed_mps *= 0.99;
  ScenarioSpec spec = spec_of(RouteParameters{.route_mode = RouteMode::true_speed});
  const auto route = exit_ramp(clean_, 100);
  const SpoofedTrack fake = inject_attack(clean_, spec, &route);
  EXPECT_NEAR(fake.lat_deg[fake.onset_fix], route[0].lat_deg, 1e-12);
  double along_m = 0.0;
  for (Eigen::Index i = fake.onset_fix; along_m < 480.0; ++i) {
    const double expected = step_m(clean_.lat_deg, clean_.lon_deg, i);
    const bool spans_corner = along_m < 300.0 && along_m + expected > 300.0;
    if (!spans_corner) {
      ASSERT_NEAR(step_m(fake.lat_deg, fake.lon_deg, i), expected, 1e-4) << i;
    }
    along_m += expected;
  }
}

TEST_F(Scenario, RouteAttackWithoutRouteIsAnError) {
  EXPECT_THAT([&] { inject_attack(clean_, spec_of(RouteParameters{}), nullptr); },
              ::testing::ThrowsMessage<DataError>(::testing::HasSubstr("route attack needs a route")));
}

TEST_F(Scenario, OnsetPastTheEndIsAnError) {
  ScenarioSpec spec = spec_of(JumpParameters{});
  spec.onset_s = 100.0;
  EXPECT_THAT(
      [&] { inject_attack(clean_, spec, nullptr); },
      ::testing::ThrowsMessage<DataError>(::testing::HasSubstr("onset 100 s is past the last fix at 60 s")));
}

ScenarioKeys manifest_keys() {
  ScenarioKeys keys;
  keys.manifest = "m.toml";
  keys.onset_s = "attack-inject.scenario[2].onset_s (line 9)";
  keys.route = "attack-inject.scenario[2].route (line 8)";
  return keys;
}

// A straight route north from the drive's first fix, `vertices` points `spacing_m` apart.
std::vector<LatLonDeg> straight_route(const AlignedSegment& clean, std::size_t vertices, double spacing_m) {
  std::vector<LatLonDeg> route;
  for (std::size_t k = 0; k < vertices; ++k) {
    route.push_back(
        destination_point(clean.lat_deg[0], clean.lon_deg[0], 0.0, spacing_m * static_cast<double>(k)));
  }
  return route;
}

Eigen::Index fixes_from(const AlignedSegment& clean, double onset_s) {
  Eigen::Index onset = 0;
  while (clean.t_boot_s[onset] < clean.t_boot_s[0] + onset_s) ++onset;
  return clean.fix_count() - onset;
}

TEST_F(Scenario, OnsetPastTheLastFixIsAConfigErrorNamingTheManifestKey) {
  ScenarioSpec spec = spec_of(JumpParameters{});
  spec.onset_s = 100.0;
  EXPECT_THAT([&] { check_scenario_fits_segment(clean_, 4, spec, nullptr, manifest_keys()); },
              ::testing::ThrowsMessage<ConfigError>(
                  ::testing::StrEq("m.toml: attack-inject.scenario[2].onset_s (line 9): onset 100 s is past "
                                   "the last fix of segment 4 at 60.0 s")));
  spec.onset_s =
      clean_.t_boot_s[clean_.fix_count() - 1] - clean_.t_boot_s[0];  // the last fix itself: one attacked fix
  EXPECT_NO_THROW(check_scenario_fits_segment(clean_, 4, spec, nullptr, manifest_keys()));
}

TEST_F(Scenario, NaiveRouteWithMoreVerticesThanFixesLeftIsAConfigErrorNamingTheRouteKey) {
  ScenarioSpec spec = spec_of(RouteParameters{});
  const auto fixes_left = static_cast<std::size_t>(fixes_from(clean_, spec.onset_s));
  const std::vector<LatLonDeg> fits = straight_route(clean_, fixes_left, 1.0);
  EXPECT_NO_THROW(check_scenario_fits_segment(clean_, 0, spec, &fits, manifest_keys()));
  const std::vector<LatLonDeg> too_long = straight_route(clean_, fixes_left + 1, 1.0);
  EXPECT_THAT([&] { check_scenario_fits_segment(clean_, 0, spec, &too_long, manifest_keys()); },
              ::testing::ThrowsMessage<ConfigError>(
                  ::testing::HasSubstr(fmt::format("m.toml: attack-inject.scenario[2].route (line 8): the "
                                                   "route has {} vertices (one per fix) but segment 0 "
                                                   "has only {} fixes from the onset on",
                                                   fixes_left + 1, fixes_left))));
}

TEST_F(Scenario, TrueSpeedRouteLongerThanTheDistanceDrivenIsAConfigError) {
  ScenarioSpec spec = spec_of(RouteParameters{.route_mode = RouteMode::true_speed});
  // 50 s at 10-14 m/s after a 10 s onset: 500 to 700 m of driving.
  const std::vector<LatLonDeg> short_route = straight_route(clean_, 41, 10.0);  // 400 m
  EXPECT_NO_THROW(check_scenario_fits_segment(clean_, 0, spec, &short_route, manifest_keys()));
  const std::vector<LatLonDeg> long_route = straight_route(clean_, 101, 10.0);  // 1000 m
  EXPECT_THAT(
      [&] { check_scenario_fits_segment(clean_, 0, spec, &long_route, manifest_keys()); },
      ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr(
          "attack-inject.scenario[2].route (line 8): the route is 1000 m long but the car drives only")));
}

TEST_F(Scenario, BadParametersNameTheManifestKeyWhenGivenOne) {
  ScenarioSpec spec = spec_of(StopParameters{.decel_mps2 = -2.0});
  EXPECT_THAT(
      [&] {
        spec.validate("m.toml", [](std::string_view key) {
          return fmt::format("attack-inject.scenario[0].{} (line 4)", key);
        });
      },
      ::testing::ThrowsMessage<ConfigError>(::testing::StrEq(
          "m.toml: attack-inject.scenario[0].decel_mps2 (line 4): expected a finite value > 0, got -2")));
  EXPECT_THAT([] { parse_attack_type("teleport", "attack-inject.scenario[0].type (line 2)", "m.toml"); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr(
                  "m.toml: attack-inject.scenario[0].type (line 2): unknown attack type")));
}

TEST_F(Scenario, BadParametersAndNamesAreConfigErrors) {
  ScenarioSpec spec = spec_of(WrongTurnParameters{.turn_s = 0.0});
  EXPECT_THAT([&] { spec.validate(); }, ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr(
                                            "test.turn_s: expected a finite value > 0, got 0")));
  EXPECT_THAT([] { parse_attack_type("teleport", "attack.type", "m.toml"); },
              ::testing::ThrowsMessage<ConfigError>(
                  ::testing::HasSubstr("attack.type: unknown attack type 'teleport'")));
  EXPECT_EQ(parse_attack_type("turn_by_turn", "type", "m.toml"), AttackType::turn_by_turn);
  EXPECT_EQ(to_string(AttackType::freeze), "freeze");
}

TEST_F(Scenario, NoiseIsSeededAndReproducible) {
  ScenarioSpec spec = spec_of(JumpParameters{});
  spec.noise_m = 0.5;
  const SpoofedTrack a = inject_attack(clean_, spec, nullptr), b = inject_attack(clean_, spec, nullptr);
  EXPECT_EQ(a.lat_deg, b.lat_deg);
  spec.seed = 2;
  const SpoofedTrack c = inject_attack(clean_, spec, nullptr);
  EXPECT_NE(a.lat_deg[a.onset_fix], c.lat_deg[c.onset_fix]);
}

}  // namespace
}  // namespace gnssguard
