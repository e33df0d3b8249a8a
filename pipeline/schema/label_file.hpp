// label.h5 (label): its dataset paths. The reader and writer are label/label's read_label_file and
// write_label_file, which use these; layout in docs/hdf5-schema.md.
#pragma once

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
