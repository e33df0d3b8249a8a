// Public drives from the library's readers: ingest's segment reader then align (a segment folder),
// or align's file reader (an align.h5).
#include "gnssguard/drive.hpp"

#include <Eigen/Core>

#include "align/align.hpp"
#include "api/drive_conversion.hpp"
#include "ingest/segment_reader.hpp"

namespace gnssguard::api {
namespace {

std::vector<double> to_vector(const Eigen::VectorXd& values) {
  return {values.data(), values.data() + values.size()};
}

Eigen::VectorXd to_eigen(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

}  // namespace

Drive from_library(const AlignedSegment& segment) {
  Drive drive;
  drive.source = segment.source;
  drive.t_boot_s = to_vector(segment.t_boot_s);
  drive.dt_s = to_vector(segment.dt_s);
  drive.lat_deg = to_vector(segment.lat_deg);
  drive.lon_deg = to_vector(segment.lon_deg);
  drive.can_speed_mps = to_vector(segment.can_speed_mps);
  drive.steering_deg = to_vector(segment.steering_deg);
  drive.gyro_down_radps = to_vector(segment.gyro_down_radps);
  drive.gap = segment.gap;
  return drive;
}

DetectorInput to_detector_input(const Drive& drive) {
  AlignedSegment sensors;
  sensors.source = drive.source;
  sensors.t_boot_s = to_eigen(drive.t_boot_s);
  sensors.dt_s = to_eigen(drive.dt_s);
  sensors.lat_deg = to_eigen(drive.lat_deg);
  sensors.lon_deg = to_eigen(drive.lon_deg);
  sensors.can_speed_mps = to_eigen(drive.can_speed_mps);
  sensors.steering_deg = to_eigen(drive.steering_deg);
  sensors.gyro_down_radps = to_eigen(drive.gyro_down_radps);
  sensors.gap = drive.gap;
  return make_detector_input(sensors, sensors.lat_deg, sensors.lon_deg, Eigen::VectorXd());
}

Drive read_segment_drive(const std::filesystem::path& segment_dir) {
  AlignedSegmentSummary summary;
  return from_library(align_segment(read_segment(segment_dir), AlignOptions{}, summary));
}

std::vector<Drive> read_align_file(const std::filesystem::path& align_h5) {
  std::vector<Drive> drives;
  for_each_aligned_segment(align_h5,
                           [&](const AlignedSegment& segment) { drives.push_back(from_library(segment)); });
  return drives;
}

}  // namespace gnssguard::api
