// Scenarios with `onsets = N`: each expanded into N scenario runs, one per onset drawn over the
// test drives (attack/onset_draw.hpp), before the scenarios are resolved against the data.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "attack/attack_stage.hpp"

namespace gnssguard {

/// Every plan with onsets == 0 as it is; every other one replaced by one plan per drawn onset, in
/// draw order: segment given, onset_s the drawn onset, named "<name>#<draw>", its noise seed mixed
/// with the draw, `drawn` set. All strengths of one table share their onsets (drawn from
/// experiment_seed and the table's name). ConfigError naming the plan's onsets key when no
/// label_file is given or no test fix leaves room for an onset. Without any plan that has onsets,
/// label_file is not read.
std::vector<ScenarioPlan> expand_drawn_scenarios(const std::vector<ScenarioPlan>& plans,
                                                 const std::vector<AlignedSegment>& segments,
                                                 const std::filesystem::path& label_file,
                                                 std::uint64_t experiment_seed);

/// The same with the test fixes given (read_test_fixes' layout); `source` names them in errors.
std::vector<ScenarioPlan> expand_drawn_scenarios(const std::vector<ScenarioPlan>& plans,
                                                 const std::vector<AlignedSegment>& segments,
                                                 const std::vector<std::vector<std::uint8_t>>& test_fixes,
                                                 std::uint64_t experiment_seed, const std::string& source);

/// A drift across the course at a constant rate: its rate, m/s; NaN for any other scenario.
double cross_track_rate_mps(const ScenarioSpec& spec);

}  // namespace gnssguard
