// The rows of the stage registry. Adding a stage: one row here, one entry in stage_commands.cpp and
// its run file (docs/design.md, "How to add a stage").
#include "stage/stage_registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <utility>

#include "core/error.hpp"

namespace gnssguard {

namespace {

/// A required input: the output `file_name` of `writer_stage`, given as `--<role>`.
InputRole input(std::string role, std::string file_name, std::string writer_stage) {
  InputRole input_role;
  input_role.role = std::move(role);
  input_role.file_name = std::move(file_name);
  input_role.writer_stage = std::move(writer_stage);
  return input_role;
}

/// Required unless `option` is given (detect's attacks.h5 with --trace).
InputRole input_unless(std::string role, std::string file_name, std::string writer_stage, std::string option) {
  InputRole input_role = input(std::move(role), std::move(file_name), std::move(writer_stage));
  input_role.optional_with = std::move(option);
  return input_role;
}

/// Optional, and a path that does not exist is noted rather than an error (the report's inputs).
InputRole noted_if_missing(std::string role, std::string file_name, std::string writer_stage) {
  InputRole input_role = input(std::move(role), std::move(file_name), std::move(writer_stage));
  input_role.required = false;
  input_role.may_be_missing = true;
  return input_role;
}

/// ingest's data folder: synth's tree, or --data-root / GNSSGUARD_DATA when not given.
InputRole data_folder() {
  InputRole input_role = input("data", "synth", "synth");
  input_role.from_data_root = true;
  return input_role;
}

StageRow row(std::string name, std::vector<InputRole> inputs, std::string output_name) {
  StageRow stage_row;
  stage_row.name = std::move(name);
  stage_row.inputs = std::move(inputs);
  stage_row.output_name = std::move(output_name);
  return stage_row;
}

StageRow folder_row(std::string name, std::vector<InputRole> inputs, std::string output_name, OutputPlace place) {
  StageRow stage_row = row(std::move(name), std::move(inputs), std::move(output_name));
  stage_row.output_is_folder = true;
  stage_row.output_place = place;
  return stage_row;
}

}  // namespace

const std::vector<StageRow>& stage_rows() {
  // Input order is provenance order: changing it makes every existing output look out of date.
  static const std::vector<StageRow> rows = {
      folder_row("synth", {}, "synth", OutputPlace::run_folder),
      row("ingest", {data_folder()}, "ingest.h5"),
      row("align", {input("ingest", "ingest.h5", "ingest")}, "align.h5"),
      row("label", {input("align", "align.h5", "align")}, "label.h5"),
      row("train", {input("label", "label.h5", "label")}, "model.h5"),
      row("evaluate", {input("model", "model.h5", "train"), input("label", "label.h5", "label")}, "evaluate.h5"),
      row("attack-inject", {input("align", "align.h5", "align")}, "attacks.h5"),
      row("detect",
          {input("model", "model.h5", "train"), input("evaluate", "evaluate.h5", "evaluate"),
           input_unless("attacks", "attacks.h5", "attack-inject", "--trace"), input("align", "align.h5", "align"),
           input("label", "label.h5", "label")},
          "detect.h5"),
      folder_row("report",
                 {noted_if_missing("align", "align.h5", "align"), noted_if_missing("label", "label.h5", "label"),
                  noted_if_missing("model", "model.h5", "train"), noted_if_missing("evaluate", "evaluate.h5", "evaluate"),
                  noted_if_missing("attacks", "attacks.h5", "attack-inject"), noted_if_missing("detect", "detect.h5", "detect")},
                 "report", OutputPlace::report_folder),
  };
  return rows;
}

const StageRow& stage_row(const std::string& stage) {
  for (const StageRow& row : stage_rows()) {
    if (row.name == stage) return row;
  }
  throw ConfigError("", stage, fmt::format("not a stage; the stages are {}", fmt::join(all_stage_names(), ", ")));
}

const std::vector<std::string>& all_stage_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    for (const StageRow& row : stage_rows()) list.push_back(row.name);
    return list;
  }();
  return names;
}

std::string input_role_option(const InputRole& role) { return "--" + role.role; }

}  // namespace gnssguard
