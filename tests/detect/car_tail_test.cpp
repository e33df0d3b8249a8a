// Thresholds that learn the car's tail: each route's factor comes from its own car's earlier routes
// of the same kind, never lowers the design, and brings a car whose scores are heavier than the
// design back to about the designed rate.
#include "detection/thresholds/car_tail.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.hpp"
#include "core/manifest.hpp"
#include "detection/evaluation/car_tail_learning.hpp"
#include "detection/evaluation/detect_stage.hpp"
#include "detection/evaluation/metrics.hpp"
#include "detection/signals/detector_io.hpp"
#include "detection/thresholds/designed_threshold.hpp"

namespace gnssguard {
namespace {

constexpr double kFixesPerHour = 36000.0;  // 10 Hz
constexpr Eigen::Index kFixesPerSegment = 600;

DesignInputs one_per_hour() {
  DesignInputs design;
  design.false_alarms_per_hour = 1.0;
  design.fixes_per_hour = kFixesPerHour;
  return design;
}

/// |N(0, 1)| x sigma at every fix: a score in sigmas whose null is `sigma` times too wide.
ScoredSegment segment_of(const std::string& car, int route, int number, double sigma, std::mt19937& random,
                         int kind = 0) {
  std::normal_distribution<double> normal(0.0, 1.0);
  ScoredSegment segment;
  segment.source = "/data/Chunk_1/" + car + "|2019-06-03--" + std::to_string(10 + route) + "-00-00/" +
                   std::to_string(number);
  segment.kind = kind;
  segment.score.resize(kFixesPerSegment);
  for (Eigen::Index i = 0; i < kFixesPerSegment; ++i) segment.score[i] = std::abs(normal(random)) * sigma;
  segment.hours = static_cast<double>(kFixesPerSegment) / kFixesPerHour;
  return segment;
}

std::vector<ScoredSegment> car_routes(const std::string& car, int routes, double sigma,
                                      std::mt19937& random) {
  std::vector<ScoredSegment> segments;
  for (int route = 0; route < routes; ++route) {
    for (int number = 0; number < 10; ++number)
      segments.push_back(segment_of(car, route, number, sigma, random));
  }
  return segments;
}

std::size_t alarm_events(const std::vector<CleanScores>& clean, double threshold) {
  std::size_t events = 0;
  for (const CleanScores& stretch : clean) {
    const std::vector<std::uint8_t> alarm = alarms_above(stretch.score, threshold);
    events += alarm_event_count(alarm, 0, alarm.size());
  }
  return events;
}

/// No cap, no step limit, no vetting: what the tail alone learns.
constexpr CarTailLimits kUnlimited{1e9, 1e9, false};

double chi1_threshold() {
  ThresholdDesign chi;
  chi.null_model = NullModel::chi;
  chi.degrees_of_freedom = 1.0;
  return design_threshold(chi, one_per_hour(), "test");
}

TEST(CarTail, TheCarIsTheDongleOfTheRouteFolder) {
  EXPECT_EQ(car_of("/data/Chunk_1/0000000000000003|2019-06-03--20-10-18/5"),
            "/data/Chunk_1/0000000000000003");
  EXPECT_EQ(car_of("/data/Chunk_1/0000000000000003|2019-06-04--00-22-45/0"),
            car_of("/data/Chunk_1/0000000000000003|2019-06-03--20-10-18/5"));
  EXPECT_EQ(car_of("/data/drive/7"), "/data/drive");  // no dongle id: the route is the car
}

TEST(CarTail, ACarThreeTimesNoisierThanTheDesignIsBroughtBackToAboutTheDesignedRate) {
  std::mt19937 random(7);
  const std::vector<ScoredSegment> segments = car_routes("0000000000000003", 24, 3.0, random);
  const double threshold = chi1_threshold();
  const std::vector<CarTailScale> scales =
      car_tail_scales(segments, threshold, one_per_hour(), "test", kUnlimited);
  ASSERT_EQ(scales.size(), segments.size());
  EXPECT_EQ(scales.front().scale, 1.0);  // the first route has no history
  EXPECT_FALSE(scales.front().fitted);
  std::vector<CleanScores> unscaled, scaled;
  for (std::size_t s = 10; s < segments.size(); ++s) {  // from the second route on
    unscaled.push_back({segments[s].score, segments[s].hours * 3600.0});
    scaled.push_back({segments[s].score / scales[s].scale, segments[s].hours * 3600.0});
    if (s >= 60) {
      EXPECT_NEAR(scales[s].scale, 3.0, 0.6) << s;
    }
  }
  const double hours = 23.0 / 6.0;
  const double events_unscaled = static_cast<double>(alarm_events(unscaled, threshold));
  const double events_scaled = static_cast<double>(alarm_events(scaled, threshold));
  EXPECT_GT(events_unscaled / hours, 1000.0);
  EXPECT_LE(events_scaled / hours, 3.0);
}

TEST(CarTail, NeverLowersTheDesignForACarQuieterThanIt) {
  std::mt19937 random(8);
  const std::vector<ScoredSegment> segments = car_routes("0000000000000003", 12, 0.5, random);
  for (const CarTailScale& scale : car_tail_scales(segments, chi1_threshold(), one_per_hour(), "test"))
    EXPECT_EQ(scale.scale, 1.0);
}

TEST(CarTail, AnotherCarsHistoryIsNotUsed) {
  std::mt19937 random(9);
  std::vector<ScoredSegment> segments = car_routes("0000000000000001", 12, 3.0, random);
  const std::size_t second_car = segments.size();
  for (const ScoredSegment& segment : car_routes("0000000000000002", 2, 1.0, random))
    segments.push_back(segment);
  const std::vector<CarTailScale> scales =
      car_tail_scales(segments, chi1_threshold(), one_per_hour(), "test", kUnlimited);
  EXPECT_GT(scales[second_car - 1].scale, 2.0);
  EXPECT_EQ(scales[second_car].scale, 1.0);  // its own first route: no history of its own
  EXPECT_EQ(scales[second_car].history_hours, 0.0);
  EXPECT_LT(scales.back().scale, 1.5);  // its second route learns on its own first, not on the noisy car
}

TEST(CarTail, EachKindOfLearningHasItsOwnHistory) {
  std::mt19937 random(10);
  std::vector<ScoredSegment> segments;
  for (int route = 0; route < 40; ++route) {
    segments.push_back(
        segment_of("0000000000000003", route, 0, 3.0, random, 0));  // learnt on its own first stretch
    for (int number = 1; number < 10; ++number)
      segments.push_back(segment_of("0000000000000003", route, number, 1.0, random, 2));
  }
  const std::vector<CarTailScale> scales =
      car_tail_scales(segments, chi1_threshold(), one_per_hour(), "test", kUnlimited);
  EXPECT_NEAR(scales[390].scale, 3.0, 0.9);         // route 39's first segment
  EXPECT_LT(scales[391].scale, 1.3);                // and the rest of it
  EXPECT_EQ(scales[391].scale, scales[399].scale);  // with over 2 h of history: one factor per route and kind
}

TEST(CarTail, AShortHistoryLearnsOnEverySegmentBeforeThisOne) {
  std::mt19937 random(11);
  const std::vector<ScoredSegment> segments = car_routes("0000000000000003", 2, 3.0, random);
  const std::vector<CarTailScale> scales =
      car_tail_scales(segments, chi1_threshold(), one_per_hour(), "test", kUnlimited);
  EXPECT_EQ(scales[0].history_hours, 0.0);
  EXPECT_NEAR(scales[5].history_hours, 5.0 / 60.0, 1e-9);  // the first route's first five minutes
  EXPECT_GT(scales[5].scale, 2.0);                         // its largest score is already above the design
}

TEST(CarTail, TheHistoryIsHeldToTheDesignedRateItself) {
  EXPECT_EQ(events_held_to(1.0, 0.9), 0u);  // under an hour: not one event, its maximum
  EXPECT_EQ(events_held_to(1.0, 1.0), 1u);
  EXPECT_EQ(events_held_to(1.0, 4.8), 4u);
  EXPECT_EQ(events_held_to(1.0, 20.0), 20u);  // the rule before allowed 12: about 0.6 of the rate
  EXPECT_EQ(events_held_to(0.5, 20.0), 10u);
}

TEST(CarTail, TheLearntThresholdLeavesTheDesignedRatesEventsInTheHistory) {
  // 6 h of history whose scores are 0 but for nine one-fix events of heights 20 to 28 (too few runs
  // for a GPD): at 1 per hour it may hold 6 events, so its threshold is 22; the rule before let
  // its upper 95 % bound reach 1 per hour, 1 event, and set 27.
  std::vector<ScoredSegment> segments;
  for (int route = 0; route < 37; ++route) {
    for (int number = 0; number < 10; ++number) {
      ScoredSegment segment;
      segment.source = "/data/Chunk_1/0000000000000003|2019-06-03--" + std::to_string(10 + route) +
                       "-00-00/" + std::to_string(number);
      segment.score = Eigen::VectorXd::Zero(kFixesPerSegment);
      segment.hours = static_cast<double>(kFixesPerSegment) / kFixesPerHour;
      if (number == 3 && route < 9) segment.score[100] = 20.0 + route;
      segments.push_back(std::move(segment));
    }
  }
  const std::vector<CarTailScale> scales =
      car_tail_scales(segments, 10.0, one_per_hour(), "test", kUnlimited);
  const CarTailScale& last_route = scales[360];
  EXPECT_NEAR(last_route.history_hours, 6.0, 1e-9);
  EXPECT_FALSE(last_route.fitted);
  EXPECT_FALSE(last_route.from_maximum);
  EXPECT_DOUBLE_EQ(last_route.scale, 2.2);
}

TEST(CarTail, VettingLeavesASegmentThatAlarmedOutOfLaterHistories) {
  std::mt19937 random(12);
  std::vector<ScoredSegment> segments = car_routes("0000000000000003", 2, 1.0, random);
  segments[4].score[300] = 100.0;  // an alarm (an attack, perhaps) on the first route
  CarTailLimits vetted = kUnlimited;
  vetted.vet = true;
  const std::vector<CarTailScale> with =
      car_tail_scales(segments, chi1_threshold(), one_per_hour(), "test", vetted);
  const std::vector<CarTailScale> without =
      car_tail_scales(segments, chi1_threshold(), one_per_hour(), "test", kUnlimited);
  EXPECT_TRUE(with[4].alarmed);
  EXPECT_EQ(with[15].vetted_out, 1u);
  EXPECT_NEAR(with[15].history_hours, 14.0 / 60.0, 1e-9);  // 15 segments before it, less the one
  EXPECT_LT(with[15].scale, 1.5);      // the rest of its history is the design's own noise
  EXPECT_GT(without[15].scale, 10.0);  // unvetted, the alarm itself sets its threshold
}

TEST(CarTail, TheFactorNeverExceedsItsCap) {
  std::mt19937 random(13);
  const std::vector<ScoredSegment> segments = car_routes("0000000000000003", 3, 5.0, random);
  CarTailLimits capped = kUnlimited;
  capped.max_factor = 2.0;
  const std::vector<CarTailScale> scales =
      car_tail_scales(segments, chi1_threshold(), one_per_hour(), "test", capped);
  for (const CarTailScale& scale : scales) EXPECT_LE(scale.scale, 2.0);
  EXPECT_EQ(scales.back().scale, 2.0);
  EXPECT_TRUE(scales.back().capped);
}

TEST(CarTail, TheFactorMovesByAtMostItsStepFromOneRouteToTheNext) {
  std::mt19937 random(14);
  const std::vector<ScoredSegment> segments = car_routes("0000000000000003", 6, 3.0, random);
  CarTailLimits stepped = kUnlimited;
  stepped.max_step_per_route = 1.1;
  const std::vector<CarTailScale> scales =
      car_tail_scales(segments, chi1_threshold(), one_per_hour(), "test", stepped);
  double previous_route = 1.0;
  for (int route = 0; route < 6; ++route) {
    for (int number = 0; number < 10; ++number) {
      const double scale = scales[static_cast<std::size_t>(route * 10 + number)].scale;
      EXPECT_LE(scale, previous_route * 1.1 + 1e-12) << route << "/" << number;
      EXPECT_GE(scale, previous_route / 1.1 - 1e-12) << route << "/" << number;
    }
    previous_route = scales[static_cast<std::size_t>(route * 10 + 9)].scale;
  }
  EXPECT_NEAR(scales.back().scale, std::pow(1.1, 6), 1e-9);  // a 3x car, held to 1.1 a route
  EXPECT_TRUE(scales.back().step_limited);
}

TEST(CarTail, AHistoryTooShortForTheRateSaysItFellBackToItsMaximum) {
  std::mt19937 random(15);
  const std::vector<ScoredSegment> segments = car_routes("0000000000000003", 2, 3.0, random);
  const std::vector<CarTailScale> scales =
      car_tail_scales(segments, chi1_threshold(), one_per_hour(), "test", kUnlimited);
  EXPECT_TRUE(scales[5].from_maximum);   // 5 minutes: not one event at 1 per hour
  EXPECT_FALSE(scales[0].from_maximum);  // no history at all: the design itself
  const std::string summary = car_tail_summary(segments, scales, kUnlimited, 0);
  EXPECT_NE(summary.find("too short for the designed rate"), std::string::npos) << summary;
  EXPECT_NE(summary.find("2 of 2 routes had a history too short"), std::string::npos)
      << summary;  // both routes, each per segment
}

TEST(CarTail, TheManifestKeyNeedsADesignedRate) {
  const DetectOptions defaults =
      DetectOptions::from_manifest(Manifest::parse("[detect]\n", "m.toml").section("detect"));
  EXPECT_EQ(defaults.thresholds.threshold_learning, ThresholdLearning::none);
  const DetectOptions car = DetectOptions::from_manifest(
      Manifest::parse("[detect]\nfalse_alarms_per_hour = 1.0\nthreshold_learning = \"car\"\n", "m.toml")
          .section("detect"));
  EXPECT_EQ(car.thresholds.threshold_learning, ThresholdLearning::car);
  EXPECT_THROW(DetectOptions::from_manifest(
                   Manifest::parse("[detect]\nthreshold_learning = \"car\"\n", "m.toml").section("detect")),
               ConfigError);
  EXPECT_THROW(
      DetectOptions::from_manifest(
          Manifest::parse("[detect]\nfalse_alarms_per_hour = 1.0\nthreshold_learning = \"drive\"\n", "m.toml")
              .section("detect")),
      ConfigError);
}

}  // namespace
}  // namespace gnssguard
