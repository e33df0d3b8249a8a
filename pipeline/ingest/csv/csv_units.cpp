// Unit factors (exact where the unit is defined exactly: 1 mph = 0.44704 m/s, 1 g = 9.80665 m/s^2).
#include "ingest/csv/csv_units.hpp"

#include <cctype>
#include <numbers>
#include <utility>

namespace gnssguard {
namespace {

constexpr double kStandardGravityMps2 = 9.80665;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

const std::vector<std::pair<std::string, double>>& factors(Quantity quantity) {
  static const std::vector<std::pair<std::string, double>> kSpeed = {
      {"m/s", 1.0}, {"mph", 0.44704}, {"km/h", 1.0 / 3.6}};
  static const std::vector<std::pair<std::string, double>> kAngle = {{"deg", 1.0}, {"rad", kDegPerRad}};
  static const std::vector<std::pair<std::string, double>> kAcceleration = {{"m/s^2", 1.0},
                                                                            {"g", kStandardGravityMps2}};
  static const std::vector<std::pair<std::string, double>> kAngularRate = {{"rad/s", 1.0},
                                                                           {"deg/s", 1.0 / kDegPerRad}};
  static const std::vector<std::pair<std::string, double>> kLength = {{"m", 1.0}, {"ft", 0.3048}};
  static const std::vector<std::pair<std::string, double>> kRatio = {{"1", 1.0}, {"g", 1.0}};
  switch (quantity) {
    case Quantity::speed:
      return kSpeed;
    case Quantity::angle:
      return kAngle;
    case Quantity::acceleration:
      return kAcceleration;
    case Quantity::angular_rate:
      return kAngularRate;
    case Quantity::length:
      return kLength;
    case Quantity::ratio:
      return kRatio;
  }
  return kRatio;
}

}  // namespace

const std::vector<std::string>& unit_names(Quantity quantity) {
  static const auto names_of = [](Quantity q) {
    std::vector<std::string> names;
    for (const auto& [name, factor] : factors(q)) names.push_back(name);
    return names;
  };
  static const std::vector<std::vector<std::string>> kNames = {
      names_of(Quantity::speed),        names_of(Quantity::angle),  names_of(Quantity::acceleration),
      names_of(Quantity::angular_rate), names_of(Quantity::length), names_of(Quantity::ratio)};
  return kNames[static_cast<std::size_t>(quantity)];
}

std::string stored_unit(Quantity quantity) { return factors(quantity).front().first; }

std::optional<double> unit_factor(Quantity quantity, std::string_view unit) {
  for (const auto& [name, factor] : factors(quantity))
    if (name == unit) return factor;
  return std::nullopt;
}

std::string unit_in_header(std::string_view header) {
  while (!header.empty() && header.back() == ' ') header.remove_suffix(1);
  if (header.empty() || header.back() != ')') return "";
  const std::size_t open = header.rfind('(');
  if (open == std::string_view::npos) return "";
  std::string unit;
  for (char c : header.substr(open + 1, header.size() - open - 2))
    unit += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  static const std::vector<std::pair<std::string, std::string>> kSpellings = {
      {"degrees", "deg"},       {"degree", "deg"}, {"\xC2\xB0", "deg"}, {"radians", "rad"}, {"m/s2", "m/s^2"},
      {"m/s\xC2\xB2", "m/s^2"}, {"kph", "km/h"},   {"kmh", "km/h"},     {"wgs84", "deg"}};
  for (const auto& [written, name] : kSpellings)
    if (unit == written) return name;
  return unit;
}

}  // namespace gnssguard
