// align.h5 (align): its group paths. The reader and writer are align/align's (one segment at a
// time, so memory stays flat), which use these; the per-fix dataset names are align's fix columns.
// Layout in docs/hdf5-schema.md.
#pragma once

namespace gnssguard::align_file {
inline constexpr const char* kSegments = "/segments";  ///< /segments/<k>/<column>
inline constexpr const char* kSummary = "/summary";
inline constexpr const char* kLatDeg = "lat_deg";  ///< a per-fix dataset the report counts fixes by
}  // namespace gnssguard::align_file
