// The attack-inject stage: align.h5 + [[attack-inject.scenario]] tables -> attacks.h5. A numeric
// scenario parameter given as a list expands into one scenario per value (attack strengths).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "align/aligned_segment.hpp"
#include "attack/scenario.hpp"
#include "core/manifest.hpp"
#include "core/provenance.hpp"
#include "geo/lat_lon.hpp"

namespace gnssguard {

/// One scenario as configured: the spec plus how its segment and onset are chosen.
struct ScenarioPlan {
  ScenarioSpec spec;
  std::string segment_rule;          ///< "" (spec.segment as given), "last", "last_passing_route_start"
  bool onset_at_route_start = false; ///< onset = "route_start": the fix nearest the route's first point
  bool anchor_route = false;         ///< shift the route to start at the onset fix (default for true_speed)
  std::filesystem::path route_file;  ///< for type "route"
  std::string parameters_text;       ///< the scenario table, for the record
  ScenarioKeys keys;                 ///< where it was configured, for errors about the data
};

/// Reads [[attack-inject.scenario]]; relative route paths are taken from the working directory,
/// else from the manifest's folder and its parent.
std::vector<ScenarioPlan> read_scenarios(ManifestSection section);

/// Resolves each plan's segment and onset against the aligned data, and checks that each resolved
/// scenario fits its segment (check_scenario_fits_segment); errors name the manifest key.
std::vector<ScenarioSpec> resolve_scenarios(const std::vector<ScenarioPlan>& plans, const std::vector<AlignedSegment>& segments,
                                            std::vector<std::vector<LatLonDeg>>& routes);

void run_attack_inject(const std::filesystem::path& align_file, const std::filesystem::path& output,
                       const std::vector<ScenarioPlan>& plans, const Provenance& provenance);

}  // namespace gnssguard
