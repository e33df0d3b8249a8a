// Scenario tables, their expansion, and attacks.h5.
#include "attack/attack_stage.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <map>

#include "align/align.hpp"
#include "core/error.hpp"
#include "core/manifest_paths.hpp"
#include "core/parallel_for.hpp"
#include "geo/haversine.hpp"
#include "schema/attacks_file.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

struct NumericKey {
  const char* key;
  double ScenarioSpec::*member;
};

const std::vector<NumericKey>& numeric_keys() {
  static const std::vector<NumericKey> keys = {
      {"onset_s", &ScenarioSpec::onset_s}, {"duration_s", &ScenarioSpec::duration_s},
      {"route_spacing_m", &ScenarioSpec::route_spacing_m}, {"offset_m", &ScenarioSpec::offset_m},
      {"bearing_deg", &ScenarioSpec::bearing_deg}, {"rate_mps", &ScenarioSpec::rate_mps},
      {"accel_mps2", &ScenarioSpec::accel_mps2}, {"rate_degps", &ScenarioSpec::rate_degps},
      {"max_angle_deg", &ScenarioSpec::max_angle_deg}, {"angle_deg", &ScenarioSpec::angle_deg},
      {"turn_s", &ScenarioSpec::turn_s}, {"decel_mps2", &ScenarioSpec::decel_mps2},
      {"speed_mps", &ScenarioSpec::speed_mps}, {"delay_s", &ScenarioSpec::delay_s},
      {"noise_m", &ScenarioSpec::noise_m},
  };
  return keys;
}

/// One scenario as attacks.h5 holds it: the clean fixes, the spoofed track and the offset between them.
AttackScenarioRecord scenario_record(std::string id, const ScenarioSpec& spec, const ScenarioPlan& plan, const AlignedSegment& clean,
                                     const SpoofedTrack& track) {
  AttackScenarioRecord record;
  record.id = std::move(id);
  record.name = spec.name;
  record.type = to_string(spec.type);
  record.segment = static_cast<std::int64_t>(spec.segment);
  record.onset_s = spec.onset_s;
  record.duration_s = spec.duration_s;
  record.onset_fix = static_cast<std::int64_t>(track.onset_fix);
  record.parameters = plan.parameters_text;
  record.seed = static_cast<std::int64_t>(spec.seed);
  record.t_boot_s = clean.t_boot_s;
  record.true_lat_deg = clean.lat_deg;
  record.true_lon_deg = clean.lon_deg;
  record.spoofed_lat_deg = track.lat_deg;
  record.spoofed_lon_deg = track.lon_deg;
  record.spoofed_speed_mps = track.speed_mps;
  record.attacked = track.attacked;
  record.offset_m.resize(clean.fix_count());
  for (Eigen::Index i = 0; i < clean.fix_count(); ++i) {
    record.offset_m[i] = haversine_distance_m(clean.lat_deg[i], clean.lon_deg[i], track.lat_deg[i], track.lon_deg[i]);
  }
  return record;
}

}  // namespace

std::vector<ScenarioPlan> read_scenarios(ManifestSection section) {
  std::vector<ScenarioPlan> plans;
  for (ManifestSection table : section.tables("scenario")) {
    ScenarioPlan base;
    ScenarioSpec& spec = base.spec;
    base.parameters_text = table.canonical_text();
    base.keys = {table.file(), table.key_name("onset_s"), table.key_name("onset"), table.key_name("segment"), table.key_name("route")};
    spec.type = parse_attack_type(table.string("type", "jump"), table.key_name("type"), table.file());
    spec.name = table.string("name", to_string(spec.type));
    if (table.has("segment")) {
      try {
        spec.segment = static_cast<std::size_t>(table.integer("segment", 0, 0));
      } catch (const ConfigError&) {
        base.segment_rule = table.string("segment", "last", {"last", "last_passing_route_start"});
      }
    } else {
      base.segment_rule = "last";
    }
    if (table.has("onset") ) base.onset_at_route_start = table.string("onset", "route_start", {"route_start"}) == "route_start";
    if (table.has("route")) base.route_file = resolve_manifest_path(table.string("route", ""), table.file());
    spec.route_mode = parse_route_mode(table.string("route_mode", "naive"), table.key_name("route_mode"), table.file());
    base.anchor_route = table.boolean("anchor_route", spec.route_mode == RouteMode::true_speed);
    spec.direction = parse_drift_direction(table.string("direction", "across"), table.key_name("direction"), table.file());
    spec.seed = static_cast<std::uint64_t>(table.integer("seed", 1, 0));

    // Numeric keys: a scalar sets the value, a list expands into one scenario per value.
    std::vector<ScenarioPlan> expanded = {base};
    for (const NumericKey& key : numeric_keys()) {
      if (!table.has(key.key)) continue;
      const std::vector<double> values = table.is_array(key.key) ? table.numbers(key.key, {}) : std::vector<double>{table.number(key.key, 0.0)};
      if (values.empty()) throw ConfigError(table.file(), table.key_name(key.key), "empty list");
      std::vector<ScenarioPlan> next;
      for (const ScenarioPlan& plan : expanded) {
        for (double value : values) {
          ScenarioPlan copy = plan;
          copy.spec.*key.member = value;
          if (values.size() > 1) copy.spec.name += fmt::format("@{}={:g}", key.key, value);
          next.push_back(copy);
        }
      }
      expanded = std::move(next);
    }
    table.finish();
    for (ScenarioPlan& plan : expanded) {
      if (plan.spec.type == AttackType::route && plan.route_file.empty()) {
        throw ConfigError(table.file(), table.key_name("route"), "a route attack needs route = \"<file.kml|.gpx|.csv>\"");
      }
      plan.spec.validate(table.file(), [&](std::string_view key) { return table.key_name(key); });
      plans.push_back(std::move(plan));
    }
  }
  section.finish();
  return plans;
}

std::vector<ScenarioSpec> resolve_scenarios(const std::vector<ScenarioPlan>& plans, const std::vector<AlignedSegment>& segments,
                                            std::vector<std::vector<LatLonDeg>>& routes) {
  std::vector<ScenarioSpec> specs;
  routes.clear();
  for (const ScenarioPlan& plan : plans) {
    ScenarioSpec spec = plan.spec;
    std::vector<LatLonDeg> route;
    if (!plan.route_file.empty()) route = read_route(plan.route_file);
    const bool needs_route_start = plan.segment_rule == "last_passing_route_start" || plan.onset_at_route_start;
    if (needs_route_start && route.empty()) {
      throw ConfigError(plan.keys.manifest, plan.onset_at_route_start ? plan.keys.onset : plan.keys.segment,
                        "\"route_start\" rules need a route file (route = \"<file>\")");
    }
    if (plan.segment_rule == "last") spec.segment = segments.size() - 1;
    if (plan.segment_rule == "last_passing_route_start") {
      bool found = false;
      for (std::size_t s = segments.size(); s-- > 0;) {
        if (nearest_fix(segments[s], route.front()).distance_m < kRouteStartToleranceM) {
          spec.segment = s;
          found = true;
          break;
        }
      }
      if (!found) throw DataError(plan.route_file.string(), spec.name, fmt::format("no segment passes within {} m of the route's first point", kRouteStartToleranceM));
    }
    if (spec.segment >= segments.size()) {
      throw ConfigError(plan.keys.manifest, plan.keys.segment,
                        fmt::format("segment {} does not exist (align.h5 has {})", spec.segment, segments.size()));
    }
    if (plan.onset_at_route_start) {
      const AlignedSegment& segment = segments[spec.segment];
      const NearestFix start = nearest_fix(segment, route.front());
      const Eigen::Index nearest = start.index;
      if (start.distance_m > kRouteStartToleranceM) {
        throw DataError(plan.route_file.string(), spec.name, fmt::format("segment {} passes the route's first point at {:.0f} m at best", spec.segment, start.distance_m));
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
    check_scenario_fits_segment(segments[spec.segment], spec.segment, spec, route.empty() ? nullptr : &route, plan.keys);
    specs.push_back(spec);
    routes.push_back(std::move(route));
  }
  return specs;
}

void run_attack_inject(const fs::path& align_file, const fs::path& output, const std::vector<ScenarioPlan>& plans,
                       const Provenance& provenance) {
  if (plans.empty()) throw ConfigError("", "attack-inject.scenario", "no scenario: add [[attack-inject.scenario]] tables");
  const std::vector<AlignedSegment> segments = read_aligned_file(align_file);
  std::vector<std::vector<LatLonDeg>> routes;
  const std::vector<ScenarioSpec> specs = resolve_scenarios(plans, segments, routes);
  std::vector<SpoofedTrack> tracks(specs.size());
  parallel_for(specs.size(), [&](std::size_t i) {
    tracks[i] = inject_attack(segments[specs[i].segment], specs[i], routes[i].empty() ? nullptr : &routes[i]);
  });
  AttacksContent attacks;
  for (std::size_t k = 0; k < specs.size(); ++k) attacks.scenarios.push_back(scenario_record(fmt::format("{}", k), specs[k], plans[k], segments[specs[k].segment], tracks[k]));
  write_attacks_file(output, attacks, provenance);
}

}  // namespace gnssguard
