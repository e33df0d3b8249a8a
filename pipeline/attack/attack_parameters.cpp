// The name table of the attack types and the numeric keys of each one's parameters.
#include "attack/attack_parameters.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "core/error.hpp"

namespace gnssguard {
namespace {

struct AttackTypeRow {
  AttackType type;
  std::string_view name;
};

// The one place an attack type gets its manifest name; rows are found by type, not by position.
constexpr AttackTypeRow kAttackTypes[] = {
    {AttackType::route, "route"},         {AttackType::turn_by_turn, "turn_by_turn"},
    {AttackType::overshoot, "overshoot"}, {AttackType::stop, "stop"},
    {AttackType::start, "start"},         {AttackType::wrong_turn, "wrong_turn"},
    {AttackType::jump, "jump"},           {AttackType::drift, "drift"},
    {AttackType::rotate, "rotate"},       {AttackType::replay, "replay"},
    {AttackType::freeze, "freeze"},
};
static_assert(std::size(kAttackTypes) == std::variant_size_v<AttackParameters>,
              "every attack type has one name and one parameter struct");

enum class ValueRange { finite, non_negative, positive };

template <typename Parameters>
struct NumberField {
  std::string_view key;
  double Parameters::*member;
  ValueRange range;
};

// Each type's numeric keys, in the order scenarios expand over lists (the order of the keys before
// the types had their own parameters, so expanded scenario names and order stay as they were).
template <typename Parameters>
struct Keys {
  static constexpr std::array<NumberField<Parameters>, 0> numbers{};
  static constexpr std::array<std::string_view, 0> choices{};
};
template <>
struct Keys<RouteParameters> {
  static constexpr std::array numbers = {NumberField<RouteParameters>{
      "route_spacing_m", &RouteParameters::route_spacing_m, ValueRange::non_negative}};
  static constexpr std::array<std::string_view, 3> choices = {"route", "route_mode", "anchor_route"};
};
template <>
struct Keys<TurnByTurnParameters> {
  static constexpr std::array numbers = {
      NumberField<TurnByTurnParameters>{"rate_degps", &TurnByTurnParameters::rate_degps, ValueRange::finite},
      NumberField<TurnByTurnParameters>{"max_angle_deg", &TurnByTurnParameters::max_angle_deg,
                                        ValueRange::non_negative}};
  static constexpr std::array<std::string_view, 0> choices{};
};
template <>
struct Keys<StopParameters> {
  static constexpr std::array numbers = {
      NumberField<StopParameters>{"decel_mps2", &StopParameters::decel_mps2, ValueRange::positive}};
  static constexpr std::array<std::string_view, 0> choices{};
};
template <>
struct Keys<StartParameters> {
  static constexpr std::array numbers = {
      NumberField<StartParameters>{"accel_mps2", &StartParameters::accel_mps2, ValueRange::non_negative},
      NumberField<StartParameters>{"speed_mps", &StartParameters::speed_mps, ValueRange::non_negative}};
  static constexpr std::array<std::string_view, 0> choices{};
};
template <>
struct Keys<WrongTurnParameters> {
  static constexpr std::array numbers = {
      NumberField<WrongTurnParameters>{"angle_deg", &WrongTurnParameters::angle_deg, ValueRange::finite},
      NumberField<WrongTurnParameters>{"turn_s", &WrongTurnParameters::turn_s, ValueRange::positive}};
  static constexpr std::array<std::string_view, 0> choices{};
};
template <>
struct Keys<JumpParameters> {
  static constexpr std::array numbers = {
      NumberField<JumpParameters>{"offset_m", &JumpParameters::offset_m, ValueRange::non_negative},
      NumberField<JumpParameters>{"bearing_deg", &JumpParameters::bearing_deg, ValueRange::finite}};
  static constexpr std::array<std::string_view, 0> choices{};
};
template <>
struct Keys<DriftParameters> {
  static constexpr std::array numbers = {
      NumberField<DriftParameters>{"bearing_deg", &DriftParameters::bearing_deg, ValueRange::finite},
      NumberField<DriftParameters>{"rate_mps", &DriftParameters::rate_mps, ValueRange::non_negative},
      NumberField<DriftParameters>{"accel_mps2", &DriftParameters::accel_mps2, ValueRange::non_negative}};
  static constexpr std::array<std::string_view, 1> choices = {"direction"};
};
template <>
struct Keys<RotateParameters> {
  static constexpr std::array numbers = {
      NumberField<RotateParameters>{"rate_degps", &RotateParameters::rate_degps, ValueRange::finite}};
  static constexpr std::array<std::string_view, 0> choices{};
};
template <>
struct Keys<ReplayParameters> {
  static constexpr std::array numbers = {
      NumberField<ReplayParameters>{"delay_s", &ReplayParameters::delay_s, ValueRange::non_negative}};
  static constexpr std::array<std::string_view, 0> choices{};
};

// Calls work(Parameters{}) for the parameter struct of `type`.
template <typename Work, std::size_t I = 0>
decltype(auto) with_parameters_of(AttackType type, Work&& work) {
  using Parameters = std::variant_alternative_t<I, AttackParameters>;
  if constexpr (I + 1 < std::variant_size_v<AttackParameters>) {
    if (Parameters::kType != type) return with_parameters_of<Work, I + 1>(type, std::forward<Work>(work));
  }
  return std::forward<Work>(work)(Parameters{});
}

const AttackTypeRow& row_of(AttackType type) {
  return *std::find_if(std::begin(kAttackTypes), std::end(kAttackTypes),
                       [&](const AttackTypeRow& row) { return row.type == type; });
}

}  // namespace

AttackType attack_type(const AttackParameters& parameters) {
  return std::visit([](const auto& p) { return std::decay_t<decltype(p)>::kType; }, parameters);
}

AttackParameters default_parameters(AttackType type) {
  return with_parameters_of(type, [](auto parameters) { return AttackParameters(parameters); });
}

AttackType parse_attack_type(const std::string& text, const std::string& key, const std::string& file) {
  for (const AttackTypeRow& row : kAttackTypes) {
    if (text == row.name) return row.type;
  }
  throw ConfigError(file, key,
                    fmt::format("unknown attack type '{}', expected one of {}", text,
                                fmt::join(attack_type_names(), ", ")));
}

std::string to_string(AttackType type) { return std::string(row_of(type).name); }

std::vector<std::string> attack_type_names() {
  std::vector<std::string> names;
  for (const AttackTypeRow& row : kAttackTypes) names.emplace_back(row.name);
  return names;
}

RouteMode parse_route_mode(const std::string& text, const std::string& key, const std::string& file) {
  if (text == "naive") return RouteMode::naive;
  if (text == "true_speed") return RouteMode::true_speed;
  throw ConfigError(file, key, fmt::format("unknown route mode '{}', expected naive or true_speed", text));
}

DriftDirection parse_drift_direction(const std::string& text, const std::string& key,
                                     const std::string& file) {
  if (text == "along") return DriftDirection::along;
  if (text == "across") return DriftDirection::across;
  if (text == "bearing") return DriftDirection::bearing;
  throw ConfigError(file, key,
                    fmt::format("unknown drift direction '{}', expected along, across or bearing", text));
}

std::vector<std::string_view> attack_number_keys(AttackType type) {
  return with_parameters_of(type, [](auto parameters) {
    std::vector<std::string_view> keys;
    for (const auto& field : Keys<decltype(parameters)>::numbers) keys.push_back(field.key);
    return keys;
  });
}

std::vector<std::string_view> attack_choice_keys(AttackType type) {
  return with_parameters_of(type, [](auto parameters) {
    const auto& choices = Keys<decltype(parameters)>::choices;
    return std::vector<std::string_view>(choices.begin(), choices.end());
  });
}

std::vector<std::string_view> all_attack_keys() {
  std::vector<std::string_view> keys;
  for (const AttackTypeRow& row : kAttackTypes) {
    for (std::string_view key : attack_number_keys(row.type)) keys.push_back(key);
    for (std::string_view key : attack_choice_keys(row.type)) keys.push_back(key);
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

bool set_attack_number(AttackParameters& parameters, std::string_view key, double value) {
  return std::visit(
      [&](auto& p) {
        for (const auto& field : Keys<std::decay_t<decltype(p)>>::numbers) {
          if (field.key == key) {
            p.*field.member = value;
            return true;
          }
        }
        return false;
      },
      parameters);
}

std::optional<ParameterProblem> check_attack_parameters(const AttackParameters& parameters) {
  return std::visit(
      [](const auto& p) -> std::optional<ParameterProblem> {
        for (const auto& field : Keys<std::decay_t<decltype(p)>>::numbers) {
          const double value = p.*field.member;
          if (field.range == ValueRange::finite) {
            if (!std::isfinite(value)) {
              return ParameterProblem{std::string(field.key),
                                      fmt::format("expected a finite value, got {}", value)};
            }
            continue;
          }
          const bool positive = field.range == ValueRange::positive;
          if (!std::isfinite(value) || value < 0 || (positive && value == 0)) {
            const char* relation = positive ? ">" : ">=";
            return ParameterProblem{std::string(field.key),
                                    fmt::format("expected a finite value {} 0, got {}", relation, value)};
          }
        }
        return std::nullopt;
      },
      parameters);
}

}  // namespace gnssguard
