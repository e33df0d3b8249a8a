// The ingest stage: reading each segment, skipping or failing bad ones, writing ingest.h5.
#include "ingest/ingest_file.hpp"

#include <fmt/format.h>

#include <algorithm>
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
  const std::string format = section.string("format", "comma2k19", {"comma2k19", "csv"});
  if (format == "csv") {
    options.format = IngestFormat::csv;
    options.csv = CsvDriveSettings::from_manifest(section);
  }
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

namespace {

/// format = "csv": the whole drive is read first (a bad file fails whatever on_bad_segment says,
/// since it spoils every segment), then each segment is checked as the .npy reader checks one.
IngestSummary run_csv_ingest(const std::filesystem::path& data_root, const std::filesystem::path& output,
                             const IngestOptions& options, const Provenance& provenance,
                             const std::function<void(const std::string&)>& warn) {
  const std::vector<SegmentStreams> cut =
      cut_csv_drive(read_csv_drive_streams(data_root, options.csv), options.csv, data_root.string());
  std::vector<std::filesystem::path> names;
  for (const SegmentStreams& segment : cut) names.emplace_back(segment.source);
  const SegmentReadFunction read = [&](const std::filesystem::path& name) {
    const auto k = static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
    check_csv_segment(cut.at(k));
    return cut.at(k);
  };
  IngestFileWriter writer(output);
  const IngestSummary summary = ingest_segments(writer, names, read, options, warn);
  if (summary.segments_ingested == 0)
    throw DataError(data_root.string(), "",
                    fmt::format("all {} segments were bad; nothing to ingest", names.size()));
  writer.finish(summary, provenance);
  return summary;
}

}  // namespace

IngestSummary run_ingest(const std::filesystem::path& data_root, const std::filesystem::path& output,
                         const IngestOptions& options, const Provenance& provenance,
                         const std::function<void(const std::string&)>& warn) {
  if (options.format == IngestFormat::csv)
    return run_csv_ingest(data_root, output, options, provenance, warn);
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
