// ingest.h5 (ingest): one group per segment (/segments/<k>/) holding its native-rate streams, and
// /summary. The one reader and writer of the file; segments are written and read one at a time, so
// memory stays flat. Layout in docs/hdf5-schema.md.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "core/provenance.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"
#include "schema/segment_streams.hpp"

namespace gnssguard::ingest_file {
inline constexpr const char* kSegments = "/segments";  ///< /segments/<k>/<stream>/{t_boot_s,value}
inline constexpr const char* kSummary = "/summary";
inline constexpr const char* kSkippedSegments = "/summary/skipped_segments";

/// /segments/<name>: where a segment's streams are, for an error that names it.
std::string segment_group(const std::string& name);
}  // namespace gnssguard::ingest_file

namespace gnssguard {

/// /summary: what ingest found and what it skipped.
struct IngestSummary {
  std::size_t segments_found = 0;
  std::size_t segments_ingested = 0;
  std::vector<std::string> skipped;  ///< "<segment>: <reason>" for each skipped segment
};

/// Writes ingest.h5 one segment at a time; nothing appears at `output` before finish().
class IngestFileWriter {
 public:
  explicit IngestFileWriter(const std::filesystem::path& output);

  /// /segments/<k>; the segment's cached metadata is released afterwards.
  void write_segment(std::size_t k, const SegmentStreams& streams);
  /// /summary and the provenance, then the file is committed (atomically).
  void finish(const IngestSummary& summary, const Provenance& provenance);

 private:
  Hdf5Writer writer_;
};

/// Reads ingest.h5 one segment at a time (each read releases the previous segment's metadata).
class IngestFileReader {
 public:
  explicit IngestFileReader(const std::filesystem::path& path);

  /// The members of /segments, in the file's order.
  const std::vector<std::string>& segment_names() const { return segment_names_; }
  /// /segments/<name>; DataError naming the file and dataset for a missing or mis-sized stream.
  SegmentStreams read_segment(const std::string& name);

 private:
  Hdf5Reader reader_;
  std::vector<std::string> segment_names_;
};

}  // namespace gnssguard
