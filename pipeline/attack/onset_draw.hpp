// Many onsets per attack: where on the test drives a scenario with `onsets = N` is injected. The
// onsets are drawn reproducibly (from the experiment seed and the scenario's name) over the test
// fixes of label.h5 and stratified over what the car is doing at the onset (standing, driving
// straight, turning), so a detection probability is not one draw at one kind of driving.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "schema/aligned_segment.hpp"

namespace gnssguard {

/// What the car does at an onset, from the aligned CAN speed and yaw rate.
enum class DriveCondition { standing, straight, turning };

/// The classes in stratum order: the remainder of N / 3 goes to the first ones.
inline constexpr DriveCondition kDriveConditions[] = {DriveCondition::straight, DriveCondition::turning,
                                                      DriveCondition::standing};

/// Below this mean CAN speed over kConditionWindowS the car is standing (a car creeping in a queue
/// at 1.8 km/h is still standing for a spoofer: its fixes barely move).
inline constexpr double kStandingSpeedMps = 0.5;
/// Above this mean |yaw rate| over kConditionWindowS a moving car is turning: 0.05 rad/s is 2.9
/// deg/s, a 200 m radius at 10 m/s, well above a gyro's bias and a straight road's weave.
inline constexpr double kTurningYawRateRadps = 0.05;
/// The window around the onset fix (centred) over which speed and yaw rate are averaged.
inline constexpr double kConditionWindowS = 1.0;

std::string_view to_string(DriveCondition condition);

/// The class at `fix`: standing below kStandingSpeedMps, else turning above kTurningYawRateRadps,
/// else straight. The yaw rate is the gyro's (about the down axis) when the segment has one, else
/// the rate of change of the u-blox course over the window.
DriveCondition drive_condition(const AlignedSegment& segment, Eigen::Index fix);

/// Where a drawn scenario is injected.
struct DrawnOnset {
  std::size_t draw = 0;  ///< 0..N-1
  std::size_t segment = 0;
  Eigen::Index fix = 0;
  double onset_s = 0.0;  ///< t_boot_s[fix] - t_boot_s[0]
  DriveCondition condition = DriveCondition::straight;
};

/// Which fixes label.h5 puts in the test split: test[s][i] is 1 when a test sample starts at fix i
/// of segment s (one vector per segment of align.h5, sized to its fixes).
std::vector<std::vector<std::uint8_t>> read_test_fixes(const std::filesystem::path& label_file,
                                                       const std::vector<AlignedSegment>& segments);

/// How to draw: how many onsets, and the part of a segment an onset may fall in.
struct OnsetDrawSettings {
  std::size_t onsets = 0;
  double earliest_s = 10.0;  ///< the first seconds of a segment, which a detector needs to start
  double room_s = 30.0;      ///< the drive left after the onset for the attack to develop
  std::uint64_t seed = 1;    ///< the experiment seed
  std::string name;          ///< the scenario's name: every strength of a table shares its onsets
};

/// Draws settings.onsets onsets over the test fixes: a third of them (the remainder to the first
/// classes of kDriveConditions) in each class, uniformly among its candidate fixes (a test fix at
/// least earliest_s after its segment's first fix and room_s before its last), without
/// replacement while candidates last. A class without candidates hands its share to the others.
/// Reproducible: the same seed, name and data give the same onsets. Returns them by draw index;
/// empty when no fix is a candidate (the caller says why).
std::vector<DrawnOnset> draw_onsets(const std::vector<AlignedSegment>& segments,
                                    const std::vector<std::vector<std::uint8_t>>& test_fixes,
                                    const OnsetDrawSettings& settings);

}  // namespace gnssguard
