// How a CSV time column is written, and turning one cell into seconds (POSIX seconds, UTC, for
// the wall-clock formats).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gnssguard {

enum class TimeFormat {
  seconds,       ///< a number of seconds (any epoch: boot, start of log, POSIX)
  milliseconds,  ///< a number of milliseconds
  iso8601,       ///< 2018-04-08T10:31:37.005Z, 2018-04-08T05:31:37.005-05:00 (no zone: UTC)
  wall_clock,    ///< 2018-04-08 10:31:37.005628, UTC
};

/// The manifest names, in TimeFormat order: "seconds", "milliseconds", "iso8601", "wall_clock".
const std::vector<std::string>& time_format_names();

/// Seconds since 1970-01-01 UTC of a wall-clock or ISO-8601 cell; nullopt when the cell is not one.
/// Fractions of a second to any number of digits; the calendar is checked (no 31 April).
std::optional<double> parse_utc_seconds(std::string_view cell, TimeFormat format);

}  // namespace gnssguard
