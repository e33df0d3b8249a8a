// label.h5 (label): the training table, its normalisation and /summary. The one reader and writer
// of the file; label/label builds the table. Layout in docs/hdf5-schema.md.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/provenance.hpp"

namespace gnssguard::label_file {
inline constexpr const char* kFeatures = "/samples/features";
inline constexpr const char* kTargetStepM = "/samples/target_step_m";
inline constexpr const char* kDtS = "/samples/dt_s";
inline constexpr const char* kCanSpeedMps = "/samples/can_speed_mps";
inline constexpr const char* kGnssSpeedMps = "/samples/gnss_speed_mps";
inline constexpr const char* kSegment = "/samples/segment";
inline constexpr const char* kFixIndex = "/samples/fix_index";
inline constexpr const char* kSplit = "/samples/split";
inline constexpr const char* kGap = "/samples/gap";
inline constexpr const char* kNormalizationMin = "/normalization/min";
inline constexpr const char* kNormalizationMax = "/normalization/max";
inline constexpr const char* kSummary = "/summary";
}  // namespace gnssguard::label_file

namespace gnssguard {

enum SplitId : std::int64_t { kSplitTrain = 0, kSplitValidation = 1, kSplitTest = 2 };

/// The samples of label.h5: one per step (fix i -> fix i+1 of the same segment).
struct LabelSet {
  std::vector<std::string> feature_names;
  Eigen::MatrixXd features;       ///< N x F, raw (not normalised)
  Eigen::VectorXd target_step_m;  ///< Haversine distance from fix i to fix i+1
  Eigen::VectorXd dt_s;
  Eigen::VectorXd can_speed_mps;  ///< kept for baselines whatever the features
  Eigen::VectorXd gnss_speed_mps;
  std::vector<std::int64_t> segment;
  std::vector<std::int64_t> fix_index;
  std::vector<std::int64_t> split;
  std::vector<std::uint8_t> gap;
  Eigen::VectorXd normalization_min;  ///< per feature, on the training split
  Eigen::VectorXd normalization_max;
  std::size_t gap_steps_dropped = 0;

  Eigen::Index size() const { return target_step_m.size(); }
  std::size_t count(SplitId id) const;
};

/// The label settings /summary records, by their manifest names (label.split, label.gap_policy).
struct LabelSettingsRecord {
  std::string split;
  std::string gap_policy;
  double earth_radius_m = 0.0;
};

void write_label_file(const std::filesystem::path& output, const LabelSet& labels,
                      const LabelSettingsRecord& settings, const Provenance& provenance);
/// Reads label.h5 checking every path and shape; errors name the dataset.
LabelSet read_label_file(const std::filesystem::path& path);
/// /summary's split and gap_policy; an empty string for one the file does not record.
LabelSettingsRecord read_label_settings(const std::filesystem::path& path);

}  // namespace gnssguard
