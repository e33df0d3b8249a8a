// gnssguard-report: the other stages' HDF5 files -> a report folder (index.html, report.md, figures, report.h5).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <iostream>

#include "experiment/experiment.hpp"
#include "experiment/stage_context.hpp"
#include "report/report.hpp"

int main(int argc, char** argv) {
  using namespace gnssguard;
  return stage_main(
      "report",
      "Write a report folder: index.html and report.md with the paper's numbers beside ours, baselines, seeds,\n"
      "threshold ablation and attack suite tables, and gnuplot figures (SVG, PNG, .dat, .gp). Inputs: --in\n"
      "align.h5 --in label.h5 --in model.h5 --in evaluate.h5 --in attacks.h5 --in detect.h5, in any order;\n"
      "a missing one is noted in the report, not an error. --out: the report folder. Manifest table: [report].",
      argc, argv, {}, [](const StageArguments& arguments) {
        // Missing inputs are allowed, so the context is built from the existing ones and the
        // provenance from all of them ("missing" is fingerprinted too, as the driver expects).
        StageArguments existing = arguments;
        existing.inputs.clear();
        for (const auto& input : arguments.inputs) {
          std::error_code error;
          if (std::filesystem::exists(input, error)) existing.inputs.push_back(input);
        }
        StageContext context = make_stage_context(existing, std::vector<std::string>(existing.inputs.size(), "report input"));
        context.provenance = expected_provenance(context.stage, context.manifest ? &*context.manifest : nullptr,
                                                 context.seed, arguments.inputs);
        report::ReportOptions options = report::ReportOptions::from_manifest(context.section());
        if (context.manifest) {
          const std::string name = context.manifest->root()["experiment"]["name"].value_or(std::string());
          if (!name.empty()) options.title += ": " + name;
        }
        const report::ReportSummary summary = report::run_report(arguments.inputs, context.output, options, context.provenance);
        std::cout << fmt::format("report: {} figures, {} missing input(s){} -> {}\n", summary.figures,
                                 summary.missing_inputs.size(),
                                 summary.missing_inputs.empty() ? "" : fmt::format(" ({})", fmt::join(summary.missing_inputs, ", ")),
                                 context.output.string());
      });
}
