// Locating the report's inputs (their roles come from the registry) and reading all that are present.
#include <fmt/format.h>

#include "core/error.hpp"
#include "io/provenance_attributes.hpp"
#include "report/report_data.hpp"

namespace gnssguard::report {

std::vector<InputFile> locate_inputs(const std::vector<ReportInput>& inputs) {
  std::vector<InputFile> files;
  for (const ReportInput& input : inputs) {
    InputFile file{input.role, input.writer_stage, input.file_name, input.path, !input.path.empty(),
                   false,      std::nullopt};
    if (!file.given) file.path = input.file_name;
    std::error_code error;
    if (file.given && std::filesystem::is_regular_file(input.path, error)) {
      file.present = true;
      file.provenance = read_provenance(input.path);
      if (file.provenance->stage != input.writer_stage) {
        throw DataError(input.path.string(), "/",
                        fmt::format("written by stage '{}', but given as --{} (the output of {})",
                                    file.provenance->stage, input.role, input.writer_stage));
      }
    }
    files.push_back(std::move(file));
  }
  return files;
}

ReportData read_report_data(const std::vector<ReportInput>& inputs) {
  ReportData data;
  data.inputs = locate_inputs(inputs);
  for (const InputFile& file : data.inputs) {
    if (!file.present) continue;
    if (file.role == "align") data.align = read_align_data(file.path);
    if (file.role == "label") data.label = read_label_data(file.path);
    if (file.role == "model") data.model = read_model_data(file.path);
    if (file.role == "evaluate") data.evaluate = read_evaluate_data(file.path);
    if (file.role == "attacks") data.attacks = read_attacks_data(file.path);
    if (file.role == "detect") data.detect = read_detect_data(file.path);
  }
  return data;
}

}  // namespace gnssguard::report
