// Reading one comma2k19 segment from its .npy files, checking each stream on the way in.
#include "ingest/segment_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "io/npy.hpp"
#include "signal/interpolate.hpp"

namespace gnssguard {
namespace fs = std::filesystem;
namespace {

constexpr double kSecondsPerGpsWeek = 604800.0;

/// Every stream holds numbers; an S<n> (bytes) array is a wrong file, named here rather than
/// failing later in a conversion that does not know the file.
NpyArray read_numeric_npy(const fs::path& path) {
  NpyArray array = read_npy(path);
  if (array.dtype == NpyDtype::kBytes) {
    throw DataError(path.string(), "", fmt::format("expected numbers, found dtype {}", npy_descr(array)));
  }
  return array;
}

/// A time vector may be stored as (N,) or (N,1).
Eigen::VectorXd read_time_vector(const fs::path& path) {
  const NpyArray array = read_numeric_npy(path);
  if (array.shape.size() == 2 && array.cols() != 1) {
    throw DataError(path.string(), "",
                    fmt::format("expected a time vector, found shape {}", npy_shape_string(array.shape)));
  }
  return npy_column(array, 0);
}

void check_finite(const fs::path& path, const Eigen::MatrixXd& values) {
  for (Eigen::Index row = 0; row < values.rows(); ++row) {
    for (Eigen::Index col = 0; col < values.cols(); ++col) {
      if (!std::isfinite(values(row, col))) {
        throw DataError(path.string(), "",
                        fmt::format("non-finite value {} at row {}, column {}", values(row, col), row, col));
      }
    }
  }
}

void check_strictly_increasing(const fs::path& path, const Eigen::VectorXd& t, const char* what) {
  const Eigen::Index i = first_non_increasing_index(t);
  if (i > 0) {
    throw DataError(
        path.string(), "",
        fmt::format("{} not strictly increasing: row {} is {} after {}", what, i, t[i], t[i - 1]));
  }
}

/// Reads stream folder `dir` (files `t` and `value`), requiring `columns.size()` value columns.
SensorStream read_stream(const fs::path& dir, const std::vector<std::string>& columns) {
  std::error_code error;
  if (!fs::is_directory(dir, error)) throw DataError(dir.string(), "", "missing stream folder");
  SensorStream stream;
  stream.columns = columns;
  stream.t_boot_s = read_time_vector(dir / "t");
  const fs::path value_path = dir / "value";
  const NpyArray value = read_numeric_npy(value_path);
  if (value.cols() != columns.size()) {
    throw DataError(
        value_path.string(), "",
        fmt::format("expected {} column(s), found shape {}", columns.size(), npy_shape_string(value.shape)));
  }
  if (value.rows() != static_cast<std::size_t>(stream.t_boot_s.size())) {
    throw DataError(value_path.string(), "",
                    fmt::format("{} rows but {} has {} times", value.rows(), (dir / "t").string(),
                                stream.t_boot_s.size()));
  }
  if (value.rows() == 0) throw DataError(value_path.string(), "", "empty stream");
  stream.value = npy_to_matrix(value);
  check_finite(dir / "t", stream.t_boot_s);
  check_strictly_increasing(dir / "t", stream.t_boot_s, "time");
  check_finite(value_path, stream.value);
  return stream;
}

std::optional<SensorStream> read_optional_stream(const fs::path& dir,
                                                 const std::vector<std::string>& columns) {
  std::error_code error;
  if (!fs::exists(dir, error)) return std::nullopt;
  return read_stream(dir, columns);
}

void check_gnss_ranges(const fs::path& dir, const SensorStream& gnss) {
  const fs::path path = dir / "value";
  for (Eigen::Index row = 0; row < gnss.size(); ++row) {
    const double lat = gnss.value(row, kGnssLat);
    const double lon = gnss.value(row, kGnssLon);
    if (lat < -90.0 || lat > 90.0 || lon < -180.0 || lon > 180.0) {
      throw DataError(path.string(), "",
                      fmt::format("latitude/longitude out of range at row {}: {}, {}", row, lat, lon));
    }
  }
  check_strictly_increasing(path, gnss.value.col(kGnssUtcMs), "utc_timestamp (column 3)");
}

std::optional<GlobalPose> read_global_pose(const fs::path& dir) {
  std::error_code error;
  if (!fs::is_directory(dir, error)) return std::nullopt;
  GlobalPose pose;
  pose.t_boot_s = read_time_vector(dir / "frame_times");
  // frame_gps_times is (N, 2): GPS week and time of week; one continuous GPS time is simpler downstream.
  const NpyArray gps_times = read_numeric_npy(dir / "frame_gps_times");
  if (gps_times.cols() == 2) {
    pose.gps_time_s = npy_column(gps_times, 0) * kSecondsPerGpsWeek + npy_column(gps_times, 1);
  } else {
    pose.gps_time_s = read_time_vector(dir / "frame_gps_times");
  }
  const auto read_xyz = [&](const char* name) {
    const NpyArray array = read_numeric_npy(dir / name);
    if (array.cols() != 3 || array.rows() != static_cast<std::size_t>(pose.t_boot_s.size())) {
      throw DataError((dir / name).string(), "",
                      fmt::format("expected shape ({}, 3), found {}", pose.t_boot_s.size(),
                                  npy_shape_string(array.shape)));
    }
    Eigen::MatrixXd values = npy_to_matrix(array);
    check_finite(dir / name, values);
    return values;
  };
  pose.position_ecef_m = read_xyz("frame_positions");
  pose.velocity_ecef_mps = read_xyz("frame_velocities");
  if (pose.gps_time_s.size() != pose.t_boot_s.size()) {
    throw DataError(
        (dir / "frame_gps_times").string(), "",
        fmt::format("{} rows but frame_times has {}", pose.gps_time_s.size(), pose.t_boot_s.size()));
  }
  check_strictly_increasing(dir / "frame_times", pose.t_boot_s, "time");
  return pose;
}

/// Sort key: route folder name, then segment number (as an integer when it is one).
std::pair<std::string, long long> segment_order(const fs::path& segment) {
  const std::string name = segment.filename().string();
  const bool numeric =
      !name.empty() && std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; });
  return {segment.parent_path().string(), numeric && name.size() < 18 ? std::stoll(name) : -1};
}

}  // namespace

std::vector<fs::path> find_segments(const fs::path& root) {
  std::error_code error;
  if (!fs::is_directory(root, error)) throw DataError(root.string(), "", "data root is not a folder");
  std::vector<fs::path> segments;
  auto is_segment = [](const fs::path& dir) {
    std::error_code ignored;
    return fs::is_directory(dir / "processed_log" / "GNSS" / "live_gnss_ublox", ignored);
  };
  if (is_segment(root)) return {root};
  for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied, error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
    if (!it->is_directory(error)) continue;
    if (it->path().filename() == "processed_log" || it->path().filename() == "global_pose") {
      it.disable_recursion_pending();
      continue;
    }
    if (is_segment(it->path())) {
      segments.push_back(it->path());
      it.disable_recursion_pending();
    }
  }
  std::sort(segments.begin(), segments.end(), [](const fs::path& a, const fs::path& b) {
    const auto key_a = segment_order(a);
    const auto key_b = segment_order(b);
    return key_a != key_b ? key_a < key_b : a < b;
  });
  return segments;
}

SegmentStreams read_segment(const fs::path& segment_dir) {
  const fs::path log = segment_dir / "processed_log";
  SegmentStreams streams;
  streams.source = segment_dir.string();
  streams.gnss_ublox = read_stream(log / "GNSS" / "live_gnss_ublox", gnss_ublox_columns());
  check_gnss_ranges(log / "GNSS" / "live_gnss_ublox", streams.gnss_ublox);
  streams.can_speed = read_stream(log / "CAN" / "speed", {"speed_mps"});
  streams.can_steering = read_stream(log / "CAN" / "steering_angle", {"steering_deg"});
  streams.accelerometer = read_stream(log / "IMU" / "accelerometer",
                                      {"accel_forward_mps2", "accel_right_mps2", "accel_down_mps2"});
  streams.gyro = read_optional_stream(log / "IMU" / "gyro",
                                      {"gyro_forward_radps", "gyro_right_radps", "gyro_down_radps"});
  streams.wheel_speed = read_optional_stream(
      log / "CAN" / "wheel_speed",
      {"wheel_front_left_mps", "wheel_front_right_mps", "wheel_rear_left_mps", "wheel_rear_right_mps"});
  streams.global_pose = read_global_pose(segment_dir / "global_pose");
  return streams;
}

}  // namespace gnssguard
