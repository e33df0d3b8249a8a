// Tests of Siegmund's CUSUM run-length approximation against its closed form and a simulation.
#include "stats/cusum_run_length.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.hpp"

namespace gnssguard {
namespace {

TEST(CusumRunLength, InControlRunLengthMatchesTheClosedForm) {
  // k = 0.5, h = 4: b = 5.166, (exp(5.166) - 5.166 - 1) / 0.5
  const double b = 4.0 + 1.166;
  EXPECT_NEAR(cusum_average_run_length(0.5, 4.0), (std::exp(b) - b - 1.0) / 0.5, 1e-9);
}

TEST(CusumRunLength, ZeroDeltaIsBSquared) {
  EXPECT_NEAR(cusum_average_run_length(0.5, 2.0, 0.5), 3.166 * 3.166, 1e-12);
}

TEST(CusumRunLength, ThresholdForRunLengthInvertsTheApproximation) {
  const double h = cusum_threshold_for_run_length(0.5, 1e6);
  EXPECT_NEAR(cusum_average_run_length(0.5, h), 1e6, 1e-3);
}

TEST(CusumRunLength, ApproximationAgreesWithSimulationWithinTenPercent) {
  // k = 0.5, h = 3: Siegmund gives about 118 samples; the simulated mean of 4000 runs is within 10 %.
  std::mt19937_64 generator(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  double total_samples = 0.0;
  const int runs = 4000;
  for (int run = 0; run < runs; ++run) {
    double statistic = 0.0;
    long samples = 0;
    do {
      statistic = std::max(0.0, statistic + noise(generator) - 0.5);
      ++samples;
    } while (statistic <= 3.0);
    total_samples += static_cast<double>(samples);
  }
  EXPECT_NEAR(total_samples / runs / cusum_average_run_length(0.5, 3.0), 1.0, 0.1);
}

TEST(CusumRunLength, NonPositiveDriftHasNoFiniteDesign) {
  EXPECT_THROW(cusum_threshold_for_run_length(0.0, 1e4), NumericError);
}

}  // namespace
}  // namespace gnssguard
