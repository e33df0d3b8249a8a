// Expanding scenarios of many onsets into one scenario run per drawn onset.
#include "attack/drawn_scenarios.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <variant>

#include "attack/onset_draw.hpp"
#include "core/error.hpp"
#include "core/random_numbers.hpp"

namespace gnssguard {

double cross_track_rate_mps(const ScenarioSpec& spec) {
  const auto* drift = std::get_if<DriftParameters>(&spec.parameters);
  if (drift == nullptr || drift->direction != DriftDirection::across || drift->accel_mps2 != 0.0)
    return std::numeric_limits<double>::quiet_NaN();
  return drift->rate_mps;
}

std::vector<ScenarioPlan> expand_drawn_scenarios(const std::vector<ScenarioPlan>& plans,
                                                 const std::vector<AlignedSegment>& segments,
                                                 const std::filesystem::path& label_file,
                                                 std::uint64_t experiment_seed) {
  const auto drawn =
      std::find_if(plans.begin(), plans.end(), [](const ScenarioPlan& p) { return p.onsets > 0; });
  if (drawn == plans.end()) return plans;
  if (label_file.empty()) {
    throw ConfigError(drawn->keys.manifest, drawn->keys.onsets,
                      "drawn onsets need label.h5 (--label) for the test drives");
  }
  return expand_drawn_scenarios(plans, segments, read_test_fixes(label_file, segments), experiment_seed,
                                label_file.string());
}

std::vector<ScenarioPlan> expand_drawn_scenarios(const std::vector<ScenarioPlan>& plans,
                                                 const std::vector<AlignedSegment>& segments,
                                                 const std::vector<std::vector<std::uint8_t>>& test_fixes,
                                                 std::uint64_t experiment_seed, const std::string& source) {
  // Draws by (table name, earliest, room, count): every strength of a table gets the same onsets.
  std::map<std::tuple<std::string, double, double, std::size_t>, std::vector<DrawnOnset>> drawn;
  std::vector<ScenarioPlan> expanded;
  for (const ScenarioPlan& plan : plans) {
    if (plan.onsets == 0) {
      expanded.push_back(plan);
      continue;
    }
    const auto key = std::make_tuple(plan.onset_name, plan.spec.onset_s, plan.onset_room_s, plan.onsets);
    auto it = drawn.find(key);
    if (it == drawn.end()) {
      const OnsetDrawSettings settings{plan.onsets, plan.spec.onset_s, plan.onset_room_s, experiment_seed,
                                       plan.onset_name};
      it = drawn.emplace(key, draw_onsets(segments, test_fixes, settings)).first;
    }
    if (it->second.empty()) {
      throw ConfigError(plan.keys.manifest, plan.keys.onsets,
                        fmt::format("no test fix of {} is at least {} s (onset_s) after its segment's start "
                                    "with {} s (onset_room_s) of drive after it",
                                    source, plan.spec.onset_s, plan.onset_room_s));
    }
    for (const DrawnOnset& onset : it->second) {
      ScenarioPlan copy = plan;
      copy.onsets = 0;
      copy.segment_rule = SegmentRule::given;
      copy.onset_at_route_start = false;
      copy.spec.segment = onset.segment;
      copy.spec.onset_s = onset.onset_s;
      copy.spec.name = fmt::format("{}#{}", plan.spec.name, onset.draw);
      copy.spec.seed = mix_seed(plan.spec.seed, onset.draw);
      copy.drawn = DrawnScenario{plan.spec.name, onset.draw, std::string(to_string(onset.condition))};
      expanded.push_back(std::move(copy));
    }
  }
  return expanded;
}

}  // namespace gnssguard
