// Progress of long work ("ingest: 12/40 segments"): a self-updating line on a terminal, nothing in
// logs (stderr not a terminal), so batch logs stay readable.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace gnssguard {

class Progress {
 public:
  /// `label` such as "ingest", `unit` such as "segments"; `total` 0 when unknown.
  Progress(std::string label, std::string unit, std::size_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Reports `done` items, with an optional short note ("loss 0.0231").
  void update(std::size_t done, const std::string& note = "");
  /// Ends the line on a terminal.
  void finish();

  static bool stderr_is_terminal();

 private:
  std::string label_;
  std::string unit_;
  std::size_t total_;
  bool terminal_;
  bool finished_ = false;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace gnssguard
