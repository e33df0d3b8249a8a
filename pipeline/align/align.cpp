// Interpolating CAN/IMU at GNSS fixes, and the align stage over ingest.h5.
#include "align/align.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "align/window_mean.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "schema/align_file.hpp"
#include "schema/ingest_file.hpp"
#include "signal/interpolate.hpp"
#include "stats/percentile.hpp"

namespace gnssguard {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::VectorXd interpolate_at(const SensorStream& stream, Eigen::Index column,
                               const std::vector<double>& query_s) {
  const Eigen::Map<const Eigen::VectorXd> queries(query_s.data(), static_cast<Eigen::Index>(query_s.size()));
  return interpolate_column_sorted(stream.t_boot_s, stream.value, column, queries);
}

Eigen::VectorXd epoch_means_at(const SensorStream& stream, Eigen::Index column,
                               const std::vector<double>& query_s, double half_width_s) {
  const Eigen::Map<const Eigen::VectorXd> queries(query_s.data(), static_cast<Eigen::Index>(query_s.size()));
  return window_means_sorted(stream.t_boot_s, stream.value, column, queries, half_width_s);
}

/// The fixes left when each fix less than duplicate_ms after the last one left replaces it: the later
/// report of an epoch is the receiver's newer solution (on the BMW drive it is also the one on the
/// 100 ms grid, the earlier one 1 ms off it).
std::vector<Eigen::Index> merge_duplicate_fixes(const Eigen::VectorXd& utc_ms, double duplicate_ms) {
  std::vector<Eigen::Index> merged;
  for (Eigen::Index i = 0; i < utc_ms.size(); ++i) {
    if (!merged.empty() && utc_ms[i] - utc_ms[merged.back()] < duplicate_ms)
      merged.back() = i;
    else
      merged.push_back(i);
  }
  return merged;
}

/// The p-th percentile of the utc steps between consecutive `fixes`, ms.
double step_percentile_ms(const Eigen::VectorXd& utc_ms, const std::vector<Eigen::Index>& fixes, double p) {
  std::vector<double> steps_ms;
  for (std::size_t k = 0; k + 1 < fixes.size(); ++k)
    steps_ms.push_back(utc_ms[fixes[k + 1]] - utc_ms[fixes[k]]);
  return finite_percentile(steps_ms, p);
}

/// dt_s from fix to fix on the UTC clock (NaN for the last fix), and the gap flag where a step is
/// longer than gap_factor x epoch_s (a dropped epoch).
void set_steps_and_gaps(AlignedSegment& segment, const AlignOptions& options, double epoch_s,
                        AlignedSegmentSummary& summary) {
  const Eigen::Index count = segment.t_utc_s.size();
  segment.dt_s = Eigen::VectorXd::Constant(count, kNaN);
  segment.gap.assign(static_cast<std::size_t>(count), 0);
  const double gap_threshold_s = options.gap_factor * epoch_s;
  for (Eigen::Index k = 0; k + 1 < count; ++k) {
    segment.dt_s[k] = segment.t_utc_s[k + 1] - segment.t_utc_s[k];
    if (segment.dt_s[k] > gap_threshold_s) {
      segment.gap[static_cast<std::size_t>(k)] = 1;
      ++summary.gaps;
    }
  }
}

}  // namespace

double measured_epoch_s(const Eigen::VectorXd& utc_ms) {
  std::vector<Eigen::Index> all(static_cast<std::size_t>(utc_ms.size()));
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<Eigen::Index>(i);
  // Duplicates are told against the raw steps' upper quartile, not their median: a logger that
  // reports every epoch twice makes half the steps 1 ms, and the quartile stays near the epoch
  // unless three fixes in four are duplicates (or a quarter of the steps are 4 epochs long).
  const double upper_quartile_ms = step_percentile_ms(utc_ms, all, 75.0);
  if (std::isnan(upper_quartile_ms)) return kNaN;
  // In ms until the end: utc_timestamp steps are whole milliseconds, so a 100 ms epoch is exactly 0.1 s.
  const double duplicate_ms = kDuplicateFixFraction * upper_quartile_ms;
  return step_percentile_ms(utc_ms, merge_duplicate_fixes(utc_ms, duplicate_ms), 50.0) / 1000.0;
}

AlignOptions AlignOptions::from_manifest(ManifestSection section) {
  AlignOptions options;
  options.latency_s = section.number("latency_s", options.latency_s, -1.0, 1.0);
  if (section.has("nominal_step_s"))
    options.nominal_step_s = section.number("nominal_step_s", 0.1, 1e-3, 10.0);
  options.gap_factor = section.number("gap_factor", options.gap_factor, 1.0, 100.0);
  section.finish();
  return options;
}

AlignedSegment align_segment(const SegmentStreams& streams, const AlignOptions& options,
                             AlignedSegmentSummary& summary) {
  std::vector<const SensorStream*> interpolated = {&streams.can_speed, &streams.can_steering,
                                                   &streams.accelerometer};
  if (streams.gyro) interpolated.push_back(&*streams.gyro);
  // comma2k19 and synth stamp the wheel speeds with CAN speed's times, so this narrows no span there.
  if (streams.wheel_speed) interpolated.push_back(&*streams.wheel_speed);
  double span_begin_s = -std::numeric_limits<double>::infinity();
  double span_end_s = std::numeric_limits<double>::infinity();
  for (const SensorStream* stream : interpolated) {
    span_begin_s = std::max(span_begin_s, stream->t_boot_s[0]);
    span_end_s = std::min(span_end_s, stream->t_boot_s[stream->size() - 1]);
  }

  const SensorStream& gnss = streams.gnss_ublox;
  summary.fixes_in = static_cast<std::size_t>(gnss.size());
  const Eigen::VectorXd utc_ms = gnss.value.col(kGnssUtcMs);
  const double epoch_s = options.nominal_step_s ? *options.nominal_step_s : measured_epoch_s(utc_ms);
  summary.epoch_s = epoch_s;
  // NaN (a single fix) merges nothing: the comparison is false.
  const std::vector<Eigen::Index> merged =
      merge_duplicate_fixes(utc_ms, kDuplicateFixFraction * epoch_s * 1000.0);
  std::vector<Eigen::Index> kept;
  std::vector<double> query_s;
  for (const Eigen::Index i : merged) {
    const double t_query_s = gnss.t_boot_s[i] + options.latency_s;
    if (t_query_s >= span_begin_s && t_query_s <= span_end_s) {
      kept.push_back(i);
      query_s.push_back(t_query_s);
    }
  }
  summary.fixes_dropped_outside_span = merged.size() - kept.size();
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
  if (streams.wheel_speed) {
    // Averaged over the epoch centred on the fix, not sampled at it as CAN speed is: comma's wheel
    // speeds (83 Hz, from tick counts) have a sample-to-sample noise that cancels over a few samples,
    // so on the real minute the rear difference's noise per fix falls from 0.030 to 0.008 rad/s
    // (docs/hdf5-schema.md, align.h5). A stream slower than the receiver keeps its interpolated value.
    const double half_epoch_s = std::isfinite(epoch_s) ? 0.5 * epoch_s : 0.0;
    segment.wheel_speed_rear_left_mps =
        epoch_means_at(*streams.wheel_speed, kWheelRearLeft, query_s, half_epoch_s);
    segment.wheel_speed_rear_right_mps =
        epoch_means_at(*streams.wheel_speed, kWheelRearRight, query_s, half_epoch_s);
  }
  set_steps_and_gaps(segment, options, epoch_s, summary);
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
  std::vector<double> epochs_s, measured_epochs_s;
  std::size_t steps = 0;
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
    epochs_s.push_back(summary.epoch_s);
    if (options.nominal_step_s)
      measured_epochs_s.push_back(measured_epoch_s(streams.gnss_ublox.value.col(kGnssUtcMs)));
    steps += static_cast<std::size_t>(segment.fix_count() - 1);
    file_summary.fixes_in += summary.fixes_in;
    file_summary.fixes_dropped_outside_span += summary.fixes_dropped_outside_span;
    file_summary.gaps += summary.gaps;
    progress.update(i + 1);
  }
  progress.finish();
  file_summary.latency_s = options.latency_s;
  // Each segment's own epoch is in its group; the summary gives the typical one (the set one when set).
  const double typical_epoch_s =
      options.nominal_step_s ? *options.nominal_step_s : finite_percentile(epochs_s, 50.0);
  file_summary.gap_threshold_s = options.gap_factor * typical_epoch_s;
  if (options.nominal_step_s && steps > 0 && file_summary.gaps == steps) {
    // Otherwise label would stop with an empty split that does not say why.
    throw ConfigError(
        ingest_file.string(), "align.nominal_step_s",
        fmt::format("every step is {:g} s (the median) against nominal_step_s {:g} s, so every step is a gap "
                    "(dropped epoch) and no sample is left: set [align] nominal_step_s to the receiver's "
                    "epoch or leave it out (then each segment's is measured)",
                    finite_percentile(measured_epochs_s, 50.0), *options.nominal_step_s));
  }
  writer.finish(file_summary, provenance);
}

}  // namespace gnssguard
