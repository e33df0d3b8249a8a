// Interpolating CAN/IMU at GNSS fixes, and the align stage over ingest.h5.
#include "align/align.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "schema/align_file.hpp"
#include "schema/ingest_file.hpp"
#include "signal/interpolate.hpp"

namespace gnssguard {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::VectorXd interpolate_at(const SensorStream& stream, Eigen::Index column,
                               const std::vector<double>& query_s) {
  const Eigen::Map<const Eigen::VectorXd> queries(query_s.data(), static_cast<Eigen::Index>(query_s.size()));
  return interpolate_column_sorted(stream.t_boot_s, stream.value, column, queries);
}

/// dt_s from fix to fix on the UTC clock (NaN for the last fix), and the gap flag where a step is
/// longer than gap_factor x nominal_step_s (a dropped epoch).
void set_steps_and_gaps(AlignedSegment& segment, const AlignOptions& options,
                        AlignedSegmentSummary& summary) {
  const Eigen::Index count = segment.t_utc_s.size();
  segment.dt_s = Eigen::VectorXd::Constant(count, kNaN);
  segment.gap.assign(static_cast<std::size_t>(count), 0);
  const double gap_threshold_s = options.gap_factor * options.nominal_step_s;
  for (Eigen::Index k = 0; k + 1 < count; ++k) {
    segment.dt_s[k] = segment.t_utc_s[k + 1] - segment.t_utc_s[k];
    if (segment.dt_s[k] > gap_threshold_s) {
      segment.gap[static_cast<std::size_t>(k)] = 1;
      ++summary.gaps;
    }
  }
}

}  // namespace

AlignOptions AlignOptions::from_manifest(ManifestSection section) {
  AlignOptions options;
  options.latency_s = section.number("latency_s", options.latency_s, -1.0, 1.0);
  options.nominal_step_s = section.number("nominal_step_s", options.nominal_step_s, 1e-3, 10.0);
  options.gap_factor = section.number("gap_factor", options.gap_factor, 1.0, 100.0);
  section.finish();
  return options;
}

AlignedSegment align_segment(const SegmentStreams& streams, const AlignOptions& options,
                             AlignedSegmentSummary& summary) {
  std::vector<const SensorStream*> interpolated = {&streams.can_speed, &streams.can_steering,
                                                   &streams.accelerometer};
  if (streams.gyro) interpolated.push_back(&*streams.gyro);
  double span_begin_s = -std::numeric_limits<double>::infinity();
  double span_end_s = std::numeric_limits<double>::infinity();
  for (const SensorStream* stream : interpolated) {
    span_begin_s = std::max(span_begin_s, stream->t_boot_s[0]);
    span_end_s = std::min(span_end_s, stream->t_boot_s[stream->size() - 1]);
  }

  const SensorStream& gnss = streams.gnss_ublox;
  summary.fixes_in = static_cast<std::size_t>(gnss.size());
  std::vector<Eigen::Index> kept;
  std::vector<double> query_s;
  for (Eigen::Index i = 0; i < gnss.size(); ++i) {
    const double t_query_s = gnss.t_boot_s[i] + options.latency_s;
    if (t_query_s >= span_begin_s && t_query_s <= span_end_s) {
      kept.push_back(i);
      query_s.push_back(t_query_s);
    }
  }
  summary.fixes_dropped_outside_span = summary.fixes_in - kept.size();
  if (kept.empty()) {
    throw DataError(
        streams.source, "",
        fmt::format("no GNSS fix inside the CAN/IMU time span [{:.3f}, {:.3f}] s", span_begin_s, span_end_s));
  }

  AlignedSegment segment;
  segment.source = streams.source;
  const Eigen::Index count = static_cast<Eigen::Index>(kept.size());
  auto gnss_column = [&](Eigen::Index column) {
    Eigen::VectorXd values(count);
    for (Eigen::Index k = 0; k < count; ++k)
      values[k] = gnss.value(kept[static_cast<std::size_t>(k)], column);
    return values;
  };
  segment.t_boot_s = gnss_column(0);
  for (Eigen::Index k = 0; k < count; ++k)
    segment.t_boot_s[k] = gnss.t_boot_s[kept[static_cast<std::size_t>(k)]];
  segment.t_utc_s = gnss_column(kGnssUtcMs) / 1000.0;
  segment.lat_deg = gnss_column(kGnssLat);
  segment.lon_deg = gnss_column(kGnssLon);
  segment.gnss_speed_mps = gnss_column(kGnssSpeed);
  segment.bearing_deg = gnss_column(kGnssBearing);
  segment.can_speed_mps = interpolate_at(streams.can_speed, 0, query_s);
  segment.steering_deg = interpolate_at(streams.can_steering, 0, query_s);
  segment.accel_forward_mps2 = interpolate_at(streams.accelerometer, 0, query_s);
  segment.accel_right_mps2 = interpolate_at(streams.accelerometer, 1, query_s);
  segment.accel_down_mps2 = interpolate_at(streams.accelerometer, 2, query_s);
  if (streams.gyro) {
    segment.gyro_forward_radps = interpolate_at(*streams.gyro, 0, query_s);
    segment.gyro_right_radps = interpolate_at(*streams.gyro, 1, query_s);
    segment.gyro_down_radps = interpolate_at(*streams.gyro, 2, query_s);
  }
  set_steps_and_gaps(segment, options, summary);
  return segment;
}

void run_align(const std::filesystem::path& ingest_file, const std::filesystem::path& output,
               const AlignOptions& options, const Provenance& provenance) {
  IngestFileReader reader(ingest_file);
  const std::vector<std::string>& names = reader.segment_names();
  AlignFileWriter writer(output);
  Progress progress("align", "segments", names.size());
  AlignFileSummary file_summary;
  file_summary.segments = names.size();
  for (std::size_t i = 0; i < names.size(); ++i) {
    // align.h5 keeps ingest.h5's segment numbering: /segments/<k> in one is /segments/<k> in the other.
    AlignedSegmentSummary summary;
    const SegmentStreams streams = reader.read_segment(names[i]);
    AlignedSegment segment;
    try {
      // A computation's error (interpolation) names no file: it gets the segment's source folder.
      segment = naming_file(streams.source, [&] { return align_segment(streams, options, summary); });
    } catch (const DataError& error) {
      // align_segment names the segment's source folder; the user also needs the file it came in.
      throw DataError(ingest_file.string(), ingest_file::segment_group(names[i]),
                      fmt::format("segment {}: {}", error.file(), error.reason()));
    }
    writer.write_segment(names[i], segment, summary);
    file_summary.fixes_in += summary.fixes_in;
    file_summary.fixes_dropped_outside_span += summary.fixes_dropped_outside_span;
    file_summary.gaps += summary.gaps;
    progress.update(i + 1);
  }
  progress.finish();
  file_summary.latency_s = options.latency_s;
  file_summary.gap_threshold_s = options.gap_factor * options.nominal_step_s;
  writer.finish(file_summary, provenance);
}

}  // namespace gnssguard
