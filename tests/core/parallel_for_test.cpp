// parallel_for: every iteration runs once, and an exception thrown inside the parallel loop reaches
// the caller instead of terminating the process.
#include "core/parallel_for.hpp"

#include <gtest/gtest.h>
#include <omp.h>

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
    if (i == 7) throw ConfigError("scenarios.toml", "attack-inject.scenario[7].onset_s", "past the end of the drive");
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

}  // namespace
}  // namespace gnssguard
