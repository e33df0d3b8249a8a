// Which --in file is which stage's output, and reading all that are present.
#include <fmt/format.h>

#include "core/error.hpp"
#include "io/provenance_attributes.hpp"
#include "report/report_data.hpp"

namespace gnssguard::report {

const std::vector<std::pair<std::string, std::string>>& input_roles() {
  static const std::vector<std::pair<std::string, std::string>> roles = {
      {"align", "align.h5"},       {"label", "label.h5"},           {"train", "model.h5"},
      {"evaluate", "evaluate.h5"}, {"attack-inject", "attacks.h5"}, {"detect", "detect.h5"}};
  return roles;
}

namespace {

std::string role_of_missing_file(const std::filesystem::path& path) {
  for (const auto& [role, file_name] : input_roles()) {
    if (path.filename() == file_name) return role;
  }
  throw ConfigError("", "--in", fmt::format("{} does not exist and its name is none of align.h5, label.h5, model.h5, "
                                            "evaluate.h5, attacks.h5, detect.h5, so the report cannot tell what is missing",
                                            path.string()));
}

std::string role_of_existing_file(const std::filesystem::path& path, const Provenance& provenance) {
  for (const auto& [role, file_name] : input_roles()) {
    if (provenance.stage == role) return role;
  }
  throw DataError(path.string(), "/", fmt::format("written by stage '{}'; the report reads the outputs of align, label, "
                                                  "train, evaluate, attack-inject and detect", provenance.stage));
}

}  // namespace

std::vector<InputFile> classify_inputs(const std::vector<std::filesystem::path>& paths) {
  std::vector<InputFile> files;
  for (const auto& [role, file_name] : input_roles()) files.push_back({role, file_name, false, false, std::nullopt});
  std::vector<bool> given(files.size(), false);
  for (const auto& path : paths) {
    InputFile file;
    file.path = path;
    file.given = true;
    std::error_code error;
    if (std::filesystem::is_regular_file(path, error)) {
      file.present = true;
      file.provenance = read_provenance(path);
      file.role = role_of_existing_file(path, *file.provenance);
    } else {
      file.role = role_of_missing_file(path);
    }
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (files[i].role != file.role) continue;
      if (given[i]) {
        throw ConfigError("", "--in", fmt::format("two inputs for {}: {} and {}", file.role, files[i].path.string(), path.string()));
      }
      given[i] = true;
      files[i] = std::move(file);
      break;
    }
  }
  return files;
}

ReportData read_report_data(const std::vector<std::filesystem::path>& paths) {
  ReportData data;
  data.inputs = classify_inputs(paths);
  for (const InputFile& file : data.inputs) {
    if (!file.present) continue;
    if (file.role == "align") data.align = read_align_data(file.path);
    if (file.role == "label") data.label = read_label_data(file.path);
    if (file.role == "train") data.model = read_model_data(file.path);
    if (file.role == "evaluate") data.evaluate = read_evaluate_data(file.path);
    if (file.role == "attack-inject") data.attacks = read_attacks_data(file.path);
    if (file.role == "detect") data.detect = read_detect_data(file.path);
  }
  return data;
}

}  // namespace gnssguard::report
