// The attack types and each one's own parameters: one struct per type, holding only the keys that
// type takes, so a key of another type on a scenario is an error instead of being ignored.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace gnssguard {

enum class AttackType {
  route,         ///< fake position follows a route polyline (route_mode: naive or true_speed)
  turn_by_turn,  ///< fake heading bent away from the true one at rate_degps, up to max_angle_deg
  overshoot,     ///< fake keeps the pre-onset heading at the true speed while the car turns
  stop,          ///< fake decelerates at decel_mps2 to standstill and stays there
  start,         ///< fake drives off from the onset position at accel_mps2 up to speed_mps
  wrong_turn,    ///< fake turns by angle_deg (sign = direction, + clockwise) over turn_s
  jump,          ///< sudden offset_m towards bearing_deg, kept afterwards
  drift,         ///< offset growing as rate_mps * tau + accel_mps2 * tau^2 / 2 in `direction`
  rotate,        ///< every step keeps its true length, turned by an angle rate_degps * tau
  replay,        ///< the true track delayed by delay_s: fake(t) = clean(t - delay_s)
  freeze,        ///< position held at the onset fix, reported speed 0
};

enum class RouteMode {
  naive,       ///< one route vertex per fix (the paper's spoofer), then held at the last vertex
  true_speed,  ///< moves along the route by the true (clean) step per fix, then held at its end
};

enum class DriftDirection { along, across, bearing };

// Defaults are typical values. Each struct names its type (kType), which ties it to its row of the
// name table in attack_parameters.cpp; the variant's order does not matter.
struct RouteParameters {
  static constexpr AttackType kType = AttackType::route;
  RouteMode route_mode = RouteMode::naive;
  double route_spacing_m = 0.0;  ///< naive: resample the route to this vertex spacing first (0: as given)
};
struct TurnByTurnParameters {
  static constexpr AttackType kType = AttackType::turn_by_turn;
  double rate_degps = 5.0;      ///< growth rate of the heading offset
  double max_angle_deg = 30.0;  ///< the heading offset stops growing at this size
};
struct OvershootParameters {
  static constexpr AttackType kType = AttackType::overshoot;
};
struct StopParameters {
  static constexpr AttackType kType = AttackType::stop;
  double decel_mps2 = 3.0;  ///< deceleration of the fake
};
struct StartParameters {
  static constexpr AttackType kType = AttackType::start;
  double accel_mps2 = 0.0;  ///< acceleration of the fake (0: at speed_mps at once)
  double speed_mps = 10.0;  ///< top speed of the fake
};
struct WrongTurnParameters {
  static constexpr AttackType kType = AttackType::wrong_turn;
  double angle_deg = 90.0;  ///< total turn, + = clockwise (right), - = left
  double turn_s = 3.0;      ///< time over which the turn is made
};
struct JumpParameters {
  static constexpr AttackType kType = AttackType::jump;
  double offset_m = 10.0;
  double bearing_deg = 90.0;  ///< clockwise from north
};
struct DriftParameters {
  static constexpr AttackType kType = AttackType::drift;
  double bearing_deg = 90.0;  ///< with direction = bearing: clockwise from north
  double rate_mps = 0.5;      ///< offset growth rate
  double accel_mps2 = 0.0;    ///< offset acceleration
  /// along/right of the clean course over ground (bearing_deg of align.h5), or bearing_deg
  DriftDirection direction = DriftDirection::across;
};
struct RotateParameters {
  static constexpr AttackType kType = AttackType::rotate;
  double rate_degps = 5.0;  ///< growth rate of the heading offset
};
struct ReplayParameters {
  static constexpr AttackType kType = AttackType::replay;
  double delay_s = 2.0;
};
struct FreezeParameters {
  static constexpr AttackType kType = AttackType::freeze;
};

using AttackParameters = std::variant<RouteParameters, TurnByTurnParameters, OvershootParameters,
                                      StopParameters, StartParameters, WrongTurnParameters, JumpParameters,
                                      DriftParameters, RotateParameters, ReplayParameters, FreezeParameters>;

AttackType attack_type(const AttackParameters& parameters);
/// The parameters of `type` with their defaults.
AttackParameters default_parameters(AttackType type);

/// Parses the manifest spelling of each enum ("turn_by_turn", "true_speed", "across" ...).
/// Throw ConfigError naming `file` and `key` with the accepted values.
AttackType parse_attack_type(const std::string& text, const std::string& key, const std::string& file);
RouteMode parse_route_mode(const std::string& text, const std::string& key, const std::string& file);
DriftDirection parse_drift_direction(const std::string& text, const std::string& key,
                                     const std::string& file);
std::string to_string(AttackType type);
/// Every attack type's manifest name, in the name table's order, e.g. for a list of allowed values.
std::vector<std::string> attack_type_names();

/// The numeric keys of `type`'s parameters, in the order scenarios expand over them.
std::vector<std::string_view> attack_number_keys(AttackType type);
/// The keys of `type` that are not numbers (route_mode, direction; route and anchor_route for route).
std::vector<std::string_view> attack_choice_keys(AttackType type);
/// Every type-specific key of any attack type, once each.
std::vector<std::string_view> all_attack_keys();

/// Sets the numeric key `key` of `parameters`. Returns false when its type has no such key.
bool set_attack_number(AttackParameters& parameters, std::string_view key, double value);

/// A parameter out of its range: the key and what is wrong.
struct ParameterProblem {
  std::string key;
  std::string reason;
};
/// The first numeric parameter that is not finite or breaks its sign rule, if any.
std::optional<ParameterProblem> check_attack_parameters(const AttackParameters& parameters);

}  // namespace gnssguard
