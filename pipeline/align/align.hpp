// align: CAN and IMU streams linearly interpolated at each u-blox fix (the paper's "GNSS time is
// used as the reference time"), with the time step taken from utc_timestamp and dropped epochs marked.
#pragma once

#include <filesystem>

#include "core/manifest.hpp"
#include "core/provenance.hpp"
#include "schema/align_file.hpp"
#include "schema/aligned_segment.hpp"
#include "schema/segment_streams.hpp"

namespace gnssguard {

/// Settings of the align stage ([align]).
struct AlignOptions {
  double latency_s = 0.0;       ///< added to each fix's boot time before interpolating CAN/IMU
  double nominal_step_s = 0.1;  ///< u-blox rate is 10 Hz
  double gap_factor = 1.5;      ///< a step longer than gap_factor x nominal_step_s is a gap (dropped epoch)

  static AlignOptions from_manifest(ManifestSection section);
};

/// Aligns one segment. A segment with no fix inside the CAN/IMU span is a DataError naming it.
AlignedSegment align_segment(const SegmentStreams& streams, const AlignOptions& options,
                             AlignedSegmentSummary& summary);

/// The stage: ingest.h5 -> align.h5, one segment at a time (schema/ingest_file reads, schema/align_file
/// writes).
void run_align(const std::filesystem::path& ingest_file, const std::filesystem::path& output,
               const AlignOptions& options, const Provenance& provenance);

}  // namespace gnssguard
