// parallel_for: every iteration runs once, and an exception thrown inside the parallel loop reaches
// the caller instead of terminating the process.
#include "core/parallel_for.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "core/error.hpp"

namespace gnssguard {
namespace {

TEST(ParallelFor, RunsEveryIterationOnceAtTwoThreads) {
  omp_set_num_threads(2);
  std::vector<int> runs(101, 0);
  parallel_for(runs.size(), [&](std::size_t i) { runs[i] += 1; });
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i], 1) << "iteration " << i;
}

TEST(ParallelFor, RethrowsAnExceptionThrownInsideTheLoopOnTheCallingThread) {
  omp_set_num_threads(2);
  const auto throw_at_seven = [](std::size_t i) {
    if (i == 7)
      throw ConfigError("scenarios.toml", "attack-inject.scenario[7].onset_s", "past the end of the drive");
  };
  try {
    parallel_for(16, throw_at_seven);
    FAIL() << "no exception reached the caller";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("onset_s"), std::string::npos) << error.what();
  }
}

TEST(ParallelFor, KeepsOneExceptionWhenEveryIterationThrows) {
  omp_set_num_threads(2);
  EXPECT_THROW(parallel_for(8, [](std::size_t) { throw std::runtime_error("every iteration fails"); }),
               std::runtime_error);
}

TEST(ParallelFor, DoesNothingForZeroIterations) {
  int calls = 0;
  parallel_for(0, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

// A per-thread workspace that records which thread made it.
struct Workspace {
  int thread = omp_get_thread_num();
};

TEST(ParallelForWithState, RunsEveryIterationOnceWithAStateOwnedByItsThread) {
  omp_set_num_threads(2);
  std::vector<int> runs(101, 0);
  std::atomic<int> states{0};
  parallel_for_with_state(
      runs.size(),
      [&] {
        ++states;
        return Workspace{};
      },
      [&](Workspace& workspace, std::size_t i) {
        EXPECT_EQ(workspace.thread, omp_get_thread_num());
        runs[i] += 1;
      });
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i], 1) << "iteration " << i;
  EXPECT_GE(states.load(), 1);
  EXPECT_LE(states.load(), 2);
}

TEST(ParallelForWithState, RethrowsAnExceptionThrownInsideTheLoopOnTheCallingThread) {
  omp_set_num_threads(2);
  const auto throw_at_forty = [](Workspace&, std::size_t i) {
    if (i == 40) throw NumericError("model.h5", "/model/parameters", "prediction is NaN");
  };
  try {
    parallel_for_with_state(
        64, [] { return Workspace{}; }, throw_at_forty);
    FAIL() << "no exception reached the caller";
  } catch (const NumericError& error) {
    EXPECT_STREQ(error.what(), "model.h5: /model/parameters: prediction is NaN");
  }
}

TEST(ParallelForWithState, RethrowsAnExceptionThrownWhileMakingTheState) {
  omp_set_num_threads(2);
  std::atomic<int> calls{0};
  const auto failing_state = []() -> Workspace { throw ConfigError("", "train.hidden_units", "no layer"); };
  const auto count_call = [&](Workspace&, std::size_t) { ++calls; };
  EXPECT_THROW(parallel_for_with_state(8, failing_state, count_call), ConfigError);
  EXPECT_EQ(calls.load(), 0);
}

TEST(ParallelForWithState, InsideAParallelRegionRunsOnTheCallingThreadWithOneState) {
  omp_set_num_threads(2);
  std::vector<int> states(2, 0);
  std::vector<int> runs(2 * 10, 0);
#pragma omp parallel num_threads(2)
  {
    const auto outer = static_cast<std::size_t>(omp_get_thread_num());
    parallel_for_with_state(
        10,
        [&] {
          ++states[outer];
          return Workspace{};
        },
        [&](Workspace& workspace, std::size_t i) {
          EXPECT_EQ(workspace.thread, 0);  // the calling thread, alone in its own one-thread team
          runs[outer * 10 + i] += 1;
        });
  }
  for (int made : states) EXPECT_LE(made, 1);
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i], 1) << "iteration " << i;
}

}  // namespace
}  // namespace gnssguard
