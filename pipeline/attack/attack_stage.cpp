// Scenario tables, their expansion, and attacks.h5.
#include "attack/attack_stage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <stdexcept>
#include <variant>

#include "align/align.hpp"
#include "attack/drawn_scenarios.hpp"
#include "core/error.hpp"
#include "core/manifest_paths.hpp"
#include "core/parallel_for.hpp"
#include "geo/haversine.hpp"
#include "io/route_file.hpp"
#include "schema/attacks_file.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

// The numeric keys every type takes, before and after the type's own in the order scenarios expand.
constexpr std::string_view kCommonNumbersBefore[] = {"onset_s", "duration_s"};
constexpr std::string_view kCommonNumbersAfter[] = {"noise_m"};
// The other keys every type takes.
constexpr std::string_view kCommonKeys[] = {"type", "name", "segment", "onset", "seed"};

bool contains(const std::vector<std::string_view>& keys, std::string_view key) {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

/// Every key a scenario of `type` takes.
std::vector<std::string_view> scenario_keys(AttackType type) {
  std::vector<std::string_view> keys(std::begin(kCommonKeys), std::end(kCommonKeys));
  keys.insert(keys.end(), std::begin(kCommonNumbersBefore), std::end(kCommonNumbersBefore));
  keys.insert(keys.end(), std::begin(kCommonNumbersAfter), std::end(kCommonNumbersAfter));
  for (std::string_view key : attack_number_keys(type)) keys.push_back(key);
  for (std::string_view key : attack_choice_keys(type)) keys.push_back(key);
  return keys;
}

/// A key of another attack type on this scenario is an error, as an unknown key is.
void reject_foreign_keys(const ManifestSection& table, AttackType type) {
  const std::vector<std::string_view> own = scenario_keys(type);
  for (std::string_view key : all_attack_keys()) {
    if (table.has(key) && !contains(own, key)) {
      throw ConfigError(table.file(), table.key_name(key),
                        fmt::format("not a parameter of a {} scenario (it takes {})", to_string(type),
                                    fmt::join(own, ", ")));
    }
  }
}

/// Sets the numeric key `key` of a scenario: a common one or one of its type's parameters.
void set_number(ScenarioSpec& spec, std::string_view key, double value) {
  if (key == "onset_s")
    spec.onset_s = value;
  else if (key == "duration_s")
    spec.duration_s = value;
  else if (key == "noise_m")
    spec.noise_m = value;
  else if (!set_attack_number(spec.parameters, key, value))
    throw std::logic_error("not a key of its type");
}

/// One scenario as attacks.h5 holds it: the clean fixes, the spoofed track and the offset between them.
AttackScenarioRecord scenario_record(std::string id, const ScenarioSpec& spec, const ScenarioPlan& plan,
                                     const AlignedSegment& clean, const SpoofedTrack& track) {
  AttackScenarioRecord record;
  record.id = std::move(id);
  record.name = spec.name;
  record.type = to_string(spec.type());
  record.segment = static_cast<std::int64_t>(spec.segment);
  record.onset_s = spec.onset_s;
  record.duration_s = spec.duration_s;
  record.onset_fix = static_cast<std::int64_t>(track.onset_fix);
  record.parameters = plan.parameters_text;
  record.seed = static_cast<std::int64_t>(spec.seed);
  if (plan.drawn) {
    record.base_name = plan.drawn->base_name;
    record.draw = static_cast<std::int64_t>(plan.drawn->draw);
    record.condition = plan.drawn->condition;
    record.cross_track_rate_mps = cross_track_rate_mps(spec);
  }
  record.t_boot_s = clean.t_boot_s;
  record.true_lat_deg = clean.lat_deg;
  record.true_lon_deg = clean.lon_deg;
  record.spoofed_lat_deg = track.lat_deg;
  record.spoofed_lon_deg = track.lon_deg;
  record.spoofed_speed_mps = track.speed_mps;
  record.attacked = track.attacked;
  record.offset_m.resize(clean.fix_count());
  for (Eigen::Index i = 0; i < clean.fix_count(); ++i) {
    record.offset_m[i] =
        haversine_distance_m(clean.lat_deg[i], clean.lon_deg[i], track.lat_deg[i], track.lon_deg[i]);
  }
  return record;
}

/// onsets = N and onset_room_s: many onsets drawn over the test drives instead of one given onset.
void read_onset_keys(ManifestSection& table, ScenarioPlan& plan) {
  plan.keys.onsets = table.key_name("onsets");
  plan.onset_name = plan.spec.name;
  if (!table.has("onsets")) {
    if (table.has("onset_room_s"))
      throw ConfigError(table.file(), table.key_name("onset_room_s"), "only with onsets = N");
    return;
  }
  plan.onsets = static_cast<std::size_t>(table.integer("onsets", 0, 1, 100000));
  plan.onset_room_s = table.number("onset_room_s", plan.onset_room_s, 0.0);
  if (table.has("segment") || table.has("onset")) {
    throw ConfigError(table.file(), table.key_name("onsets"),
                      fmt::format("drawn onsets choose the segment and onset themselves; leave out {}",
                                  table.has("segment") ? "segment" : "onset"));
  }
}

}  // namespace

std::vector<ScenarioPlan> read_scenarios(ManifestSection section) {
  std::vector<ScenarioPlan> plans;
  for (ManifestSection table : section.tables("scenario")) {
    ScenarioPlan base;
    ScenarioSpec& spec = base.spec;
    base.parameters_text = table.canonical_text();
    base.keys = {table.file(), table.key_name("onset_s"), table.key_name("onset"), table.key_name("segment"),
                 table.key_name("route")};
    const AttackType type =
        parse_attack_type(table.string("type", "jump"), table.key_name("type"), table.file());
    reject_foreign_keys(table, type);
    spec.parameters = default_parameters(type);
    spec.name = table.string("name", to_string(type));
    if (table.is_integer("segment")) {
      base.segment_rule = SegmentRule::given;
      spec.segment = static_cast<std::size_t>(table.integer("segment", 0, 0));
    } else {
      base.segment_rule = table.string("segment", "last", {"last", "last_passing_route_start"}) == "last"
                              ? SegmentRule::last
                              : SegmentRule::last_passing_route_start;
    }
    if (table.has("onset"))
      base.onset_at_route_start = table.string("onset", "route_start", {"route_start"}) == "route_start";
    if (auto* route = std::get_if<RouteParameters>(&spec.parameters)) {
      if (table.has("route")) {
        base.route_file = resolve_manifest_path(table.string("route", ""), table.file());
      }
      route->route_mode =
          parse_route_mode(table.string("route_mode", "naive"), table.key_name("route_mode"), table.file());
      base.anchor_route = table.boolean("anchor_route", route->route_mode == RouteMode::true_speed);
    }
    if (auto* drift = std::get_if<DriftParameters>(&spec.parameters)) {
      drift->direction = parse_drift_direction(table.string("direction", "across"),
                                               table.key_name("direction"), table.file());
    }
    spec.seed = static_cast<std::uint64_t>(table.integer("seed", 1, 0));
    read_onset_keys(table, base);
    const bool needs_route_start =
        base.segment_rule == SegmentRule::last_passing_route_start || base.onset_at_route_start;
    if (needs_route_start && base.route_file.empty()) {
      throw ConfigError(table.file(), base.onset_at_route_start ? base.keys.onset : base.keys.segment,
                        "\"route_start\" rules need a route file (route = \"<file>\")");
    }

    // Numeric keys: a scalar sets the value, a list expands into one scenario per value.
    std::vector<ScenarioPlan> expanded = {base};
    std::vector<std::string_view> number_keys(std::begin(kCommonNumbersBefore),
                                              std::end(kCommonNumbersBefore));
    for (std::string_view key : attack_number_keys(type)) number_keys.push_back(key);
    number_keys.insert(number_keys.end(), std::begin(kCommonNumbersAfter), std::end(kCommonNumbersAfter));
    for (std::string_view key : number_keys) {
      if (!table.has(key)) continue;
      const std::vector<double> values =
          table.is_array(key) ? table.numbers(key, {}) : std::vector<double>{table.number(key, 0.0)};
      if (values.empty()) throw ConfigError(table.file(), table.key_name(key), "empty list");
      std::vector<ScenarioPlan> next;
      for (const ScenarioPlan& plan : expanded) {
        for (double value : values) {
          ScenarioPlan copy = plan;
          set_number(copy.spec, key, value);
          if (values.size() > 1) copy.spec.name += fmt::format("@{}={:g}", key, value);
          next.push_back(copy);
        }
      }
      expanded = std::move(next);
    }
    table.finish();
    for (ScenarioPlan& plan : expanded) {
      if (plan.spec.type() == AttackType::route && plan.route_file.empty()) {
        throw ConfigError(table.file(), table.key_name("route"),
                          "a route attack needs route = \"<file.kml|.gpx|.csv>\"");
      }
      plan.spec.validate(table.file(), [&](std::string_view key) { return table.key_name(key); });
      plans.push_back(std::move(plan));
    }
  }
  section.finish();
  return plans;
}

ResolvedScenarios resolve_scenarios(const std::vector<ScenarioPlan>& plans,
                                    const std::vector<AlignedSegment>& segments) {
  ResolvedScenarios resolved;
  for (const ScenarioPlan& plan : plans) {
    ScenarioSpec spec = plan.spec;
    std::vector<LatLonDeg> route;
    if (!plan.route_file.empty()) route = read_route(plan.route_file);
    const bool needs_route_start =
        plan.segment_rule == SegmentRule::last_passing_route_start || plan.onset_at_route_start;
    if (needs_route_start && route.empty()) {
      throw ConfigError(plan.keys.manifest, plan.onset_at_route_start ? plan.keys.onset : plan.keys.segment,
                        "\"route_start\" rules need a route file (route = \"<file>\")");
    }
    if (plan.segment_rule == SegmentRule::last) spec.segment = segments.size() - 1;
    if (plan.segment_rule == SegmentRule::last_passing_route_start) {
      bool found = false;
      for (std::size_t s = segments.size(); s-- > 0;) {
        if (nearest_fix(segments[s], route.front()).distance_m < kRouteStartToleranceM) {
          spec.segment = s;
          found = true;
          break;
        }
      }
      if (!found)
        throw DataError(
            plan.route_file.string(), spec.name,
            fmt::format("no segment passes within {} m of the route's first point", kRouteStartToleranceM));
    }
    if (spec.segment >= segments.size()) {
      throw ConfigError(
          plan.keys.manifest, plan.keys.segment,
          fmt::format("segment {} does not exist (align.h5 has {})", spec.segment, segments.size()));
    }
    if (plan.onset_at_route_start) {
      const AlignedSegment& segment = segments[spec.segment];
      const NearestFix start = nearest_fix(segment, route.front());
      const Eigen::Index nearest = start.index;
      if (start.distance_m > kRouteStartToleranceM) {
        throw DataError(plan.route_file.string(), spec.name,
                        fmt::format("segment {} passes the route's first point at {:.0f} m at best",
                                    spec.segment, start.distance_m));
      }
      spec.onset_s = segment.t_boot_s[nearest] - segment.t_boot_s[0];
      // A careful spoofer starts the fake track where the receiver already is (route drawn on a map
      // miss the receiver's ~2 m bias, and that jump alone would give it away).
      if (plan.anchor_route) {
        const double shift_lat = segment.lat_deg[nearest] - route.front().lat_deg;
        const double shift_lon = segment.lon_deg[nearest] - route.front().lon_deg;
        for (LatLonDeg& point : route) {
          point.lat_deg += shift_lat;
          point.lon_deg += shift_lon;
        }
      }
    }
    check_scenario_fits_segment(segments[spec.segment], spec.segment, spec, route.empty() ? nullptr : &route,
                                plan.keys);
    resolved.specs.push_back(spec);
    resolved.routes.push_back(std::move(route));
  }
  return resolved;
}

std::size_t run_attack_inject(const fs::path& align_file, const fs::path& output,
                              const std::vector<ScenarioPlan>& configured, const Provenance& provenance,
                              const fs::path& label_file, std::uint64_t experiment_seed) {
  const std::vector<AlignedSegment> segments = read_aligned_file(align_file);
  const std::vector<ScenarioPlan> plans =
      expand_drawn_scenarios(configured, segments, label_file, experiment_seed);
  const ResolvedScenarios resolved = resolve_scenarios(plans, segments);
  const std::vector<ScenarioSpec>& specs = resolved.specs;
  const std::vector<std::vector<LatLonDeg>>& routes = resolved.routes;
  std::vector<SpoofedTrack> tracks(specs.size());
  parallel_for(specs.size(), [&](std::size_t i) {
    // The data's errors name the segment's source; a spec's own (validated when read) the manifest.
    tracks[i] = naming_file(plans[i].keys.manifest, [&] {
      return inject_attack(segments[specs[i].segment], specs[i], routes[i].empty() ? nullptr : &routes[i]);
    });
  });
  AttacksContent attacks;
  for (std::size_t k = 0; k < specs.size(); ++k)
    attacks.scenarios.push_back(
        scenario_record(fmt::format("{}", k), specs[k], plans[k], segments[specs[k].segment], tracks[k]));
  write_attacks_file(output, attacks, provenance);
  return attacks.scenarios.size();
}

}  // namespace gnssguard
