// ingest: a comma2k19 tree (root, chunk, route or segment) -> ingest.h5.
#include <fmt/format.h>

#include <iostream>

#include "ingest/ingest_file.hpp"
#include "stage/stage_commands.hpp"
#include "stage/stage_context.hpp"

namespace gnssguard {

void check_ingest_settings(ManifestSection& section, std::uint64_t) { IngestOptions::from_manifest(section); }

std::string run_ingest_stage(const StageArguments& arguments, const CLI::App&) {
  const StageContext context = make_stage_context(arguments);
  const IngestOptions options = IngestOptions::from_manifest(context.section());
  const IngestSummary summary = run_ingest(context.input("data"), context.output, options, context.provenance,
                                           [](const std::string& line) { std::cerr << line << "\n"; });
  return fmt::format("ingest: {} of {} segments ingested ({} skipped) -> {}", summary.segments_ingested,
                     summary.segments_found, summary.skipped.size(), context.output.string());
}

}  // namespace gnssguard
