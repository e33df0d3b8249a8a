// The attack-inject stage: align.h5 + [[attack-inject.scenario]] tables -> attacks.h5. A numeric
// scenario parameter given as a list expands into one scenario per value (attack strengths).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "attack/scenario.hpp"
#include "core/manifest.hpp"
#include "core/provenance.hpp"
#include "geo/lat_lon.hpp"
#include "schema/aligned_segment.hpp"

namespace gnssguard {

/// How a scenario's segment is chosen (its `segment` key: an index, "last" or "last_passing_route_start").
enum class SegmentRule {
  given,                     ///< spec.segment, the index the manifest gives
  last,                      ///< the last segment of align.h5 (the default)
  last_passing_route_start,  ///< the last segment passing within kRouteStartToleranceM of the route's start
};

/// Where a scenario drawn at one of many onsets came from (attack/drawn_scenarios.hpp).
struct DrawnScenario {
  std::string base_name;  ///< the scenario's name with its strength, without the draw
  std::size_t draw = 0;
  std::string condition;  ///< to_string(DriveCondition) at the onset
};

/// One scenario as configured: the spec plus how its segment and onset are chosen.
struct ScenarioPlan {
  ScenarioSpec spec;
  SegmentRule segment_rule = SegmentRule::last;
  bool onset_at_route_start = false;  ///< onset = "route_start": the fix nearest the route's first point
  bool anchor_route = false;          ///< shift the route to start at the onset fix (default for true_speed)
  std::filesystem::path route_file;   ///< for type "route"
  std::string parameters_text;        ///< the scenario table, for the record
  ScenarioKeys keys;                  ///< where it was configured, for errors about the data
  /// onsets = N: injected at N onsets drawn over the test drives (onset_s then is the earliest
  /// onset in a segment, onset_room_s the drive needed after it); 0: one onset, as configured.
  std::size_t onsets = 0;
  double onset_room_s = 30.0;
  std::string onset_name;              ///< the table's name, which seeds its draws (strengths share them)
  std::optional<DrawnScenario> drawn;  ///< set on each drawn copy
};

/// Reads [[attack-inject.scenario]]; relative route paths are taken from the working directory,
/// else from the manifest's folder and its parent. Every check that needs no data runs here, so a
/// run rejects a bad scenario before any stage starts: a key another attack type takes, an unknown
/// key, a value out of range, a route_start rule without a route. No table gives no plan: a sweep
/// may plan a manifest without scenarios; the stage refuses to run one.
std::vector<ScenarioPlan> read_scenarios(ManifestSection section);

/// The scenarios resolved against the aligned data: one spec and one route (empty when the scenario
/// has none) per plan, in the plans' order.
struct ResolvedScenarios {
  std::vector<ScenarioSpec> specs;
  std::vector<std::vector<LatLonDeg>> routes;
};

/// Resolves each plan's segment and onset against the aligned data, and checks that each resolved
/// scenario fits its segment (check_scenario_fits_segment); errors name the manifest key.
ResolvedScenarios resolve_scenarios(const std::vector<ScenarioPlan>& plans,
                                    const std::vector<AlignedSegment>& segments);

/// Injects every plan into its resolved segment and writes attacks.h5; a plan with onsets is first
/// drawn at its onsets over label_file's test fixes (expand_drawn_scenarios, seeded by
/// experiment_seed; a ConfigError when no label file is given).
/// An error a scenario's injection throws without a file names the plan's manifest. Returns how
/// many scenarios attacks.h5 holds.
std::size_t run_attack_inject(const std::filesystem::path& align_file, const std::filesystem::path& output,
                              const std::vector<ScenarioPlan>& plans, const Provenance& provenance,
                              const std::filesystem::path& label_file = {},
                              std::uint64_t experiment_seed = 1);

}  // namespace gnssguard
