// report.h5 (report): the report folder's provenance (what the driver compares to decide whether
// to re-run) and a summary of what the report holds. Layout in docs/hdf5-schema.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/provenance.hpp"

namespace gnssguard::report_file {
inline constexpr const char* kSummary = "/summary";
inline constexpr const char* kFigureNames = "/summary/figure_names";
}  // namespace gnssguard::report_file

namespace gnssguard {

struct ReportFileContent {
  std::vector<std::string> figure_names;    ///< one per figure drawn
  std::vector<std::string> missing_inputs;  ///< the writer stages of the inputs not given or not there
};

void write_report_file(const std::filesystem::path& output, const ReportFileContent& content,
                       const Provenance& provenance);

}  // namespace gnssguard
