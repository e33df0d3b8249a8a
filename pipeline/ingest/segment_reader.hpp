// Finding comma2k19 segments under a folder and reading one segment's streams with every check
// the issue asks for: matching lengths, strictly increasing time, finite values, non-empty streams.
#pragma once

#include <filesystem>
#include <vector>

#include "schema/segment_streams.hpp"

namespace gnssguard {

/// Every segment folder at or below `root` (a dataset root, a chunk, a route or one segment): a
/// folder holding processed_log/GNSS/live_gnss_ublox. Works for route folders renamed with '_' for
/// '|'. Sorted by route name, then by segment number as an integer. Missing root: DataError.
std::vector<std::filesystem::path> find_segments(const std::filesystem::path& root);

/// Reads and checks one segment. Required: live_gnss_ublox, CAN speed and steering_angle, IMU
/// accelerometer. Optional: IMU gyro, CAN wheel_speed, global_pose (absent: left empty; present
/// but broken: DataError). Every error names the file and what is wrong.
SegmentStreams read_segment(const std::filesystem::path& segment_dir);

}  // namespace gnssguard
