// The report stage: every other stage's HDF5 output -> a folder with index.html, report.md, SVG/PNG
// figures drawn by gnuplot (each beside its .dat and .gp) and report.h5 holding the provenance.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "core/provenance.hpp"
#include "report/report_data.hpp"
#include "report/report_document.hpp"

namespace gnssguard::report {

/// Settings of the report stage ([report]).
struct ReportOptions {
  std::string title = "gnssguard report";  ///< page title; the experiment name is appended by the stage
  std::string gnuplot = "gnuplot";         ///< executable name (searched on PATH) or path
  bool png = true;                         ///< also draw each figure as PNG (pngcairo)
  std::string detector = "paper";          ///< the detector shown in Figure 9b and paper-versus-ours
  std::string manifest_file;               ///< where these came from: the file their errors name

  /// Reads [report] (unknown keys are errors), then validate().
  static ReportOptions from_manifest(ManifestSection section);
  /// Every setting checked; the first bad one is a ConfigError naming manifest_file and its key
  /// ("report.gnuplot").
  void validate() const;
};

/// The document for `data`: every section, with a "missing" note where an input is absent.
Document build_document(const ReportData& data, const ReportOptions& options);

struct ReportSummary {
  std::size_t figures = 0;
  std::vector<std::string> missing_inputs;  ///< writer stages of the inputs not given or not there
};

/// Reads `inputs` (the report row's roles; a role not given or whose file is missing becomes a
/// note), draws the figures and writes
/// `output_dir` atomically: built at its partial name, then swapped into place (io/atomic_output.hpp). A
/// missing gnuplot is a ConfigError naming report.gnuplot.
ReportSummary run_report(const std::vector<ReportInput>& inputs, const std::filesystem::path& output_dir,
                         const ReportOptions& options, const Provenance& provenance);

}  // namespace gnssguard::report
