// An OpenMP loop that lets an exception out. An exception that leaves an OpenMP structured block
// terminates the process ("terminate called recursively", exit 134), so a bad input met inside a
// parallel loop would never reach main's one-line error. Every parallel loop of the pipeline goes
// through parallel_for (or parallel_for_with_state, for loops that keep a workspace per thread): the
// first exception any iteration throws is kept, the remaining iterations are skipped, and it is
// rethrown on the calling thread after the loop.
#pragma once

#include <omp.h>

#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <optional>
#include <type_traits>

namespace gnssguard {

namespace detail {

// The first exception of a parallel loop, and whether one was thrown (read without the lock, so
// the iterations left can be skipped cheaply).
class FirstError {
 public:
  void keep_current() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = std::current_exception();
    failed_.store(true, std::memory_order_relaxed);
  }
  bool failed() const { return failed_.load(std::memory_order_relaxed); }
  void rethrow_if_any() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::exception_ptr error_;
  std::mutex mutex_;
  std::atomic<bool> failed_{false};
};

}  // namespace detail

/// Runs `body(i)` for i in [0, count), one iteration per thread at a time (schedule(static, 1), so
/// long iterations such as one training per seed spread over the threads). Rethrows the first
/// exception thrown by any iteration once every thread has stopped.
template <typename Body>
void parallel_for(std::size_t count, Body&& body) {
  detail::FirstError first_error;
  const auto signed_count = static_cast<long>(count);
#pragma omp parallel for schedule(static, 1)
  for (long i = 0; i < signed_count; ++i) {
    if (first_error.failed()) continue;
    try {
      body(static_cast<std::size_t>(i));
    } catch (...) {
      first_error.keep_current();
    }
  }
  first_error.rethrow_if_any();
}

/// Runs `body(state, i)` for i in [0, count) with one `state = make_state()` per thread, made
/// inside the parallel region (a workspace such as an LSTM evaluator: never shared between
/// threads). Iterations go to the threads in contiguous blocks (schedule(static)). Inside another
/// parallel region the loop runs on the calling thread alone, with one state. Rethrows the first
/// exception thrown by `make_state` or `body` once every thread has stopped.
template <typename MakeState, typename Body>
void parallel_for_with_state(std::size_t count, MakeState&& make_state, Body&& body) {
  using State = std::invoke_result_t<MakeState&>;
  detail::FirstError first_error;
  const auto signed_count = static_cast<long>(count);
#pragma omp parallel if (!omp_in_parallel())
  {
    std::optional<State> state;
    try {
      state.emplace(make_state());
    } catch (...) {
      first_error.keep_current();
    }
    // Every thread must reach the worksharing loop, even one whose state failed.
#pragma omp for schedule(static)
    for (long i = 0; i < signed_count; ++i) {
      if (!state || first_error.failed()) continue;
      try {
        body(*state, static_cast<std::size_t>(i));
      } catch (...) {
        first_error.keep_current();
      }
    }
  }
  first_error.rethrow_if_any();
}

}  // namespace gnssguard
