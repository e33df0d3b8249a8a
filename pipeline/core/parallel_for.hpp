// An OpenMP loop that lets an exception out. An exception that leaves an OpenMP structured block
// terminates the process ("terminate called recursively", exit 134), so a bad input met inside a
// parallel loop would never reach main's one-line error. Every parallel loop of the pipeline goes
// through parallel_for: the first exception any iteration throws is kept, the remaining iterations
// are skipped, and it is rethrown on the calling thread after the loop.
#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>

namespace gnssguard {

/// Runs `body(i)` for i in [0, count), one iteration per thread at a time (schedule(static, 1), so
/// long iterations such as one training per seed spread over the threads). Rethrows the first
/// exception thrown by any iteration once every thread has stopped.
template <typename Body>
void parallel_for(std::size_t count, Body&& body) {
  std::exception_ptr first_error;
  std::mutex error_mutex;
  std::atomic<bool> failed{false};
  const auto signed_count = static_cast<long>(count);
#pragma omp parallel for schedule(static, 1)
  for (long i = 0; i < signed_count; ++i) {
    if (failed.load(std::memory_order_relaxed)) continue;
    try {
      body(static_cast<std::size_t>(i));
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!first_error) first_error = std::current_exception();
      failed.store(true, std::memory_order_relaxed);
    }
  }
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace gnssguard
