// The byte format of the HDF5 schema fuzzer, shared by the target (bytes -> HDF5 file) and the seed
// encoder (real gnssguard file -> bytes). libhdf5 1.10 is not robust to arbitrary file bytes (a
// corrupted superblock or B-tree can crash the library itself, outside gnssguard's control), so
// the fuzzer does not feed it raw bytes: it builds well-formed HDF5 files whose *structure* the
// bytes choose -- which groups, datasets and attributes exist, their names, types, ranks, shapes
// and values -- and hands them to the readers the stages use. That is the input a user can really
// give: a file from another stage, an older schema, a hand-made or h5py-written file.
//
// Format, consumed front to back (a missing byte reads as 0):
//   reader        1 byte  % kReaderCount: which stage reader opens the file
//   then records until the bytes run out:
//     kind        1 byte  % 3: 0 group, 1 dataset, 2 attribute
//     path        1 byte depth (% 4 + 1), then one name byte per level (index into names())
//     dataset:    type (% kTypeCount), rank (% 4, 0 = scalar), one extent byte per dimension
//                 (% 17), then one value byte per element (see value_of)
//   a path level naming "" stays where it is, so a path of only "" is the root group "/".
//     attribute:  name byte, type (% kTypeCount), count (% 5, 0 = scalar), one value byte each
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace gnssguard::fuzz {

enum Reader : std::uint8_t { kReadLabel, kReadAligned, kReadIngest, kReadProvenance, kReaderCount };
enum RecordKind : std::uint8_t { kGroup, kDataset, kAttribute };
enum ElementType : std::uint8_t {
  kFloat64,
  kFloat32,
  kInt64,
  kInt32,
  kUint8,
  kVariableString,
  kFixedString,
  kTypeCount
};

constexpr int kMaxExtent = 16;
constexpr std::uint8_t kAscendingValueByte = 26;  ///< value_of(26, i) = i: a strictly increasing series

/// Names of groups, datasets, attributes and string values in gnssguard's HDF5 schema
/// (docs/hdf5-schema.md), so that random bytes mostly land on names the readers look for.
inline const std::vector<std::string>& names() {
  static const std::vector<std::string> vocabulary = {"segments",
                                                      "0",
                                                      "1",
                                                      "10",
                                                      "samples",
                                                      "features",
                                                      "target_step_m",
                                                      "dt_s",
                                                      "can_speed_mps",
                                                      "gnss_speed_mps",
                                                      "segment",
                                                      "fix_index",
                                                      "split",
                                                      "gap",
                                                      "normalization",
                                                      "min",
                                                      "max",
                                                      "summary",
                                                      "gnss_ublox",
                                                      "can_speed",
                                                      "can_steering",
                                                      "imu_accelerometer",
                                                      "imu_gyro",
                                                      "can_wheel_speed",
                                                      "global_pose",
                                                      "t_boot_s",
                                                      "value",
                                                      "gps_time_s",
                                                      "position_ecef_m",
                                                      "velocity_ecef_mps",
                                                      "t_utc_s",
                                                      "lat_deg",
                                                      "lon_deg",
                                                      "bearing_deg",
                                                      "steering_deg",
                                                      "accel_forward_mps2",
                                                      "accel_right_mps2",
                                                      "accel_down_mps2",
                                                      "gyro_forward_radps",
                                                      "gyro_right_radps",
                                                      "gyro_down_radps",
                                                      "names",
                                                      "units",
                                                      "source",
                                                      "stage",
                                                      "gnssguard_version",
                                                      "git_commit",
                                                      "settings",
                                                      "settings_sha256",
                                                      "seed",
                                                      "input_paths",
                                                      "input_sha256",
                                                      "created_utc",
                                                      "gap_steps_dropped",
                                                      "segments_ingested",
                                                      "fixes_in",
                                                      "ingest",
                                                      "align",
                                                      "label",
                                                      "m",
                                                      "s",
                                                      "1",
                                                      "",
                                                      "speed_mps",
                                                      "steering_deg"};
  return vocabulary;
}

/// Element `index` of a numeric dataset or attribute from its value byte: bytes below 16 pick a
/// value that breaks naive code (NaN, infinities, huge, -0, 2^53), the rest a linear series
/// (byte 26 is the index itself: strictly increasing times).
inline double value_of(std::uint8_t byte, std::size_t index) {
  static const double specials[16] = {0.0,
                                      1.0,
                                      -1.0,
                                      0.5,
                                      std::numeric_limits<double>::quiet_NaN(),
                                      std::numeric_limits<double>::infinity(),
                                      -std::numeric_limits<double>::infinity(),
                                      1e300,
                                      -1e300,
                                      90.0,
                                      -90.0,
                                      180.0,
                                      1e-300,
                                      9007199254740992.0,
                                      -0.0,
                                      100.0};
  if (byte < 16) return specials[byte];
  return static_cast<double>(index) * (static_cast<double>(byte) - 16.0) * 0.1;
}

}  // namespace gnssguard::fuzz
