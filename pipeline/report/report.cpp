// Running the report stage: read, build the document, draw every figure, write the folder atomically.
#include "report/report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "io/hdf5_writer.hpp"
#include "io/provenance_attributes.hpp"
#include "report/gnuplot_figure.hpp"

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

void write_report_file(const std::filesystem::path& path, const Provenance& provenance, const Document& document,
                       const std::vector<std::string>& missing_inputs) {
  Hdf5Writer writer(path);
  write_provenance(writer, provenance);
  writer.create_group("/summary");
  writer.set_attribute("/summary", "figures", static_cast<std::int64_t>(document.figures().size()));
  writer.set_attribute("/summary", "missing_inputs", missing_inputs.empty() ? std::string("none")
                                                                            : fmt::format("{}", fmt::join(missing_inputs, ", ")));
  std::vector<std::string> names;
  for (const Figure* figure : document.figures()) names.push_back(figure->name);
  if (!names.empty()) writer.write("/summary/figure_names", names, DatasetAttributes{});
  writer.commit();
}

}  // namespace

ReportOptions ReportOptions::from_manifest(ManifestSection section) {
  ReportOptions options;
  options.title = section.string("title", options.title);
  options.gnuplot = section.string("gnuplot", options.gnuplot);
  options.png = section.boolean("png", options.png);
  options.detector = section.string("detector", options.detector);
  if (options.gnuplot.empty()) throw ConfigError(section.file(), section.key_name("gnuplot"), "must name an executable, got \"\"");
  section.finish();
  return options;
}

ReportSummary run_report(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& output_dir,
                         const ReportOptions& options, const Provenance& provenance) {
  if (output_dir.empty()) throw ConfigError("", "--out", "no output folder given");
  const std::filesystem::path gnuplot = find_gnuplot(options.gnuplot, "report.gnuplot");
  const ReportData data = read_report_data(inputs);
  Document document = build_document(data, options);
  drop_empty_figures(document);

  ReportSummary summary;
  for (const InputFile& file : data.inputs) {
    if (!file.present) summary.missing_inputs.push_back(file.role);
  }
  const std::filesystem::path target = output_dir.has_filename() ? output_dir : output_dir.parent_path();
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  PartialFolder partial(target);  // killed reports' folders go first
  for (const Figure* figure : document.figures()) draw_figure(*figure, partial.path(), gnuplot, options.png);
  write_text_file_atomically(partial.path() / "report.md", render_markdown(document), "the Markdown report");
  write_text_file_atomically(partial.path() / "index.html", render_html(document), "the HTML report");
  write_report_file(partial.path() / "report.h5", provenance, document, summary.missing_inputs);
  partial.commit();  // swapped with the old report when there is one: readers never see neither
  summary.figures = document.figures().size();
  return summary;
}

}  // namespace gnssguard::report
