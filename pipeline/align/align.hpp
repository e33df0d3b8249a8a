// align: CAN and IMU streams linearly interpolated at each u-blox fix (the paper's "GNSS time is
// used as the reference time"), with the time step taken from utc_timestamp and dropped epochs marked.
// The GNSS epoch is the receiver's own (measured per segment) unless the manifest sets it. The rear
// wheel speeds, where logged, are averaged over the epoch centred on each fix (align/window_mean.hpp).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>

#include "core/manifest.hpp"
#include "core/provenance.hpp"
#include "schema/align_file.hpp"
#include "schema/aligned_segment.hpp"
#include "schema/segment_streams.hpp"

namespace gnssguard {

/// Settings of the align stage ([align]).
struct AlignOptions {
  double latency_s = 0.0;  ///< added to each fix's boot time before interpolating CAN/IMU
  /// The GNSS epoch; unset, each segment's own (measured_epoch_s), so 5, 10 and 20 Hz receivers all work.
  std::optional<double> nominal_step_s;
  double gap_factor = 1.5;  ///< a step longer than gap_factor x the epoch is a gap (dropped epoch)

  static AlignOptions from_manifest(ManifestSection section);
};

/// A fix less than this fraction of the epoch after the one before is the same epoch reported twice
/// (the BMW drive has one 1 ms after the one before): the later one replaces it, it is not a step.
inline constexpr double kDuplicateFixFraction = 0.25;

/// A segment's GNSS epoch, s: the median of its utc_timestamp steps (utc_ms, one per fix, in ms),
/// measured after merging fixes closer than kDuplicateFixFraction x the raw steps' upper quartile, so
/// duplicates do not pull it down. NaN when the segment has no step.
double measured_epoch_s(const Eigen::VectorXd& utc_ms);

/// Aligns one segment: duplicate fixes merged (kDuplicateFixFraction), the epoch used in
/// summary.epoch_s. A segment with no fix inside the CAN/IMU span is a DataError naming it.
AlignedSegment align_segment(const SegmentStreams& streams, const AlignOptions& options,
                             AlignedSegmentSummary& summary);

/// The stage: ingest.h5 -> align.h5, one segment at a time (schema/ingest_file reads, schema/align_file
/// writes).
void run_align(const std::filesystem::path& ingest_file, const std::filesystem::path& output,
               const AlignOptions& options, const Provenance& provenance);

}  // namespace gnssguard
