// report: the other stages' HDF5 files -> a report folder (index.html, report.md, figures, report.h5).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.hpp"
#include "io/provenance_attributes.hpp"
#include "report/report.hpp"
#include "stage/stage_commands.hpp"
#include "stage/stage_context.hpp"
#include "stage/stage_registry.hpp"

namespace gnssguard {
namespace {

/// A given file that exists must be the output of its role's writer stage (its provenance says
/// which stage wrote it), so `--model detect.h5` is refused instead of shown as the detect input.
void check_role_writer(const InputRole& role, const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return;
  const Provenance provenance = read_provenance(path);
  if (provenance.stage != role.writer_stage) {
    throw DataError(path.string(), "/", fmt::format("written by stage '{}', but given as {} (the output of {})", provenance.stage,
                                                    input_role_option(role), role.writer_stage));
  }
}

}  // namespace

void check_report_settings(ManifestSection& section, std::uint64_t) { report::ReportOptions::from_manifest(section); }

std::string run_report_stage(const StageArguments& arguments, const CLI::App&) {
  // Every role may be missing; a given path that does not exist is fingerprinted as "missing", as
  // the driver expects, and noted in the report.
  const StageContext context = make_stage_context(arguments);
  report::ReportOptions options = report::ReportOptions::from_manifest(context.section());
  if (context.manifest) {
    const std::string name = context.manifest->root()["experiment"]["name"].value_or(std::string());
    if (!name.empty()) options.title += ": " + name;
  }
  std::vector<std::filesystem::path> inputs;
  for (const InputRole& role : stage_row("report").inputs) {
    if (!context.inputs.contains(role.role)) continue;
    check_role_writer(role, context.inputs.at(role.role));
    inputs.push_back(context.inputs.at(role.role));
  }
  const report::ReportSummary summary = report::run_report(inputs, context.output, options, context.provenance);
  return fmt::format("report: {} figures, {} missing input(s){} -> {}", summary.figures, summary.missing_inputs.size(),
                     summary.missing_inputs.empty() ? "" : fmt::format(" ({})", fmt::join(summary.missing_inputs, ", ")),
                     context.output.string());
}

}  // namespace gnssguard
