// attacks.h5 (attack-inject): one group per scenario with the clean and spoofed fixes of its
// segment. The same layout is what detect reads for an external trace (detect/external_trace,
// lenient there: a researcher's file need not have every dataset). Layout in docs/hdf5-schema.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/provenance.hpp"

namespace gnssguard::attacks_file {
inline constexpr const char* kScenarios = "/scenarios";  ///< /scenarios/<k>/...
inline constexpr const char* kSummary = "/summary";
// Datasets of one scenario group, one value per fix of its segment.
inline constexpr const char* kTBootS = "t_boot_s";
inline constexpr const char* kTrueLatDeg = "true_lat_deg";
inline constexpr const char* kTrueLonDeg = "true_lon_deg";
inline constexpr const char* kSpoofedLatDeg = "spoofed_lat_deg";
inline constexpr const char* kSpoofedLonDeg = "spoofed_lon_deg";
inline constexpr const char* kSpoofedSpeedMps = "spoofed_speed_mps";
inline constexpr const char* kAttacked = "attacked";
inline constexpr const char* kOffsetM = "offset_m";
}  // namespace gnssguard::attacks_file

namespace gnssguard {

/// /scenarios/<id>.
struct AttackScenarioRecord {
  std::string id;  ///< the group name
  std::string name;
  std::string type;
  std::int64_t segment = 0;  ///< index in align.h5
  double onset_s = 0.0;
  double duration_s = 0.0;
  std::int64_t onset_fix = 0;
  std::string parameters;  ///< TOML text of the scenario table
  std::int64_t seed = 0;
  /// A scenario drawn at one of many onsets (`onsets = N`): its scenario's name, draw index (0..N-1)
  /// and what the car does at the onset (standing, straight, turning). draw = -1 (and the attributes
  /// left out) for a scenario of one onset.
  std::string base_name;
  std::int64_t draw = -1;
  std::string condition;
  /// A drift across the course at a constant rate: the rate, m/s; NaN for every other scenario.
  double cross_track_rate_mps = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd t_boot_s;
  Eigen::VectorXd true_lat_deg, true_lon_deg;
  Eigen::VectorXd spoofed_lat_deg, spoofed_lon_deg, spoofed_speed_mps;
  std::vector<std::uint8_t> attacked;
  Eigen::VectorXd offset_m;  ///< true-to-spoofed distance
};

struct AttacksContent {
  std::vector<AttackScenarioRecord> scenarios;
};

void write_attacks_file(const std::filesystem::path& output, const AttacksContent& attacks,
                        const Provenance& provenance);
/// Every scenario with every attribute and dataset (the file attack-inject writes); DataError naming
/// the file and dataset for a missing or mis-sized one.
AttacksContent read_attacks_file(const std::filesystem::path& path);

/// "/scenarios/<id>/<dataset>".
std::string attack_scenario_path(const std::string& id, const std::string& dataset = "");

}  // namespace gnssguard
