// align: CAN and IMU streams linearly interpolated at each u-blox fix (the paper's "GNSS time is
// used as the reference time"), with the time step taken from utc_timestamp and dropped epochs marked.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <vector>

#include "align/aligned_segment.hpp"
#include "core/manifest.hpp"
#include "core/provenance.hpp"
#include "ingest/segment_streams.hpp"

namespace gnssguard {

class Hdf5Writer;
class Hdf5Reader;

/// Settings of the align stage ([align]).
struct AlignOptions {
  double latency_s = 0.0;        ///< added to each fix's boot time before interpolating CAN/IMU
  double nominal_step_s = 0.1;   ///< u-blox rate is 10 Hz
  double gap_factor = 1.5;       ///< a step longer than gap_factor x nominal_step_s is a gap (dropped epoch)

  static AlignOptions from_manifest(ManifestSection section);
};

struct AlignedSegmentSummary {
  std::size_t fixes_in = 0;
  std::size_t fixes_dropped_outside_span = 0;  ///< fixes outside the CAN/IMU time span: never extrapolated
  std::size_t gaps = 0;
};

/// Aligns one segment. A segment with no fix inside the CAN/IMU span is a DataError naming it.
AlignedSegment align_segment(const SegmentStreams& streams, const AlignOptions& options, AlignedSegmentSummary& summary);

void write_aligned_segment(Hdf5Writer& writer, const std::string& group, const AlignedSegment& segment);
AlignedSegment read_aligned_segment(const Hdf5Reader& reader, const std::string& group);
/// Every segment of an align.h5 (about 130 kB per segment).
std::vector<AlignedSegment> read_aligned_file(const std::filesystem::path& path);
/// Calls `visit` with each segment of an align.h5 in order, holding one segment at a time.
void for_each_aligned_segment(const std::filesystem::path& path, const std::function<void(const AlignedSegment&)>& visit);

/// The stage: ingest.h5 -> align.h5, one segment at a time.
void run_align(const std::filesystem::path& ingest_file, const std::filesystem::path& output,
               const AlignOptions& options, const Provenance& provenance);

}  // namespace gnssguard
