// label: the paper's training table. One sample per step (fix i -> fix i+1 of the same segment):
// features at fix i, target the Haversine distance to fix i+1 (the paper's equation 1), a split,
// and min-max normalisation fitted on the training split only. label.h5 is schema/label_file's.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/manifest.hpp"
#include "geo/haversine.hpp"
#include "schema/aligned_segment.hpp"
#include "schema/label_file.hpp"

namespace gnssguard {

/// How samples go to the train, validation and test splits (label.split).
enum class LabelSplit {
  counts,     ///< chronological, train_count then validation_count, the rest test (the paper: 4500/1487)
  fractions,  ///< chronological by train_fraction and validation_fraction
  segments,   ///< whole segments to each split by the fractions
  sources,    ///< whole segments by folder: the split one of whose *_sources strings its path contains
};

/// What becomes of a gap step (a dropped epoch between its fixes) (label.gap_policy).
enum class LabelGapPolicy {
  drop,  ///< leaves the samples (paper-faithful: its model cannot know dt), counted
  keep,  ///< kept and flagged in /samples/gap
};

/// The manifest names ("counts", "keep", ...), as label.h5's /summary records them.
std::string to_string(LabelSplit split);
std::string to_string(LabelGapPolicy policy);

/// Settings of the label stage ([label]).
struct LabelOptions {
  /// Feature columns by name; the paper's three by default. See available_feature_names().
  std::vector<std::string> features = {"can_speed_mps", "steering_deg", "accel_forward_mps2"};
  double earth_radius_m = kMeanEarthRadiusM;
  LabelSplit split = LabelSplit::fractions;
  std::int64_t train_count = 4500;
  std::int64_t validation_count = 1487;
  double train_fraction = 0.6;
  double validation_fraction = 0.2;
  std::vector<std::string> train_sources, validation_sources, test_sources;
  LabelGapPolicy gap_policy = LabelGapPolicy::drop;

  /// Reads [label] and validates it; unknown keys and names are ConfigErrors naming the key.
  static LabelOptions from_manifest(ManifestSection section);
  /// Throws ConfigError naming `manifest_file`, key_name(key) (the manifest key; "label.<key>" when no
  /// key_name is given), the value and the constraint.
  void validate(const std::string& manifest_file,
                const std::function<std::string(std::string_view key)>& key_name = {}) const;
  /// The settings label.h5's /summary records.
  LabelSettingsRecord settings_record() const;
};

const std::vector<std::string>& available_feature_names();

/// The named feature columns at every fix of one segment (F columns); a feature the segment lacks
/// (gyro) is a ConfigError naming label.features.
Eigen::MatrixXd feature_matrix(const AlignedSegment& segment, const std::vector<std::string>& names,
                               const std::string& manifest_file);

/// Builds the table one aligned segment at a time, so the stage holds the samples and never every
/// segment (2019 comma2k19 segments are about 270 MB aligned, 90 MB as samples). Segment indices
/// count the segments added. Bad settings for the data (more samples asked than there are, an
/// unknown feature, a missing gyro) are ConfigErrors naming the key.
class LabelBuilder {
 public:
  LabelBuilder(LabelOptions options, std::string manifest_file);
  void add_segment(const AlignedSegment& segment);
  /// Splits and normalisation need every sample, so they are computed here.
  LabelSet finish() &&;

 private:
  LabelOptions options_;
  std::string manifest_file_;
  LabelSet labels_;
  std::vector<double> feature_values_;  // row-major N x F, copied into labels_.features at the end
  std::vector<double> target_step_m_, dt_s_, can_speed_mps_, gnss_speed_mps_;
  std::int64_t segments_added_ = 0;
  std::vector<std::string> segment_sources_;  // folder of each segment added, for split = "sources"
};

/// The whole table from a list of aligned segments (a LabelBuilder over them).
LabelSet make_labels(const std::vector<AlignedSegment>& segments, const LabelOptions& options,
                     const std::string& manifest_file);

}  // namespace gnssguard
