// ingest.h5: writing the segments' streams and /summary, and reading the segments back.
#include "schema/ingest_file.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/units.hpp"
#include "io/provenance_attributes.hpp"

namespace gnssguard {

using namespace ingest_file;  // this file is the schema: its paths read unqualified

namespace {

// The streams of a segment group, by dataset name.
constexpr const char* kGnssUblox = "/gnss_ublox";
constexpr const char* kCanSpeed = "/can_speed";
constexpr const char* kCanSteering = "/can_steering";
constexpr const char* kImuAccelerometer = "/imu_accelerometer";
constexpr const char* kImuGyro = "/imu_gyro";
constexpr const char* kCanWheelSpeed = "/can_wheel_speed";
constexpr const char* kGlobalPose = "/global_pose";
constexpr const char* kTBootS = "/t_boot_s";
constexpr const char* kValue = "/value";

void write_stream(Hdf5Writer& writer, const std::string& group, const SensorStream& stream) {
  writer.write(group + kTBootS, stream.t_boot_s, {"s", {}, "sample time on the device boot clock"});
  writer.write(group + kValue, stream.value, {units_from_names(stream.columns), stream.columns, ""});
}

SensorStream read_stream(const Hdf5Reader& reader, const std::string& group) {
  SensorStream stream;
  stream.t_boot_s = reader.read_vector(group + kTBootS);
  stream.value = reader.read_matrix(group + kValue);
  stream.columns = reader.strings_attribute(group + kValue, "names");
  if (stream.value.rows() != stream.t_boot_s.size()) {
    throw DataError(reader.path().string(), group + kValue,
                    fmt::format("{} rows but t_boot_s has {}", stream.value.rows(), stream.t_boot_s.size()));
  }
  return stream;
}

void write_segment_streams(Hdf5Writer& writer, const std::string& group, const SegmentStreams& streams) {
  writer.create_group(group);
  writer.set_attribute(group, "source", streams.source);
  write_stream(writer, group + kGnssUblox, streams.gnss_ublox);
  write_stream(writer, group + kCanSpeed, streams.can_speed);
  write_stream(writer, group + kCanSteering, streams.can_steering);
  write_stream(writer, group + kImuAccelerometer, streams.accelerometer);
  if (streams.gyro) write_stream(writer, group + kImuGyro, *streams.gyro);
  if (streams.wheel_speed) write_stream(writer, group + kCanWheelSpeed, *streams.wheel_speed);
  if (streams.global_pose) {
    const GlobalPose& pose = *streams.global_pose;
    const std::string pose_group = group + kGlobalPose;
    writer.write(pose_group + kTBootS, pose.t_boot_s, {"s", {}, "frame_times"});
    writer.write(pose_group + "/gps_time_s", pose.gps_time_s, {"s", {}, "frame_gps_times"});
    writer.write(pose_group + "/position_ecef_m", pose.position_ecef_m, {"m", {"x_m", "y_m", "z_m"}, "ECEF"});
    writer.write(pose_group + "/velocity_ecef_mps", pose.velocity_ecef_mps,
                 {"m/s", {"x_mps", "y_mps", "z_mps"}, "ECEF"});
  }
}

SegmentStreams read_segment_streams(const Hdf5Reader& reader, const std::string& group) {
  SegmentStreams streams;
  streams.source = reader.string_attribute(group, "source");
  streams.gnss_ublox = read_stream(reader, group + kGnssUblox);
  if (streams.gnss_ublox.value.cols() != static_cast<Eigen::Index>(gnss_ublox_columns().size())) {
    throw DataError(reader.path().string(), group + kGnssUblox + kValue,
                    fmt::format("expected {} columns, found {}", gnss_ublox_columns().size(),
                                streams.gnss_ublox.value.cols()));
  }
  streams.can_speed = read_stream(reader, group + kCanSpeed);
  streams.can_steering = read_stream(reader, group + kCanSteering);
  streams.accelerometer = read_stream(reader, group + kImuAccelerometer);
  if (reader.has(group + kImuGyro)) streams.gyro = read_stream(reader, group + kImuGyro);
  if (reader.has(group + kCanWheelSpeed)) streams.wheel_speed = read_stream(reader, group + kCanWheelSpeed);
  if (reader.has(group + kGlobalPose)) {
    const std::string pose_group = group + kGlobalPose;
    GlobalPose pose;
    pose.t_boot_s = reader.read_vector(pose_group + kTBootS);
    pose.gps_time_s = reader.read_vector(pose_group + "/gps_time_s", pose.t_boot_s.size());
    pose.position_ecef_m = reader.read_matrix(pose_group + "/position_ecef_m", 3);
    pose.velocity_ecef_mps = reader.read_matrix(pose_group + "/velocity_ecef_mps", 3);
    streams.global_pose = std::move(pose);
  }
  return streams;
}

}  // namespace

std::string ingest_file::segment_group(const std::string& name) {
  return std::string(kSegments) + "/" + name;
}

const std::vector<std::string>& gnss_ublox_columns() {
  static const std::vector<std::string> columns = {"lat_deg",          "lon_deg",    "speed_mps",
                                                   "utc_timestamp_ms", "altitude_m", "bearing_deg"};
  return columns;
}

IngestFileWriter::IngestFileWriter(const std::filesystem::path& output) : writer_(output) {}

void IngestFileWriter::write_segment(std::size_t k, const SegmentStreams& streams) {
  write_segment_streams(writer_, segment_group(std::to_string(k)), streams);
  writer_.release_cached_metadata();
}

void IngestFileWriter::finish(const IngestSummary& summary, const Provenance& provenance) {
  writer_.create_group(kSummary);
  writer_.set_attribute(kSummary, "segments_found", static_cast<std::int64_t>(summary.segments_found));
  writer_.set_attribute(kSummary, "segments_ingested", static_cast<std::int64_t>(summary.segments_ingested));
  writer_.set_attribute(kSummary, "segments_skipped", static_cast<std::int64_t>(summary.skipped.size()));
  writer_.write(kSkippedSegments, summary.skipped, {"1", {}, "segment: reason, for each skipped segment"});
  write_provenance(writer_, provenance);
  writer_.commit();
}

IngestFileReader::IngestFileReader(const std::filesystem::path& path)
    : reader_(path), segment_names_(reader_.members(kSegments)) {}

SegmentStreams IngestFileReader::read_segment(const std::string& name) {
  reader_.release_cached_metadata();
  return read_segment_streams(reader_, segment_group(name));
}

}  // namespace gnssguard
