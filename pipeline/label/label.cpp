// Building the label table (schema/label_file writes and reads label.h5).
#include "label/label.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "core/error.hpp"

namespace gnssguard {
namespace {

const Eigen::VectorXd* feature_column(const AlignedSegment& segment, const std::string& name) {
  if (name == "can_speed_mps") return &segment.can_speed_mps;
  if (name == "steering_deg") return &segment.steering_deg;
  if (name == "accel_forward_mps2") return &segment.accel_forward_mps2;
  if (name == "accel_right_mps2") return &segment.accel_right_mps2;
  if (name == "accel_down_mps2") return &segment.accel_down_mps2;
  if (name == "dt_s") return &segment.dt_s;
  if (name == "gnss_speed_mps") return &segment.gnss_speed_mps;
  if (name == "gyro_down_radps") return segment.has_gyro() ? &segment.gyro_down_radps : nullptr;
  if (name == "gyro_forward_radps") return segment.has_gyro() ? &segment.gyro_forward_radps : nullptr;
  if (name == "gyro_right_radps") return segment.has_gyro() ? &segment.gyro_right_radps : nullptr;
  return nullptr;
}

// The split of each segment whose folder contains one of a split's strings; a segment that matches
// no split, or two, and a split that no segment matches, are ConfigErrors naming the keys.
std::vector<std::int64_t> splits_by_source(const std::vector<std::string>& sources,
                                           const LabelOptions& options, const std::string& manifest_file) {
  const std::array<const std::vector<std::string>*, 3> lists = {
      &options.train_sources, &options.validation_sources, &options.test_sources};
  const std::array<const char*, 3> keys = {"label.train_sources", "label.validation_sources",
                                           "label.test_sources"};
  std::vector<std::int64_t> split_of_segment;
  std::array<std::size_t, 3> segments_in = {0, 0, 0};
  for (const std::string& source : sources) {
    std::int64_t found = -1;
    for (std::size_t k = 0; k < lists.size(); ++k) {
      const bool match = std::any_of(lists[k]->begin(), lists[k]->end(), [&](const std::string& s) {
        return source.find(s) != std::string::npos;
      });
      if (!match) continue;
      if (found >= 0) {
        throw ConfigError(
            manifest_file, keys[k],
            fmt::format("segment {} also matches {}", source, keys[static_cast<std::size_t>(found)]));
      }
      found = static_cast<std::int64_t>(k);
    }
    if (found < 0) {
      throw ConfigError(
          manifest_file, "label.split",
          fmt::format("segment {} matches none of train_sources, validation_sources, test_sources", source));
    }
    ++segments_in[static_cast<std::size_t>(found)];
    split_of_segment.push_back(found);
  }
  for (std::size_t k = 0; k < lists.size(); ++k) {
    if (segments_in[k] == 0) {
      throw ConfigError(manifest_file, keys[k],
                        fmt::format("[{}] matches none of the {} segments: the split would be empty",
                                    fmt::join(*lists[k], ", "), sources.size()));
    }
  }
  return split_of_segment;
}

void assign_splits(LabelSet& labels, const LabelOptions& options, const std::vector<std::string>& sources,
                   const std::string& manifest_file) {
  const auto total = static_cast<std::int64_t>(labels.size());
  labels.split.assign(static_cast<std::size_t>(total), kSplitTest);
  if (options.split == LabelSplit::sources) {
    const std::vector<std::int64_t> split_of_segment = splits_by_source(sources, options, manifest_file);
    for (std::size_t i = 0; i < labels.split.size(); ++i)
      labels.split[i] = split_of_segment[static_cast<std::size_t>(labels.segment[i])];
    for (const SplitId id : {kSplitTrain, kSplitValidation, kSplitTest}) {
      if (labels.count(id) == 0) {
        throw ConfigError(
            manifest_file, "label.split",
            fmt::format("the {} split has segments but no samples", id == kSplitTrain        ? "train"
                                                                    : id == kSplitValidation ? "validation"
                                                                                             : "test"));
      }
    }
    return;
  }
  if (options.split == LabelSplit::segments) {
    const std::int64_t segment_count = labels.segment.empty() ? 0 : labels.segment.back() + 1;
    const auto train_segments =
        static_cast<std::int64_t>(std::llround(options.train_fraction * static_cast<double>(segment_count)));
    const auto validation_segments = static_cast<std::int64_t>(
        std::llround(options.validation_fraction * static_cast<double>(segment_count)));
    if (train_segments < 1 || validation_segments < 1) {
      throw ConfigError(
          manifest_file, "label.split",
          fmt::format(
              "\"segments\" needs at least one training and one validation segment; there are {} segments",
              segment_count));
    }
    for (std::size_t i = 0; i < labels.split.size(); ++i) {
      const std::int64_t segment = labels.segment[i];
      labels.split[i] = segment < train_segments                         ? kSplitTrain
                        : segment < train_segments + validation_segments ? kSplitValidation
                                                                         : kSplitTest;
    }
    return;
  }
  std::int64_t train = options.train_count;
  std::int64_t validation = options.validation_count;
  if (options.split == LabelSplit::fractions) {
    train = static_cast<std::int64_t>(std::floor(options.train_fraction * static_cast<double>(total)));
    validation =
        static_cast<std::int64_t>(std::floor(options.validation_fraction * static_cast<double>(total)));
  } else if (train + validation > total) {
    throw ConfigError(manifest_file, "label.train_count",
                      fmt::format("train_count {} + validation_count {} exceeds the {} samples available",
                                  train, validation, total));
  }
  if (train < 1 || validation < 1) {
    throw ConfigError(manifest_file, "label.split",
                      fmt::format("{} samples give an empty training or validation split", total));
  }
  for (std::int64_t i = 0; i < total; ++i) {
    labels.split[static_cast<std::size_t>(i)] = i < train                ? kSplitTrain
                                                : i < train + validation ? kSplitValidation
                                                                         : kSplitTest;
  }
}

}  // namespace

const std::vector<std::string>& available_feature_names() {
  static const std::vector<std::string> names = {
      "can_speed_mps", "steering_deg",   "accel_forward_mps2", "accel_right_mps2", "accel_down_mps2",
      "dt_s",          "gnss_speed_mps", "gyro_forward_radps", "gyro_right_radps", "gyro_down_radps"};
  return names;
}

namespace {

constexpr std::pair<LabelSplit, const char*> kSplitNames[] = {{LabelSplit::counts, "counts"},
                                                              {LabelSplit::fractions, "fractions"},
                                                              {LabelSplit::segments, "segments"},
                                                              {LabelSplit::sources, "sources"}};
constexpr std::pair<LabelGapPolicy, const char*> kGapPolicyNames[] = {{LabelGapPolicy::drop, "drop"},
                                                                      {LabelGapPolicy::keep, "keep"}};

template <typename Enum, std::size_t N>
std::vector<std::string> names_of(const std::pair<Enum, const char*> (&table)[N]) {
  std::vector<std::string> names;
  for (const auto& [value, name] : table) names.emplace_back(name);
  return names;
}

template <typename Enum, std::size_t N>
Enum value_of(const std::pair<Enum, const char*> (&table)[N], const std::string& name) {
  for (const auto& [value, known] : table) {
    if (name == known) return value;
  }
  throw std::logic_error("a name ManifestSection::string accepted is not in its table");
}

template <typename Enum, std::size_t N>
std::string name_of(const std::pair<Enum, const char*> (&table)[N], Enum value) {
  for (const auto& [known, name] : table) {
    if (value == known) return name;
  }
  throw std::logic_error("an enum value outside its name table");
}

}  // namespace

std::string to_string(LabelSplit split) { return name_of(kSplitNames, split); }
std::string to_string(LabelGapPolicy policy) { return name_of(kGapPolicyNames, policy); }

LabelSettingsRecord LabelOptions::settings_record() const {
  return {to_string(split), to_string(gap_policy), earth_radius_m};
}

LabelOptions LabelOptions::from_manifest(ManifestSection section) {
  LabelOptions options;
  options.features = section.strings("features", options.features, available_feature_names());
  options.earth_radius_m = section.number("earth_radius_m", options.earth_radius_m);
  options.split =
      value_of(kSplitNames, section.string("split", to_string(options.split), names_of(kSplitNames)));
  options.train_count = section.integer("train_count", options.train_count);
  options.validation_count = section.integer("validation_count", options.validation_count);
  options.train_fraction = section.number("train_fraction", options.train_fraction);
  options.validation_fraction = section.number("validation_fraction", options.validation_fraction);
  options.gap_policy = value_of(kGapPolicyNames, section.string("gap_policy", to_string(options.gap_policy),
                                                                names_of(kGapPolicyNames)));
  options.train_sources = section.strings("train_sources", {});
  options.validation_sources = section.strings("validation_sources", {});
  options.test_sources = section.strings("test_sources", {});
  options.validate(section.file(), [&](std::string_view key) { return section.key_name(key); });
  section.finish();
  return options;
}

void LabelOptions::validate(const std::string& manifest_file,
                            const std::function<std::string(std::string_view)>& key_name) const {
  auto fail = [&](const char* key, const std::string& reason) {
    throw ConfigError(manifest_file, key_name ? key_name(key) : fmt::format("label.{}", key), reason);
  };
  if (features.empty()) fail("features", "needs at least one feature");
  for (const std::string& name : features) {
    const auto& available = available_feature_names();
    if (std::find(available.begin(), available.end(), name) == available.end()) {
      fail("features", fmt::format("\"{}\" is not one of {}", name, fmt::join(available, ", ")));
    }
  }
  if (!(earth_radius_m >= 6.0e6 && earth_radius_m <= 6.5e6)) {
    fail("earth_radius_m", fmt::format("{} is outside [6000000, 6500000]", earth_radius_m));
  }
  if (train_count < 1) fail("train_count", fmt::format("{} is below 1", train_count));
  if (validation_count < 1) fail("validation_count", fmt::format("{} is below 1", validation_count));
  if (!(train_fraction >= 0.0 && train_fraction <= 1.0)) {
    fail("train_fraction", fmt::format("{} is outside [0, 1]", train_fraction));
  }
  if (!(validation_fraction >= 0.0 && validation_fraction <= 1.0)) {
    fail("validation_fraction", fmt::format("{} is outside [0, 1]", validation_fraction));
  }
  if (train_fraction + validation_fraction > 1.0 + 1e-12) {
    fail("validation_fraction", fmt::format("train_fraction + validation_fraction = {} exceeds 1",
                                            train_fraction + validation_fraction));
  }
  const bool has_sources = !train_sources.empty() || !validation_sources.empty() || !test_sources.empty();
  if (split == LabelSplit::sources) {
    for (const auto& [key, list] :
         {std::pair{"train_sources", &train_sources}, std::pair{"validation_sources", &validation_sources},
          std::pair{"test_sources", &test_sources}}) {
      if (list->empty()) fail(key, "split = \"sources\" needs a non-empty list");
    }
  } else if (has_sources) {
    fail("split", "the *_sources keys need split = \"sources\"");
  }
}

Eigen::MatrixXd feature_matrix(const AlignedSegment& segment, const std::vector<std::string>& names,
                               const std::string& manifest_file) {
  Eigen::MatrixXd features(segment.fix_count(), static_cast<Eigen::Index>(names.size()));
  for (std::size_t c = 0; c < names.size(); ++c) {
    const Eigen::VectorXd* column = feature_column(segment, names[c]);
    if (!column) {
      throw ConfigError(
          manifest_file, "label.features",
          fmt::format("feature \"{}\" is not available in {}: it has no gyro", names[c], segment.source));
    }
    features.col(static_cast<Eigen::Index>(c)) = *column;
  }
  return features;
}

LabelBuilder::LabelBuilder(LabelOptions options, std::string manifest_file)
    : options_(std::move(options)), manifest_file_(std::move(manifest_file)) {
  labels_.feature_names = options_.features;
}

void LabelBuilder::add_segment(const AlignedSegment& segment) {
  const Eigen::MatrixXd features = feature_matrix(segment, options_.features, manifest_file_);
  for (Eigen::Index i = 0; i + 1 < segment.fix_count(); ++i) {
    const bool gap = segment.gap[static_cast<std::size_t>(i)] != 0;
    if (gap && options_.gap_policy == LabelGapPolicy::drop) {
      ++labels_.gap_steps_dropped;
      continue;
    }
    for (Eigen::Index c = 0; c < features.cols(); ++c) feature_values_.push_back(features(i, c));
    target_step_m_.push_back(haversine_distance_m(segment.lat_deg[i], segment.lon_deg[i],
                                                  segment.lat_deg[i + 1], segment.lon_deg[i + 1],
                                                  options_.earth_radius_m));
    dt_s_.push_back(segment.dt_s[i]);
    can_speed_mps_.push_back(segment.can_speed_mps[i]);
    gnss_speed_mps_.push_back(segment.gnss_speed_mps[i]);
    labels_.segment.push_back(segments_added_);
    labels_.fix_index.push_back(i);
    labels_.gap.push_back(gap ? 1 : 0);
  }
  ++segments_added_;
  segment_sources_.push_back(segment.source);
}

LabelSet LabelBuilder::finish() && {
  LabelSet labels = std::move(labels_);
  const auto count = static_cast<Eigen::Index>(target_step_m_.size());
  const auto feature_count = static_cast<Eigen::Index>(options_.features.size());
  // Each buffer is released as soon as it is copied, so the peak stays near one copy of the table.
  const auto take_column = [count](std::vector<double>& buffer) {
    Eigen::VectorXd column = Eigen::Map<const Eigen::VectorXd>(buffer.data(), count);
    std::vector<double>().swap(buffer);
    return column;
  };
  labels.features = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      feature_values_.data(), count, feature_count);
  std::vector<double>().swap(feature_values_);
  labels.target_step_m = take_column(target_step_m_);
  labels.dt_s = take_column(dt_s_);
  labels.can_speed_mps = take_column(can_speed_mps_);
  labels.gnss_speed_mps = take_column(gnss_speed_mps_);
  assign_splits(labels, options_, segment_sources_, manifest_file_);

  labels.normalization_min =
      Eigen::VectorXd::Constant(feature_count, std::numeric_limits<double>::infinity());
  labels.normalization_max =
      Eigen::VectorXd::Constant(feature_count, -std::numeric_limits<double>::infinity());
  for (Eigen::Index r = 0; r < count; ++r) {
    if (labels.split[static_cast<std::size_t>(r)] != kSplitTrain) continue;
    labels.normalization_min = labels.normalization_min.cwiseMin(labels.features.row(r).transpose());
    labels.normalization_max = labels.normalization_max.cwiseMax(labels.features.row(r).transpose());
  }
  return labels;
}

LabelSet make_labels(const std::vector<AlignedSegment>& segments, const LabelOptions& options,
                     const std::string& manifest_file) {
  LabelBuilder builder(options, manifest_file);
  for (const AlignedSegment& segment : segments) builder.add_segment(segment);
  return std::move(builder).finish();
}

}  // namespace gnssguard
