// GNSS spoofing scenarios: what a spoofer makes the receiver report, injected into a clean aligned
// segment. The `route` attack is the paper's (Dasgupta et al., TRB 2021: a fake exit drawn in
// Google Maps, one polyline vertex per fix); the others follow the attack taxonomy of the
// authors' follow-up work on transformer-based detection (turn-by-turn, overshoot, stop, wrong
// turn) and the generic spoofing profiles of the literature (jump, drift, rotate, replay, freeze).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "attack/attack_parameters.hpp"
#include "geo/lat_lon.hpp"
#include "schema/aligned_segment.hpp"

namespace gnssguard {

/// One attack on one segment: what every type has, and the parameters of its own type.
struct ScenarioSpec {
  std::string name;
  std::size_t segment = 0;  ///< index of the segment in align.h5 (the caller picks the segment)
  double onset_s = 10.0;    ///< attack starts at the first fix with t_boot_s >= t_boot_s[0] + onset_s
  double duration_s = 0.0;  ///< <= 0: to the end of the segment; afterwards the receiver is clean again
  double noise_m = 0.0;     ///< std of white noise on each fake fix (east and north), m
  std::uint64_t seed = 1;   ///< seeds the fake-fix noise
  AttackParameters parameters = JumpParameters{};

  AttackType type() const { return attack_type(parameters); }

  /// Throws ConfigError for a negative or non-finite parameter, naming `file` and key_name(key)
  /// (the manifest key; "<name>.<key>" when no key_name is given).
  void validate(const std::string& file = "",
                const std::function<std::string(std::string_view key)>& key_name = {}) const;
};

/// The manifest file and keys of one scenario, for errors about values that do not fit the data.
struct ScenarioKeys {
  std::string manifest;
  std::string onset_s = "onset_s";  ///< e.g. "attack-inject.scenario[0].onset_s (line 12)"
  std::string onset = "onset";
  std::string segment = "segment";
  std::string route = "route";
  std::string onsets = "onsets";
};

struct SpoofedTrack {
  Eigen::VectorXd lat_deg;
  Eigen::VectorXd lon_deg;
  Eigen::VectorXd speed_mps;           ///< the speed the spoofed receiver reports
  std::vector<std::uint8_t> attacked;  ///< 1 while the attack is active at this fix
  Eigen::Index onset_fix = 0;          ///< first attacked fix
};

/// Injects `spec` into `clean`. Before the onset (and after the attack ends) spoofed == clean.
/// `route` is needed only for AttackType::route (DataError when missing or shorter than 2 points).
/// The reported speed of an attacked fix is the spoofer's own step length / dt (the next step),
/// so a consistent spoofer never contradicts itself. Throws DataError when the onset is past the
/// last fix or the segment has fewer than 2 fixes.
SpoofedTrack inject_attack(const AlignedSegment& clean, const ScenarioSpec& spec,
                           const std::vector<LatLonDeg>* route);

/// Checks, before any injection, that `spec` fits `clean` as configured: the onset is not past the
/// last fix, and a route (naive: one vertex per fix; true_speed: its length at the true speed) is not
/// longer than what is left of the drive after the onset (it would be cut short, never reaching
/// its end). Throws ConfigError naming `keys`. A segment of fewer than 2 fixes is left to
/// inject_attack's DataError.
void check_scenario_fits_segment(const AlignedSegment& clean, std::size_t segment_index,
                                 const ScenarioSpec& spec, const std::vector<LatLonDeg>* route,
                                 const ScenarioKeys& keys);

/// Resamples a polyline at equal arc-length spacing (along great circles), keeping both ends.
std::vector<LatLonDeg> resample_route(const std::vector<LatLonDeg>& route, double spacing_m);

/// The point at arc length `distance_m` along the polyline, clamped to its ends.
LatLonDeg point_along_route(const std::vector<LatLonDeg>& route, double distance_m);

/// A route's first vertex lies on a drive when a fix is within this distance of it: where a
/// "route_start" onset or an external trace without onset_s begins.
inline constexpr double kRouteStartToleranceM = 30.0;

struct NearestFix {
  Eigen::Index index = -1;  ///< -1 for a segment without fixes
  double distance_m = INFINITY;
};

/// The fix of `segment` nearest `point` (Haversine distance; the first of equally near fixes).
NearestFix nearest_fix(const AlignedSegment& segment, const LatLonDeg& point);

}  // namespace gnssguard
