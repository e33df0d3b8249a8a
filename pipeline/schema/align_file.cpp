// align.h5: writing the aligned segments and /summary, and reading the segments back.
#include "schema/align_file.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "io/provenance_attributes.hpp"

namespace gnssguard {

using namespace align_file;  // this file is the schema: its paths read unqualified

namespace {

// A per-fix dataset of a segment group: its name, units and the member it holds.
struct Column {
  const char* name;
  const char* units;
  Eigen::VectorXd AlignedSegment::*member;
};

const std::vector<Column>& fix_columns() {
  static const std::vector<Column> columns = {
      {"t_boot_s", "s", &AlignedSegment::t_boot_s},
      {"t_utc_s", "s", &AlignedSegment::t_utc_s},
      {"dt_s", "s", &AlignedSegment::dt_s},
      {"lat_deg", "deg", &AlignedSegment::lat_deg},
      {"lon_deg", "deg", &AlignedSegment::lon_deg},
      {"gnss_speed_mps", "m/s", &AlignedSegment::gnss_speed_mps},
      {"bearing_deg", "deg", &AlignedSegment::bearing_deg},
      {"can_speed_mps", "m/s", &AlignedSegment::can_speed_mps},
      {"steering_deg", "deg", &AlignedSegment::steering_deg},
      {"accel_forward_mps2", "m/s^2", &AlignedSegment::accel_forward_mps2},
      {"accel_right_mps2", "m/s^2", &AlignedSegment::accel_right_mps2},
      {"accel_down_mps2", "m/s^2", &AlignedSegment::accel_down_mps2},
  };
  return columns;
}

const std::vector<Column>& gyro_columns() {
  static const std::vector<Column> columns = {
      {"gyro_forward_radps", "rad/s", &AlignedSegment::gyro_forward_radps},
      {"gyro_right_radps", "rad/s", &AlignedSegment::gyro_right_radps},
      {"gyro_down_radps", "rad/s", &AlignedSegment::gyro_down_radps},
  };
  return columns;
}

// Absent when the segment logs no wheel speeds (and in align.h5 files written before them).
const std::vector<Column>& rear_wheel_columns() {
  static const std::vector<Column> columns = {
      {"wheel_speed_rear_left_mps", "m/s", &AlignedSegment::wheel_speed_rear_left_mps},
      {"wheel_speed_rear_right_mps", "m/s", &AlignedSegment::wheel_speed_rear_right_mps},
  };
  return columns;
}

constexpr const char* kTBootS = "/t_boot_s";
constexpr const char* kGyroDownRadps = "/gyro_down_radps";  // its presence marks a segment with a gyro
constexpr const char* kGap = "/gap";

void write_aligned_segment(Hdf5Writer& writer, const std::string& group, const AlignedSegment& segment) {
  writer.create_group(group);
  writer.set_attribute(group, "source", segment.source);
  for (const Column& column : fix_columns()) {
    writer.write(group + "/" + column.name, segment.*column.member, {column.units, {}, ""});
  }
  if (segment.has_gyro()) {
    for (const Column& column : gyro_columns()) {
      writer.write(group + "/" + column.name, segment.*column.member, {column.units, {}, ""});
    }
  }
  if (segment.has_rear_wheel_speeds()) {
    for (const Column& column : rear_wheel_columns())
      writer.write(group + "/" + column.name, segment.*column.member, {column.units, {}, ""});
  }
  writer.write(group + kGap, segment.gap,
               {"1", {}, "1 where the step from this fix to the next is a dropped epoch"});
}

AlignedSegment read_aligned_segment(const Hdf5Reader& reader, const std::string& group) {
  AlignedSegment segment;
  segment.source = reader.string_attribute(group, "source");
  segment.t_boot_s = reader.read_vector(group + kTBootS);
  const Eigen::Index count = segment.t_boot_s.size();
  for (const Column& column : fix_columns())
    segment.*column.member = reader.read_vector(group + "/" + column.name, count);
  if (reader.has(group + kGyroDownRadps)) {
    for (const Column& column : gyro_columns())
      segment.*column.member = reader.read_vector(group + "/" + column.name, count);
  }
  // Either rear wheel present reads both, so a file holding one of them is a DataError naming the other.
  const std::vector<Column>& wheels = rear_wheel_columns();
  const bool has_wheels = std::any_of(wheels.begin(), wheels.end(), [&](const Column& column) {
    return reader.has(group + "/" + column.name);
  });
  if (has_wheels) {
    for (const Column& column : wheels)
      segment.*column.member = reader.read_vector(group + "/" + column.name, count);
  }
  segment.gap = reader.read_uint8(group + kGap, count);
  return segment;
}

}  // namespace

std::string align_file::segment_group(const std::string& name) { return std::string(kSegments) + "/" + name; }

AlignFileWriter::AlignFileWriter(const std::filesystem::path& output) : writer_(output) {}

void AlignFileWriter::write_segment(const std::string& name, const AlignedSegment& segment,
                                    const AlignedSegmentSummary& summary) {
  const std::string group = segment_group(name);
  write_aligned_segment(writer_, group, segment);
  writer_.set_attribute(group, "fixes_in", static_cast<std::int64_t>(summary.fixes_in));
  writer_.set_attribute(group, "fixes_dropped_outside_span",
                        static_cast<std::int64_t>(summary.fixes_dropped_outside_span));
  writer_.set_attribute(group, "gaps", static_cast<std::int64_t>(summary.gaps));
  writer_.set_attribute(group, "epoch_s", summary.epoch_s);
  writer_.release_cached_metadata();
}

void AlignFileWriter::finish(const AlignFileSummary& summary, const Provenance& provenance) {
  writer_.create_group(kSummary);
  writer_.set_attribute(kSummary, "segments", static_cast<std::int64_t>(summary.segments));
  writer_.set_attribute(kSummary, "fixes_in", static_cast<std::int64_t>(summary.fixes_in));
  writer_.set_attribute(kSummary, "fixes_dropped_outside_span",
                        static_cast<std::int64_t>(summary.fixes_dropped_outside_span));
  writer_.set_attribute(kSummary, "gaps", static_cast<std::int64_t>(summary.gaps));
  writer_.set_attribute(kSummary, "latency_s", summary.latency_s);
  writer_.set_attribute(kSummary, "gap_threshold_s", summary.gap_threshold_s);
  write_provenance(writer_, provenance);
  writer_.commit();
}

AlignFileReader::AlignFileReader(const std::filesystem::path& path)
    : reader_(path), segment_names_(reader_.members(kSegments)) {}

AlignedSegment AlignFileReader::read_segment(const std::string& name) {
  reader_.release_cached_metadata();
  return read_aligned_segment(reader_, segment_group(name));
}

std::size_t AlignFileReader::summary_gaps() const {
  if (!reader_.has(kSummary)) return 0;
  try {
    return static_cast<std::size_t>(reader_.number_attribute(kSummary, "gaps"));
  } catch (const DataError&) {
    return 0;
  }
}

void for_each_aligned_segment(const std::filesystem::path& path,
                              const std::function<void(const AlignedSegment&)>& visit) {
  AlignFileReader reader(path);
  for (const std::string& name : reader.segment_names()) visit(reader.read_segment(name));
}

std::vector<AlignedSegment> read_aligned_file(const std::filesystem::path& path) {
  std::vector<AlignedSegment> segments;
  for_each_aligned_segment(path, [&](const AlignedSegment& segment) { segments.push_back(segment); });
  return segments;
}

}  // namespace gnssguard
