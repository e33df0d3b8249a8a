// Terminal progress lines, throttled to ten redraws a second.
#include "core/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace gnssguard {

bool Progress::stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, std::string unit, std::size_t total)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      terminal_(stderr_is_terminal()),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_ - std::chrono::seconds(1)) {}

Progress::~Progress() { finish(); }

void Progress::update(std::size_t done, const std::string& note) {
  if (!terminal_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100) && done != total_) return;
  last_draw_ = now;
  drawn_ = true;
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  std::string line = total_ > 0 ? fmt::format("{}: {}/{} {}", label_, done, total_, unit_)
                                : fmt::format("{}: {} {}", label_, done, unit_);
  if (!note.empty()) line += "  " + note;
  line += fmt::format("  [{:.1f} s]", elapsed_s);
  std::fprintf(stderr, "\r\033[K%s", line.c_str());
  std::fflush(stderr);
}

void Progress::finish() {
  if (!terminal_ || finished_) return;
  finished_ = true;
  if (drawn_) std::fprintf(stderr, "\n");
}

}  // namespace gnssguard
