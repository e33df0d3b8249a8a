// ingest.h5 (ingest): its group paths. The reader and writer are ingest/ingest_file's (one segment
// at a time, so memory stays flat), which use these; layout in docs/hdf5-schema.md.
#pragma once

namespace gnssguard::ingest_file {
inline constexpr const char* kSegments = "/segments";  ///< /segments/<k>/<stream>/{t_boot_s,value}
inline constexpr const char* kSummary = "/summary";
inline constexpr const char* kSkippedSegments = "/summary/skipped_segments";
}  // namespace gnssguard::ingest_file
