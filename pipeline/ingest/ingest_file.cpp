// The ingest stage: reading each segment, skipping or failing bad ones, writing ingest.h5.
#include "ingest/ingest_file.hpp"

#include <fmt/format.h>

#include <optional>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "ingest/segment_reader.hpp"
#include "schema/ingest_file.hpp"

namespace gnssguard {

std::string to_string(BadSegmentPolicy policy) { return policy == BadSegmentPolicy::skip ? "skip" : "fail"; }

IngestOptions IngestOptions::from_manifest(ManifestSection section) {
  IngestOptions options;
  const std::string policy =
      section.string("on_bad_segment", to_string(options.on_bad_segment), {"fail", "skip"});
  options.on_bad_segment = policy == "skip" ? BadSegmentPolicy::skip : BadSegmentPolicy::fail;
  section.finish();
  return options;
}

IngestSummary ingest_segments(IngestFileWriter& writer, const std::vector<std::filesystem::path>& segments,
                              const SegmentReadFunction& read, const IngestOptions& options,
                              const std::function<void(const std::string&)>& warn) {
  IngestSummary summary;
  summary.segments_found = segments.size();
  Progress progress("ingest", "segments", segments.size());
  for (std::size_t i = 0; i < segments.size(); ++i) {
    std::optional<SegmentStreams> streams;
    try {
      streams = read(segments[i]);
    } catch (const DataError& error) {
      if (options.on_bad_segment == BadSegmentPolicy::fail) throw;
      summary.skipped.push_back(fmt::format("{}: {}", segments[i].string(), error.what()));
      if (warn) warn(fmt::format("warning: skipped segment {}", error.what()));
    }
    if (streams) {  // outside the try: a write error is the output's problem, not the segment's
      writer.write_segment(summary.segments_ingested, *streams);
      ++summary.segments_ingested;
    }
    progress.update(i + 1);
  }
  progress.finish();
  return summary;
}

IngestSummary run_ingest(const std::filesystem::path& data_root, const std::filesystem::path& output,
                         const IngestOptions& options, const Provenance& provenance,
                         const std::function<void(const std::string&)>& warn) {
  const std::vector<std::filesystem::path> segments = find_segments(data_root);
  if (segments.empty())
    throw DataError(data_root.string(), "",
                    "no comma2k19 segment (processed_log/GNSS/live_gnss_ublox) found");

  IngestFileWriter writer(output);
  const IngestSummary summary = ingest_segments(writer, segments, read_segment, options, warn);
  if (summary.segments_ingested == 0) {
    throw DataError(data_root.string(), "",
                    fmt::format("all {} segments were bad; nothing to ingest", segments.size()));
  }
  writer.finish(summary, provenance);
  return summary;
}

}  // namespace gnssguard
