// Injection of spoofing scenarios into clean aligned segments. Every fake track is built on the
// sphere the detectors measure with (Haversine distance, initial bearing, destination point), so a
// spoofer that "keeps the true step length" keeps it exactly in the detector's metric.
#include "attack/scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <variant>

#include "core/error.hpp"
#include "core/random_numbers.hpp"
#include "geo/haversine.hpp"

namespace gnssguard {
namespace {

constexpr std::uint64_t kFakeFixNoiseStream = 1;  // mix_seed stream id of the fake-fix noise

struct Window {
  Eigen::Index onset = 0;
  Eigen::Index end = 0;  // one past the last attacked fix
};

Window attack_window(const AlignedSegment& clean, const ScenarioSpec& spec) {
  const Eigen::Index n = clean.fix_count();
  if (n < 2) throw DataError(clean.source, "t_boot_s", fmt::format("expected at least 2 fixes, got {}", n));
  const double onset_time_s = clean.t_boot_s[0] + spec.onset_s;
  Window window{n, n};
  for (Eigen::Index i = 0; i < n; ++i) {
    if (clean.t_boot_s[i] >= onset_time_s) {
      window.onset = i;
      break;
    }
  }
  if (window.onset == n) {
    throw DataError(clean.source, spec.name,
                    fmt::format("onset {} s is past the last fix at {} s", spec.onset_s,
                                clean.t_boot_s[n - 1] - clean.t_boot_s[0]));
  }
  if (spec.duration_s > 0) {
    const double end_time_s = clean.t_boot_s[window.onset] + spec.duration_s;
    for (Eigen::Index i = window.onset; i < n; ++i) {
      if (clean.t_boot_s[i] >= end_time_s) {
        window.end = i;
        break;
      }
    }
  }
  return window;
}

// Course of the clean step i -> i+1 (the last fix reuses the step before it).
double clean_course_deg(const AlignedSegment& clean, Eigen::Index i) {
  const Eigen::Index j = std::min(i, clean.fix_count() - 2);
  return initial_bearing_deg(clean.lat_deg[j], clean.lon_deg[j], clean.lat_deg[j + 1], clean.lon_deg[j + 1]);
}

double clean_step_m(const AlignedSegment& clean, Eigen::Index i) {
  return haversine_distance_m(clean.lat_deg[i], clean.lon_deg[i], clean.lat_deg[i + 1], clean.lon_deg[i + 1]);
}

// Heading the car had just before the onset: the course into the onset fix.
double pre_onset_course_deg(const AlignedSegment& clean, Eigen::Index onset) {
  return onset > 0 ? clean_course_deg(clean, onset - 1) : clean_course_deg(clean, onset);
}

using Track = std::vector<LatLonDeg>;

Track clean_points(const AlignedSegment& clean) {
  Track track(clean.fix_count());
  for (Eigen::Index i = 0; i < clean.fix_count(); ++i) track[i] = {clean.lat_deg[i], clean.lon_deg[i]};
  return track;
}

// Dead-reckons the fake from the onset fix: step i has length step_m(i) and bearing bearing_deg(i).
template <typename StepFn, typename BearingFn>
void integrate_steps(const AlignedSegment& clean, Eigen::Index onset, Track& fake, StepFn step_m,
                     BearingFn bearing_deg) {
  for (Eigen::Index i = onset; i + 1 < clean.fix_count(); ++i) {
    fake[i + 1] = destination_point(fake[i].lat_deg, fake[i].lon_deg, bearing_deg(i), step_m(i));
  }
}

// Dead-reckons the fake at the true step lengths, its heading the true course plus
// offset_deg(tau), tau seconds after onset.
template <typename OffsetFn>
void bent_heading(const AlignedSegment& clean, Eigen::Index onset, Track& fake, OffsetFn offset_deg) {
  const double t0 = clean.t_boot_s[onset];
  integrate_steps(
      clean, onset, fake, [&](Eigen::Index i) { return clean_step_m(clean, i); },
      [&](Eigen::Index i) { return clean_course_deg(clean, i) + offset_deg(clean.t_boot_s[i] - t0); });
}

// Fake speed profile for stop/start: a linear ramp clamped at 0 (stop) or at the top speed (start),
// with its distance in closed form so a stopped fake stands exactly still.
template <typename DistanceFn, typename BearingFn>
void speed_ramp(const AlignedSegment& clean, Eigen::Index onset, Track& fake, DistanceFn distance,
                BearingFn bearing_deg) {
  const double t0 = clean.t_boot_s[onset];
  integrate_steps(
      clean, onset, fake,
      [&](Eigen::Index i) { return distance(clean.t_boot_s[i + 1] - t0) - distance(clean.t_boot_s[i] - t0); },
      bearing_deg);
}

// The fake is the clean fix moved by offset_m(tau) towards bearing_deg(i), tau seconds after onset.
template <typename OffsetFn, typename BearingFn>
void offset_attack(const AlignedSegment& clean, Eigen::Index onset, Track& fake, OffsetFn offset_m,
                   BearingFn bearing_deg) {
  const double t0 = clean.t_boot_s[onset];
  for (Eigen::Index i = onset; i < clean.fix_count(); ++i) {
    const double tau_s = clean.t_boot_s[i] - t0;
    fake[i] = destination_point(clean.lat_deg[i], clean.lon_deg[i], bearing_deg(i), offset_m(tau_s));
  }
}

// One fake track per attack type, written into `fake` from the onset fix on.
struct FakeTrackBuilder {
  const AlignedSegment& clean;
  const ScenarioSpec& spec;
  Eigen::Index onset;
  const std::vector<LatLonDeg>* route;
  Track& fake;

  void operator()(const RouteParameters& p) const;
  void operator()(const TurnByTurnParameters& p) const {
    bent_heading(clean, onset, fake, [&](double tau_s) {
      return std::copysign(std::min(std::abs(p.rate_degps) * tau_s, p.max_angle_deg), p.rate_degps);
    });
  }
  void operator()(const OvershootParameters&) const {
    const double held_course_deg = pre_onset_course_deg(clean, onset);
    integrate_steps(
        clean, onset, fake, [&](Eigen::Index i) { return clean_step_m(clean, i); },
        [&](Eigen::Index) { return held_course_deg; });
  }
  void operator()(const StopParameters& p) const {
    const double v0 = clean.gnss_speed_mps[onset];
    speed_ramp(
        clean, onset, fake,
        [&](double tau_s) {
          const double moving_s = std::min(tau_s, v0 / p.decel_mps2);
          return v0 * moving_s - 0.5 * p.decel_mps2 * moving_s * moving_s;
        },
        [&](Eigen::Index i) { return clean_course_deg(clean, i); });
  }
  void operator()(const StartParameters& p) const {
    const double held_course_deg = pre_onset_course_deg(clean, onset);
    speed_ramp(
        clean, onset, fake,
        [&](double tau_s) {
          const double ramp_s = p.accel_mps2 > 0 ? std::min(tau_s, p.speed_mps / p.accel_mps2) : 0.0;
          return 0.5 * p.accel_mps2 * ramp_s * ramp_s + p.speed_mps * (tau_s - ramp_s);
        },
        [&](Eigen::Index) { return held_course_deg; });
  }
  void operator()(const WrongTurnParameters& p) const {
    bent_heading(clean, onset, fake,
                 [&](double tau_s) { return p.angle_deg * std::min(tau_s / p.turn_s, 1.0); });
  }
  void operator()(const JumpParameters& p) const {
    offset_attack(
        clean, onset, fake, [&](double) { return p.offset_m; }, [&](Eigen::Index) { return p.bearing_deg; });
  }
  void operator()(const DriftParameters& p) const {
    offset_attack(
        clean, onset, fake,
        [&](double tau_s) { return p.rate_mps * tau_s + 0.5 * p.accel_mps2 * tau_s * tau_s; },
        // The receiver's own course over ground: smooth, unlike the bearing between two noisy fixes.
        [&](Eigen::Index i) {
          if (p.direction == DriftDirection::along) return clean.bearing_deg[i];
          if (p.direction == DriftDirection::across) return clean.bearing_deg[i] + 90.0;
          return p.bearing_deg;
        });
  }
  void operator()(const RotateParameters& p) const {
    bent_heading(clean, onset, fake, [&](double tau_s) { return p.rate_degps * tau_s; });
  }
  void operator()(const ReplayParameters& p) const;
  void operator()(const FreezeParameters&) const {
    const LatLonDeg held = fake[onset];
    std::fill(fake.begin() + onset, fake.end(), held);
  }
};

void FakeTrackBuilder::operator()(const ReplayParameters& p) const {
  const Eigen::Index n = clean.fix_count();
  Eigen::Index k = 0;  // clean.t_boot_s[k] <= t < clean.t_boot_s[k + 1], advanced monotonically
  for (Eigen::Index i = onset; i < n; ++i) {
    const double t = clean.t_boot_s[i] - p.delay_s;
    if (t <= clean.t_boot_s[0]) {
      fake[i] = {clean.lat_deg[0], clean.lon_deg[0]};
      continue;
    }
    while (k + 2 < n && clean.t_boot_s[k + 1] <= t) ++k;
    const double w =
        std::clamp((t - clean.t_boot_s[k]) / (clean.t_boot_s[k + 1] - clean.t_boot_s[k]), 0.0, 1.0);
    fake[i] = {clean.lat_deg[k] + w * (clean.lat_deg[k + 1] - clean.lat_deg[k]),
               clean.lon_deg[k] + w * (clean.lon_deg[k + 1] - clean.lon_deg[k])};
  }
}

void FakeTrackBuilder::operator()(const RouteParameters& p) const {
  if (route == nullptr || route->size() < 2) {
    throw DataError(clean.source, spec.name, "route attack needs a route of at least 2 points");
  }
  const Eigen::Index n = clean.fix_count();
  if (p.route_mode == RouteMode::naive) {
    const Track vertices = p.route_spacing_m > 0 ? resample_route(*route, p.route_spacing_m) : *route;
    for (Eigen::Index i = onset; i < n; ++i) {
      fake[i] = vertices[std::min<std::size_t>(static_cast<std::size_t>(i - onset), vertices.size() - 1)];
    }
    return;
  }
  // A careful spoofer tracks the car and moves at the speed its true track has: each step is the
  // clean step from fix i to i+1 (its speed x dt). Not raw CAN x dt, which reads ~1 % low, so the
  // fake would fall 2-3 cm per step behind and hand the detectors a signal no real spoofer gives;
  // nor CAN x a fitted scale, which is the detector's own model (fitted on training drives), not
  // something the spoofer knows, and keeps CAN's noise and latency.
  double along_m = 0.0;
  for (Eigen::Index i = onset; i < n; ++i) {
    fake[i] = point_along_route(*route, along_m);
    if (i + 1 < n) along_m += clean_step_m(clean, i);
  }
}

// White east/north noise on the attacked fixes: Box-Muller in polar form (a Rayleigh radius in a
// uniform direction), drawn from the scenario seed's own stream.
void add_noise(const ScenarioSpec& spec, const Window& window, Track& fake) {
  if (spec.noise_m <= 0) return;
  RandomStream stream(spec.seed, kFakeFixNoiseStream);
  for (Eigen::Index i = window.onset; i < window.end; ++i) {
    const double radius = spec.noise_m * std::sqrt(-2.0 * std::log(1.0 - stream.uniform()));  // (0, 1]
    const double angle_deg = 360.0 * stream.uniform();
    fake[i] = destination_point(fake[i].lat_deg, fake[i].lon_deg, angle_deg, radius);
  }
}

}  // namespace

void ScenarioSpec::validate(const std::string& file,
                            const std::function<std::string(std::string_view)>& key_name) const {
  auto check = [&](const char* key, double value, bool positive) {
    if (!std::isfinite(value) || value < 0 || (positive && value == 0)) {
      throw ConfigError(file, key_name ? key_name(key) : fmt::format("{}.{}", name, key),
                        fmt::format("expected a finite value {} 0, got {}", positive ? ">" : ">=", value));
    }
  };
  check("onset_s", onset_s, false);
  check("noise_m", noise_m, false);
  if (!std::isfinite(duration_s)) check("duration_s", duration_s, false);
  if (const std::optional<ParameterProblem> problem = check_attack_parameters(parameters)) {
    throw ConfigError(file, key_name ? key_name(problem->key) : fmt::format("{}.{}", name, problem->key),
                      problem->reason);
  }
}

namespace {

double route_length_m(const std::vector<LatLonDeg>& route) {
  double length_m = 0.0;
  for (std::size_t k = 0; k + 1 < route.size(); ++k) {
    length_m +=
        haversine_distance_m(route[k].lat_deg, route[k].lon_deg, route[k + 1].lat_deg, route[k + 1].lon_deg);
  }
  return length_m;
}

// A route needs the drive to go on until its last vertex is reached (naive: one vertex per fix;
// true_speed: the distance the true track covers, as route_attack integrates it).
void check_route_fits(const AlignedSegment& clean, std::size_t segment_index, const ScenarioSpec& spec,
                      const std::vector<LatLonDeg>& route, Eigen::Index onset, const ScenarioKeys& keys) {
  const Eigen::Index n = clean.fix_count();
  const RouteParameters& p = std::get<RouteParameters>(spec.parameters);
  if (p.route_mode == RouteMode::naive) {
    const std::size_t vertices =
        p.route_spacing_m > 0 ? resample_route(route, p.route_spacing_m).size() : route.size();
    const auto fixes_left = static_cast<std::size_t>(n - onset);
    if (vertices > fixes_left) {
      throw ConfigError(
          keys.manifest, keys.route,
          fmt::format(
              "the route has {} vertices (one per fix) but segment {} has only {} fixes from the onset on",
              vertices, segment_index, fixes_left));
    }
    return;
  }
  double driven_m = 0.0;
  for (Eigen::Index i = onset; i + 1 < n; ++i) driven_m += clean_step_m(clean, i);
  const double length_m = route_length_m(route);
  if (length_m > driven_m) {
    throw ConfigError(
        keys.manifest, keys.route,
        fmt::format(
            "the route is {:.0f} m long but the car drives only {:.0f} m in segment {} after the onset",
            length_m, driven_m, segment_index));
  }
}

}  // namespace

void check_scenario_fits_segment(const AlignedSegment& clean, std::size_t segment_index,
                                 const ScenarioSpec& spec, const std::vector<LatLonDeg>* route,
                                 const ScenarioKeys& keys) {
  const Eigen::Index n = clean.fix_count();
  if (n < 2) return;
  const double last_fix_s = clean.t_boot_s[n - 1] - clean.t_boot_s[0];
  // The same comparison attack_window makes, so the two never disagree.
  if (!(clean.t_boot_s[n - 1] >= clean.t_boot_s[0] + spec.onset_s)) {
    throw ConfigError(keys.manifest, keys.onset_s,
                      fmt::format("onset {} s is past the last fix of segment {} at {:.1f} s", spec.onset_s,
                                  segment_index, last_fix_s));
  }
  if (spec.type() == AttackType::route && route != nullptr && route->size() >= 2) {
    check_route_fits(clean, segment_index, spec, *route, attack_window(clean, spec).onset, keys);
  }
}

std::vector<LatLonDeg> resample_route(const std::vector<LatLonDeg>& route, double spacing_m) {
  if (route.size() < 2 || !(spacing_m > 0)) return route;
  const double length_m = route_length_m(route);
  std::vector<LatLonDeg> resampled;
  const auto count = static_cast<std::size_t>(std::floor(length_m / spacing_m));
  for (std::size_t k = 0; k <= count; ++k)
    resampled.push_back(point_along_route(route, static_cast<double>(k) * spacing_m));
  if (length_m - static_cast<double>(count) * spacing_m > 1e-9) resampled.push_back(route.back());
  return resampled;
}

LatLonDeg point_along_route(const std::vector<LatLonDeg>& route, double distance_m) {
  double remaining_m = std::max(distance_m, 0.0);
  for (std::size_t k = 0; k + 1 < route.size(); ++k) {
    const LatLonDeg& a = route[k];
    const LatLonDeg& b = route[k + 1];
    const double segment_m = haversine_distance_m(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg);
    if (remaining_m <= segment_m) {
      return destination_point(a.lat_deg, a.lon_deg,
                               initial_bearing_deg(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg), remaining_m);
    }
    remaining_m -= segment_m;
  }
  return route.back();
}

SpoofedTrack inject_attack(const AlignedSegment& clean, const ScenarioSpec& spec,
                           const std::vector<LatLonDeg>* route) {
  spec.validate();
  const Window window = attack_window(clean, spec);
  const Eigen::Index n = clean.fix_count();
  Track fake = clean_points(clean);
  std::visit(FakeTrackBuilder{clean, spec, window.onset, route, fake}, spec.parameters);
  add_noise(spec, window, fake);

  SpoofedTrack spoofed{clean.lat_deg, clean.lon_deg, clean.gnss_speed_mps, std::vector<std::uint8_t>(n, 0),
                       window.onset};
  for (Eigen::Index i = window.onset; i < window.end; ++i) {
    spoofed.attacked[i] = 1;
    spoofed.lat_deg[i] = fake[i].lat_deg;
    spoofed.lon_deg[i] = fake[i].lon_deg;
    const bool has_next = i + 1 < n && clean.dt_s[i] > 0;
    spoofed.speed_mps[i] = has_next ? haversine_distance_m(fake[i].lat_deg, fake[i].lon_deg,
                                                           fake[i + 1].lat_deg, fake[i + 1].lon_deg) /
                                          clean.dt_s[i]
                                    : (i > window.onset ? spoofed.speed_mps[i - 1] : 0.0);
  }
  return spoofed;
}

NearestFix nearest_fix(const AlignedSegment& segment, const LatLonDeg& point) {
  NearestFix nearest;
  for (Eigen::Index i = 0; i < segment.fix_count(); ++i) {
    const double distance_m =
        haversine_distance_m(segment.lat_deg[i], segment.lon_deg[i], point.lat_deg, point.lon_deg);
    if (distance_m < nearest.distance_m) nearest = {i, distance_m};
  }
  return nearest;
}

}  // namespace gnssguard
