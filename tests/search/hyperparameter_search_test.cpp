// NLopt hyperparameter search: finds known optima, records every evaluation, answers repeated
// rounded points from the cache, honours budgets and names bad algorithms.
#include "search/hyperparameter_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/error.hpp"

namespace gnssguard {
namespace {

// Minimum at x = 3 (integer), y = 0.25, log-scaled z = 1e-2.
double bowl(const std::vector<double>& v) {
  return std::pow(v[0] - 3.0, 2) + 10.0 * std::pow(v[1] - 0.25, 2) + std::pow(std::log10(v[2]) + 2.0, 2);
}

std::vector<SearchParameter> bowl_parameters() {
  return {{"units", 1, 10, true, false},
          {"dropout", 0.0, 1.0, false, false},
          {"learning_rate", 1e-4, 1.0, false, true}};
}

TEST(Minimise, FindsQuadraticOptimumWithIntegerCoordinate) {
  SearchOptions options;
  options.max_trials = 300;
  int calls = 0;
  const SearchResult result = minimise(bowl_parameters(), options, [&](const std::vector<double>& v) {
    ++calls;
    return bowl(v);
  });
  const Trial& best = result.trials[result.best_trial];
  EXPECT_EQ(best.values[0], 3.0);
  EXPECT_NEAR(best.values[1], 0.25, 0.01);
  EXPECT_NEAR(std::log10(best.values[2]), -2.0, 0.03);
  EXPECT_LT(best.objective, 1e-3);
  EXPECT_EQ(result.evaluations, calls);
  EXPECT_FALSE(result.nlopt_result.empty());
}

TEST(Minimise, TraceHoldsEveryEvaluationInOrderAndCacheHitsAreMarked) {
  SearchOptions options;
  options.max_trials = 25;
  std::vector<std::vector<double>> asked;
  std::size_t callbacks = 0;
  const SearchResult result = minimise(
      bowl_parameters(), options,
      [&](const std::vector<double>& v) {
        asked.push_back(v);
        return bowl(v);
      },
      [&](const SearchResult& so_far) { callbacks = so_far.trials.size(); });
  EXPECT_EQ(result.evaluations, 25);
  EXPECT_EQ(result.nlopt_result, "MAXEVAL_REACHED");
  EXPECT_EQ(callbacks, result.trials.size());
  std::size_t fresh = 0;
  for (const Trial& trial : result.trials) {
    EXPECT_EQ(trial.objective, bowl(trial.values));
    EXPECT_EQ(std::round(trial.values[0]), trial.values[0]) << "integer parameter not rounded";
    if (!trial.from_cache) {
      ASSERT_LT(fresh, asked.size());
      EXPECT_EQ(trial.values, asked[fresh]);
      ++fresh;
    } else {
      EXPECT_EQ(trial.seconds, 0.0);
    }
  }
  EXPECT_EQ(fresh, asked.size());
}

TEST(Minimise, RepeatedRoundedPointsComeFromTheCache) {
  // One integer parameter over 0..4: only five distinct points exist, NLopt asks for more.
  SearchOptions options;
  options.algorithm = "LN_NELDERMEAD";
  options.max_trials = 50;
  int calls = 0;
  const SearchResult result =
      minimise({{"layers", 0, 4, true, false}}, options, [&](const std::vector<double>& v) {
        ++calls;
        return std::abs(v[0] - 2.0);
      });
  EXPECT_LE(calls, 5);
  EXPECT_GT(result.trials.size(), static_cast<std::size_t>(calls));
  EXPECT_EQ(result.trials[result.best_trial].values[0], 2.0);
  bool any_cached = false;
  for (const Trial& trial : result.trials) any_cached = any_cached || trial.from_cache;
  EXPECT_TRUE(any_cached);
}

TEST(Minimise, GlobalAlgorithmIsReproducibleForASeed) {
  SearchOptions options;
  options.algorithm = "GN_CRS2_LM";
  options.max_trials = 40;
  options.seed = 17;
  const SearchResult first = minimise(bowl_parameters(), options, bowl);
  const SearchResult second = minimise(bowl_parameters(), options, bowl);
  ASSERT_EQ(first.trials.size(), second.trials.size());
  for (std::size_t k = 0; k < first.trials.size(); ++k)
    EXPECT_EQ(first.trials[k].values, second.trials[k].values);
}

TEST(Minimise, StartsFromTheInitialPoint) {
  SearchOptions options;
  options.max_trials = 3;
  options.initial = {7, 0.5, 1e-3};
  const SearchResult result = minimise(bowl_parameters(), options, bowl);
  EXPECT_EQ(result.trials.front().values[0], 7.0);
  EXPECT_NEAR(result.trials.front().values[1], 0.5, 1e-12);
  EXPECT_NEAR(result.trials.front().values[2], 1e-3, 1e-15);
}

TEST(Minimise, ObjectiveExceptionStopsAndPropagates) {
  SearchOptions options;
  int calls = 0;
  EXPECT_THROW(minimise(bowl_parameters(), options,
                        [&](const std::vector<double>&) -> double {
                          if (++calls == 3) throw std::runtime_error("training diverged");
                          return 1.0 * calls;
                        }),
               std::runtime_error);
  EXPECT_EQ(calls, 3);
}

TEST(Minimise, UnknownAlgorithmListsTheValidChoices) {
  SearchOptions options;
  options.algorithm = "LN_MAGIC";
  try {
    minimise(bowl_parameters(), options, bowl);
    FAIL();
  } catch (const ConfigError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind("search.algorithm: unknown algorithm \"LN_MAGIC\"; expected one of ", 0), 0u)
        << message;
    EXPECT_NE(message.find("LN_SBPLX"), std::string::npos);
    EXPECT_NE(message.find("GN_DIRECT_L"), std::string::npos);
    EXPECT_EQ(message.find("LD_"), std::string::npos);
  }
}

TEST(Minimise, GradientBasedAlgorithmIsRejected) {
  SearchOptions options;
  options.algorithm = "LD_LBFGS";
  try {
    minimise(bowl_parameters(), options, bowl);
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_EQ(
        std::string(error.what()).rfind("search.algorithm: not a derivative-free algorithm \"LD_LBFGS\"", 0),
        0u)
        << error.what();
  }
}

TEST(SearchOptions, RejectsLogScaleWithNonPositiveLowerBound) {
  SearchOptions options;
  try {
    options.validate({{"learning_rate", 0.0, 1.0, false, true}});
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_STREQ(error.what(), "search.parameters.learning_rate: log10 scale needs lower > 0, got 0");
  }
}

}  // namespace
}  // namespace gnssguard
