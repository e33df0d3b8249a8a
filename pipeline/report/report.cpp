// Running the report stage: read, build the document, draw every figure, write the folder atomically.
#include "report/report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "report/gnuplot_figure.hpp"
#include "schema/report_file.hpp"

namespace gnssguard::report {
namespace {

/// Figures without a finite point cannot be drawn; each becomes a note in its section.
void drop_empty_figures(Document& document) {
  for (Section& section : document.sections) {
    std::vector<Figure> kept;
    for (Figure& figure : section.figures) {
      if (has_plottable_data(figure)) {
        kept.push_back(std::move(figure));
      } else {
        section.missing.push_back(fmt::format("figure '{}' has no finite data to plot.", figure.title));
      }
    }
    section.figures = std::move(kept);
  }
}

}  // namespace

ReportOptions ReportOptions::from_manifest(ManifestSection section) {
  ReportOptions options;
  options.title = section.string("title", options.title);
  options.gnuplot = section.string("gnuplot", options.gnuplot);
  options.png = section.boolean("png", options.png);
  options.detector = section.string("detector", options.detector);
  options.manifest_file = section.file();
  section.finish();
  options.validate();
  return options;
}

void ReportOptions::validate() const {
  if (gnuplot.empty()) {
    throw ConfigError(manifest_file, "report.gnuplot", "must name an executable, got \"\"");
  }
}

ReportSummary run_report(const std::vector<ReportInput>& inputs, const std::filesystem::path& output_dir,
                         const ReportOptions& options, const Provenance& provenance) {
  if (output_dir.empty()) throw ConfigError("", "--out", "no output folder given");
  const std::filesystem::path gnuplot =
      naming_file(options.manifest_file, [&] { return find_gnuplot(options.gnuplot, "report.gnuplot"); });
  const ReportData data = read_report_data(inputs);
  Document document = build_document(data, options);
  drop_empty_figures(document);

  ReportSummary summary;
  for (const InputFile& file : data.inputs) {
    if (!file.present) summary.missing_inputs.push_back(file.stage);
  }
  const std::filesystem::path target = output_dir.has_filename() ? output_dir : output_dir.parent_path();
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  PartialFolder partial(target);  // killed reports' folders go first
  for (const Figure* figure : document.figures()) draw_figure(*figure, partial.path(), gnuplot, options.png);
  write_text_file_atomically(partial.path() / "report.md", render_markdown(document), "the Markdown report");
  write_text_file_atomically(partial.path() / "index.html", render_html(document), "the HTML report");
  ReportFileContent report_file{{}, summary.missing_inputs};
  for (const Figure* figure : document.figures()) report_file.figure_names.push_back(figure->name);
  write_report_file(partial.path() / "report.h5", report_file, provenance);
  partial.commit();  // swapped with the old report when there is one: readers never see neither
  summary.figures = document.figures().size();
  return summary;
}

}  // namespace gnssguard::report
