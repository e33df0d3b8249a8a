// align.h5 (align): one group per segment (/segments/<k>/, the numbering of ingest.h5) holding its
// per-fix columns, and /summary. The one reader and writer of the file; segments are written and
// read one at a time, so memory stays flat. Layout in docs/hdf5-schema.md.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/provenance.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"
#include "schema/aligned_segment.hpp"

namespace gnssguard::align_file {
inline constexpr const char* kSegments = "/segments";  ///< /segments/<k>/<column>
inline constexpr const char* kSummary = "/summary";

/// /segments/<name>: where a segment's columns are, for an error that names it.
std::string segment_group(const std::string& name);
}  // namespace gnssguard::align_file

namespace gnssguard {

/// One segment's counts, the attributes of its group.
struct AlignedSegmentSummary {
  std::size_t fixes_in = 0;
  std::size_t fixes_dropped_outside_span = 0;  ///< fixes outside the CAN/IMU time span: never extrapolated
  std::size_t gaps = 0;
  double epoch_s = 0.0;  ///< the GNSS epoch its gaps were judged against (set or measured)
};

/// /summary: the counts over every segment and the settings they were aligned with.
struct AlignFileSummary {
  std::size_t segments = 0;
  std::size_t fixes_in = 0;
  std::size_t fixes_dropped_outside_span = 0;
  std::size_t gaps = 0;
  double latency_s = 0.0;
  double gap_threshold_s = 0.0;
};

/// Writes align.h5 one segment at a time; nothing appears at `output` before finish().
class AlignFileWriter {
 public:
  explicit AlignFileWriter(const std::filesystem::path& output);

  /// /segments/<name> with its counts; the segment's cached metadata is released afterwards.
  void write_segment(const std::string& name, const AlignedSegment& segment,
                     const AlignedSegmentSummary& summary);
  /// /summary and the provenance, then the file is committed (atomically).
  void finish(const AlignFileSummary& summary, const Provenance& provenance);

 private:
  Hdf5Writer writer_;
};

/// Reads align.h5 one segment at a time (each read releases the previous segment's metadata).
class AlignFileReader {
 public:
  explicit AlignFileReader(const std::filesystem::path& path);

  /// The members of /segments, in the file's order.
  const std::vector<std::string>& segment_names() const { return segment_names_; }
  /// /segments/<name>; DataError naming the file and dataset for a missing or mis-sized column.
  AlignedSegment read_segment(const std::string& name);
  /// /summary's gaps; 0 when the file has no /summary or no count there.
  std::size_t summary_gaps() const;

 private:
  Hdf5Reader reader_;
  std::vector<std::string> segment_names_;
};

/// Every segment of an align.h5 (about 130 kB per segment).
std::vector<AlignedSegment> read_aligned_file(const std::filesystem::path& path);
/// Calls `visit` with each segment of an align.h5 in order, holding one segment at a time.
void for_each_aligned_segment(const std::filesystem::path& path,
                              const std::function<void(const AlignedSegment&)>& visit);

}  // namespace gnssguard
