// report: the other stages' HDF5 files -> a report folder (index.html, report.md, figures, report.h5).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "report/report.hpp"
#include "stage/stage_commands.hpp"
#include "stage/stage_context.hpp"
#include "stage/stage_registry.hpp"

namespace gnssguard {

void check_report_settings(ManifestSection& section, std::uint64_t) {
  report::ReportOptions::from_manifest(section);
}

std::string run_report_stage(const StageArguments& arguments, const CLI::App&) {
  // Every role may be missing; a given path that does not exist is fingerprinted as "missing", as
  // the driver expects, and noted in the report.
  const StageContext context = make_stage_context(arguments);
  report::ReportOptions options = report::ReportOptions::from_manifest(context.section());
  if (context.manifest) {
    const std::string name = context.manifest->root()["experiment"]["name"].value_or(std::string());
    if (!name.empty()) options.title += ": " + name;
  }
  std::vector<report::ReportInput> inputs;
  for (const InputRole& role : stage_row("report").inputs) {
    const auto given = context.inputs.find(role.role);
    inputs.push_back(
        {role.role, role.file_name, role.writer_stage, given == context.inputs.end() ? "" : given->second});
  }
  const report::ReportSummary summary =
      report::run_report(inputs, context.output, options, context.provenance);
  return fmt::format(
      "report: {} figures, {} missing input(s){} -> {}", summary.figures, summary.missing_inputs.size(),
      summary.missing_inputs.empty() ? "" : fmt::format(" ({})", fmt::join(summary.missing_inputs, ", ")),
      context.output.string());
}

}  // namespace gnssguard
