// Running the report stage: read, build the document, draw every figure, write the folder atomically.
#include "report/report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <stdio.h>  // renameat2 (glibc)
#include <fcntl.h>
#include <unistd.h>

#include <fstream>

#include "core/error.hpp"
#include "io/hdf5_writer.hpp"
#include "io/partial_output.hpp"
#include "io/provenance_attributes.hpp"
#include "report/gnuplot_figure.hpp"

namespace gnssguard::report {
namespace {

/// Removes the partly built folder unless the report reached its final place.
class PartialFolder {
 public:
  /// The partial folder of `target`; the ones killed writers left behind go first.
  explicit PartialFolder(const std::filesystem::path& target) : path_(partial_output_path(target)) {
    remove_abandoned_partial_outputs(target);
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~PartialFolder() {
    std::error_code error;
    if (!done_) std::filesystem::remove_all(path_, error);
  }
  PartialFolder(const PartialFolder&) = delete;
  PartialFolder& operator=(const PartialFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }
  void mark_done() { done_ = true; }

 private:
  std::filesystem::path path_;
  bool done_ = false;
};

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw DataError(path.string(), "", "cannot write file");
}

/// Puts `built` at `target`: a swap when the target exists (renameat2 RENAME_EXCHANGE, so readers see
/// the old or the new report, never neither), a rename otherwise.
void move_into_place(const std::filesystem::path& built, const std::filesystem::path& target) {
  std::error_code error;
  if (!std::filesystem::exists(target, error)) {
    std::filesystem::rename(built, target);
    return;
  }
  if (renameat2(AT_FDCWD, built.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    std::filesystem::remove_all(built);
    return;
  }
  // File systems without RENAME_EXCHANGE: move the old one aside first.
  const std::filesystem::path old = target.string() + fmt::format(".old-{}", getpid());
  std::filesystem::rename(target, old);
  std::filesystem::rename(built, target);
  std::filesystem::remove_all(old, error);
}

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
  PartialFolder partial(target);
  for (const Figure* figure : document.figures()) draw_figure(*figure, partial.path(), gnuplot, options.png);
  write_text(partial.path() / "report.md", render_markdown(document));
  write_text(partial.path() / "index.html", render_html(document));
  write_report_file(partial.path() / "report.h5", provenance, document, summary.missing_inputs);
  move_into_place(partial.path(), target);
  partial.mark_done();
  summary.figures = document.figures().size();
  return summary;
}

}  // namespace gnssguard::report
