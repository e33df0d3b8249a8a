// Parsing wall-clock and ISO-8601 times into POSIX seconds without the C library's time zone.
#include "ingest/csv/csv_time.hpp"

#include <cctype>

namespace gnssguard {
namespace {

/// Reads exactly `digits` decimal digits at `at`.
std::optional<int> digits_at(std::string_view text, std::size_t& at, int digits) {
  int value = 0;
  for (int i = 0; i < digits; ++i, ++at) {
    if (at >= text.size() || !std::isdigit(static_cast<unsigned char>(text[at]))) return std::nullopt;
    value = value * 10 + (text[at] - '0');
  }
  return value;
}

bool take(std::string_view text, std::size_t& at, char c) {
  if (at < text.size() && text[at] == c) {
    ++at;
    return true;
  }
  return false;
}

/// Days from 1970-01-01 to year-month-day (proleptic Gregorian; H. Hinnant's days_from_civil).
long long days_from_civil(long long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long long>(doe) - 719468;
}

int days_in_month(int year, int month) {
  static const int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  return month == 2 && leap ? 29 : kDays[month - 1];
}

}  // namespace

const std::vector<std::string>& time_format_names() {
  static const std::vector<std::string> kNames = {"seconds", "milliseconds", "iso8601", "wall_clock"};
  return kNames;
}

std::optional<double> parse_utc_seconds(std::string_view cell, TimeFormat format) {
  while (!cell.empty() && cell.front() == ' ') cell.remove_prefix(1);
  while (!cell.empty() && cell.back() == ' ') cell.remove_suffix(1);
  std::size_t at = 0;
  const auto year = digits_at(cell, at, 4);
  if (!year || !take(cell, at, '-')) return std::nullopt;
  const auto month = digits_at(cell, at, 2);
  if (!month || !take(cell, at, '-')) return std::nullopt;
  const auto day = digits_at(cell, at, 2);
  const char separator = format == TimeFormat::iso8601 ? 'T' : ' ';
  if (!day || !take(cell, at, separator)) return std::nullopt;
  const auto hour = digits_at(cell, at, 2);
  if (!hour || !take(cell, at, ':')) return std::nullopt;
  const auto minute = digits_at(cell, at, 2);
  if (!minute || !take(cell, at, ':')) return std::nullopt;
  const auto second = digits_at(cell, at, 2);
  if (!second) return std::nullopt;
  if (*month < 1 || *month > 12 || *day < 1 || *day > days_in_month(*year, *month) || *hour > 23 ||
      *minute > 59 || *second > 60)
    return std::nullopt;
  // The fraction as digits over a power of ten, so .090666 is the double nearest 0.090666.
  double fraction = 0.0;
  if (take(cell, at, '.')) {
    long long numerator = 0;
    double denominator = 1.0;
    const std::size_t first = at;
    while (at < cell.size() && std::isdigit(static_cast<unsigned char>(cell[at]))) {
      if (at - first < 15) {
        numerator = numerator * 10 + (cell[at] - '0');
        denominator *= 10.0;
      }
      ++at;
    }
    if (at == first) return std::nullopt;
    fraction = static_cast<double>(numerator) / denominator;
  }
  long long zone_s = 0;
  if (format == TimeFormat::iso8601 && at < cell.size()) {
    if (take(cell, at, 'Z')) {
    } else if (cell[at] == '+' || cell[at] == '-') {
      const int sign = cell[at] == '-' ? -1 : 1;
      ++at;
      const auto zone_hour = digits_at(cell, at, 2);
      take(cell, at, ':');
      const auto zone_minute = digits_at(cell, at, 2);
      if (!zone_hour || !zone_minute || *zone_hour > 23 || *zone_minute > 59) return std::nullopt;
      zone_s = sign * (*zone_hour * 3600LL + *zone_minute * 60LL);
    }
  }
  if (at != cell.size()) return std::nullopt;
  const long long whole_s =
      days_from_civil(*year, static_cast<unsigned>(*month), static_cast<unsigned>(*day)) * 86400LL +
      *hour * 3600LL + *minute * 60LL + *second - zone_s;
  return static_cast<double>(whole_s) + fraction;
}

}  // namespace gnssguard
