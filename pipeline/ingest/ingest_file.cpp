// Writing and reading ingest.h5, and the ingest stage itself.
#include "ingest/ingest_file.hpp"

#include <fmt/format.h>

#include <optional>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/units.hpp"
#include "ingest/segment_reader.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"
#include "io/provenance_attributes.hpp"
#include "schema/ingest_file.hpp"

namespace gnssguard {
namespace {

void write_stream(Hdf5Writer& writer, const std::string& group, const SensorStream& stream) {
  writer.write(group + "/t_boot_s", stream.t_boot_s, {"s", {}, "sample time on the device boot clock"});
  writer.write(group + "/value", stream.value, {units_from_names(stream.columns), stream.columns, ""});
}

SensorStream read_stream(const Hdf5Reader& reader, const std::string& group) {
  SensorStream stream;
  stream.t_boot_s = reader.read_vector(group + "/t_boot_s");
  stream.value = reader.read_matrix(group + "/value");
  stream.columns = reader.strings_attribute(group + "/value", "names");
  if (stream.value.rows() != stream.t_boot_s.size()) {
    throw DataError(reader.path().string(), group + "/value",
                    fmt::format("{} rows but t_boot_s has {}", stream.value.rows(), stream.t_boot_s.size()));
  }
  return stream;
}

}  // namespace

void write_segment_streams(Hdf5Writer& writer, const std::string& group, const SegmentStreams& streams) {
  writer.create_group(group);
  writer.set_attribute(group, "source", streams.source);
  write_stream(writer, group + "/gnss_ublox", streams.gnss_ublox);
  write_stream(writer, group + "/can_speed", streams.can_speed);
  write_stream(writer, group + "/can_steering", streams.can_steering);
  write_stream(writer, group + "/imu_accelerometer", streams.accelerometer);
  if (streams.gyro) write_stream(writer, group + "/imu_gyro", *streams.gyro);
  if (streams.wheel_speed) write_stream(writer, group + "/can_wheel_speed", *streams.wheel_speed);
  if (streams.global_pose) {
    const GlobalPose& pose = *streams.global_pose;
    writer.write(group + "/global_pose/t_boot_s", pose.t_boot_s, {"s", {}, "frame_times"});
    writer.write(group + "/global_pose/gps_time_s", pose.gps_time_s, {"s", {}, "frame_gps_times"});
    writer.write(group + "/global_pose/position_ecef_m", pose.position_ecef_m, {"m", {"x_m", "y_m", "z_m"}, "ECEF"});
    writer.write(group + "/global_pose/velocity_ecef_mps", pose.velocity_ecef_mps, {"m/s", {"x_mps", "y_mps", "z_mps"}, "ECEF"});
  }
}

SegmentStreams read_segment_streams(const Hdf5Reader& reader, const std::string& group) {
  SegmentStreams streams;
  streams.source = reader.string_attribute(group, "source");
  streams.gnss_ublox = read_stream(reader, group + "/gnss_ublox");
  if (streams.gnss_ublox.value.cols() != static_cast<Eigen::Index>(gnss_ublox_columns().size())) {
    throw DataError(reader.path().string(), group + "/gnss_ublox/value",
                    fmt::format("expected {} columns, found {}", gnss_ublox_columns().size(), streams.gnss_ublox.value.cols()));
  }
  streams.can_speed = read_stream(reader, group + "/can_speed");
  streams.can_steering = read_stream(reader, group + "/can_steering");
  streams.accelerometer = read_stream(reader, group + "/imu_accelerometer");
  if (reader.has(group + "/imu_gyro")) streams.gyro = read_stream(reader, group + "/imu_gyro");
  if (reader.has(group + "/can_wheel_speed")) streams.wheel_speed = read_stream(reader, group + "/can_wheel_speed");
  if (reader.has(group + "/global_pose")) {
    GlobalPose pose;
    pose.t_boot_s = reader.read_vector(group + "/global_pose/t_boot_s");
    pose.gps_time_s = reader.read_vector(group + "/global_pose/gps_time_s", pose.t_boot_s.size());
    pose.position_ecef_m = reader.read_matrix(group + "/global_pose/position_ecef_m", 3);
    pose.velocity_ecef_mps = reader.read_matrix(group + "/global_pose/velocity_ecef_mps", 3);
    streams.global_pose = std::move(pose);
  }
  return streams;
}

std::string to_string(BadSegmentPolicy policy) { return policy == BadSegmentPolicy::skip ? "skip" : "fail"; }

IngestOptions IngestOptions::from_manifest(ManifestSection section) {
  IngestOptions options;
  const std::string policy =
      section.string("on_bad_segment", to_string(options.on_bad_segment), {"fail", "skip"});
  options.on_bad_segment = policy == "skip" ? BadSegmentPolicy::skip : BadSegmentPolicy::fail;
  section.finish();
  return options;
}

IngestSummary ingest_segments(Hdf5Writer& writer, const std::vector<std::filesystem::path>& segments,
                              const SegmentReadFunction& read, const IngestOptions& options,
                              const std::function<void(const std::string&)>& warn) {
  IngestSummary summary;
  summary.segments_found = segments.size();
  Progress progress("ingest", "segments", segments.size());
  for (std::size_t i = 0; i < segments.size(); ++i) {
    std::optional<SegmentStreams> streams;
    try {
      streams = read(segments[i]);
    } catch (const DataError& error) {
      if (options.on_bad_segment == BadSegmentPolicy::fail) throw;
      summary.skipped.push_back(fmt::format("{}: {}", segments[i].string(), error.what()));
      if (warn) warn(fmt::format("warning: skipped segment {}", error.what()));
    }
    if (streams) {  // outside the try: a write error is the output's problem, not the segment's
      write_segment_streams(writer, fmt::format("{}/{}", ingest_file::kSegments, summary.segments_ingested), *streams);
      writer.release_cached_metadata();
      ++summary.segments_ingested;
    }
    progress.update(i + 1);
  }
  progress.finish();
  return summary;
}

IngestSummary run_ingest(const std::filesystem::path& data_root, const std::filesystem::path& output,
                         const IngestOptions& options, const Provenance& provenance,
                         const std::function<void(const std::string&)>& warn) {
  const std::vector<std::filesystem::path> segments = find_segments(data_root);
  if (segments.empty()) throw DataError(data_root.string(), "", "no comma2k19 segment (processed_log/GNSS/live_gnss_ublox) found");

  Hdf5Writer writer(output);
  const IngestSummary summary = ingest_segments(writer, segments, read_segment, options, warn);
  if (summary.segments_ingested == 0) {
    throw DataError(data_root.string(), "", fmt::format("all {} segments were bad; nothing to ingest", segments.size()));
  }
  writer.create_group(ingest_file::kSummary);
  writer.set_attribute(ingest_file::kSummary, "segments_found", static_cast<std::int64_t>(summary.segments_found));
  writer.set_attribute(ingest_file::kSummary, "segments_ingested", static_cast<std::int64_t>(summary.segments_ingested));
  writer.set_attribute(ingest_file::kSummary, "segments_skipped", static_cast<std::int64_t>(summary.skipped.size()));
  writer.write(ingest_file::kSkippedSegments, summary.skipped, {"1", {}, "segment: reason, for each skipped segment"});
  write_provenance(writer, provenance);
  writer.commit();
  return summary;
}

}  // namespace gnssguard
