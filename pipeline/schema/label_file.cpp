// label.h5: writing the training table and reading it back.
#include "schema/label_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/units.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"
#include "io/provenance_attributes.hpp"

namespace gnssguard {

using namespace label_file;  // this file is the schema: its paths read unqualified

std::size_t LabelSet::count(SplitId id) const {
  return static_cast<std::size_t>(std::count(split.begin(), split.end(), static_cast<std::int64_t>(id)));
}

void write_label_file(const std::filesystem::path& output, const LabelSet& labels,
                      const LabelSettingsRecord& settings, const Provenance& provenance) {
  Hdf5Writer writer(output);
  const std::string units = units_from_names(labels.feature_names);
  writer.write(kFeatures, labels.features, {units, labels.feature_names, "raw, not normalised"});
  writer.write(kTargetStepM, labels.target_step_m, {"m", {}, "Haversine distance from fix i to fix i+1"});
  writer.write(kDtS, labels.dt_s, {"s", {}, "utc_timestamp step from fix i to fix i+1"});
  writer.write(kCanSpeedMps, labels.can_speed_mps, {"m/s", {}, "CAN speed at fix i (for baselines)"});
  writer.write(kGnssSpeedMps, labels.gnss_speed_mps, {"m/s", {}, "u-blox speed at fix i (for baselines)"});
  writer.write(kSegment, labels.segment, {"1", {}, "segment index in align.h5"});
  writer.write(kFixIndex, labels.fix_index, {"1", {}, "fix index within the segment"});
  writer.write(kSplit, labels.split, {"1", {}, "0 train, 1 validation, 2 test"});
  writer.write(kGap, labels.gap, {"1", {}, "1 where the step is a dropped epoch (gap_policy keep)"});
  writer.write(kNormalizationMin, labels.normalization_min, {units, labels.feature_names, "training split"});
  writer.write(kNormalizationMax, labels.normalization_max, {units, labels.feature_names, "training split"});
  writer.create_group(kSummary);
  writer.set_attribute(kSummary, "samples", static_cast<std::int64_t>(labels.size()));
  writer.set_attribute(kSummary, "train", static_cast<std::int64_t>(labels.count(kSplitTrain)));
  writer.set_attribute(kSummary, "validation", static_cast<std::int64_t>(labels.count(kSplitValidation)));
  writer.set_attribute(kSummary, "test", static_cast<std::int64_t>(labels.count(kSplitTest)));
  writer.set_attribute(kSummary, "gap_steps_dropped", static_cast<std::int64_t>(labels.gap_steps_dropped));
  writer.set_attribute(kSummary, "gap_policy", settings.gap_policy);
  writer.set_attribute(kSummary, "split", settings.split);
  writer.set_attribute(kSummary, "earth_radius_m", settings.earth_radius_m);
  write_provenance(writer, provenance);
  writer.commit();
}

namespace {

// What train, evaluate and detect rely on, checked when the file is read so that the error names
// label.h5 and the dataset rather than the stage setting or computation that would trip over it.
void check_label_values(const std::filesystem::path& path, const LabelSet& labels) {
  for (Eigen::Index r = 0; r < labels.features.rows(); ++r) {
    for (Eigen::Index c = 0; c < labels.features.cols(); ++c) {
      if (!std::isfinite(labels.features(r, c))) {
        throw DataError(
            path.string(), kFeatures,
            fmt::format("row {}, column {} ({}) is not finite: {}", r, c,
                        labels.feature_names[static_cast<std::size_t>(c)], labels.features(r, c)));
      }
    }
  }
  for (Eigen::Index r = 0; r < labels.target_step_m.size(); ++r) {
    if (!std::isfinite(labels.target_step_m[r]))
      throw DataError(path.string(), kTargetStepM,
                      fmt::format("row {} is not finite: {}", r, labels.target_step_m[r]));
  }
  for (std::size_t r = 0; r < labels.split.size(); ++r) {
    const std::int64_t split = labels.split[r];
    if (split != kSplitTrain && split != kSplitValidation && split != kSplitTest)
      throw DataError(path.string(), kSplit,
                      fmt::format("row {} holds {}, not a split (0 train, 1 validation, 2 test)", r, split));
  }
}

}  // namespace

LabelSet read_label_file(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  LabelSet labels;
  labels.features = reader.read_matrix(kFeatures);
  const Eigen::Index count = labels.features.rows();
  labels.feature_names = reader.strings_attribute(kFeatures, "names");
  if (static_cast<Eigen::Index>(labels.feature_names.size()) != labels.features.cols()) {
    throw DataError(
        path.string(), kFeatures,
        fmt::format("{} names for {} columns", labels.feature_names.size(), labels.features.cols()));
  }
  labels.target_step_m = reader.read_vector(kTargetStepM, count);
  labels.dt_s = reader.read_vector(kDtS, count);
  labels.can_speed_mps = reader.read_vector(kCanSpeedMps, count);
  labels.gnss_speed_mps = reader.read_vector(kGnssSpeedMps, count);
  labels.segment = reader.read_int64(kSegment, count);
  labels.fix_index = reader.read_int64(kFixIndex, count);
  labels.split = reader.read_int64(kSplit, count);
  labels.gap = reader.read_uint8(kGap, count);
  labels.normalization_min = reader.read_vector(kNormalizationMin, labels.features.cols());
  labels.normalization_max = reader.read_vector(kNormalizationMax, labels.features.cols());
  labels.gap_steps_dropped =
      static_cast<std::size_t>(reader.integer_attribute(kSummary, "gap_steps_dropped"));
  check_label_values(path, labels);
  return labels;
}

LabelSettingsRecord read_label_settings(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  LabelSettingsRecord settings;
  if (!reader.has(kSummary)) return settings;
  settings.split = reader.optional_string_attribute(kSummary, "split").value_or("");
  settings.gap_policy = reader.optional_string_attribute(kSummary, "gap_policy").value_or("");
  try {
    settings.earth_radius_m = reader.number_attribute(kSummary, "earth_radius_m");
  } catch (const DataError&) {
    settings.earth_radius_m = 0.0;  // not recorded: no radius to report
  }
  return settings;
}

}  // namespace gnssguard
