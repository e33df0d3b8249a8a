// The rows of the stage registry. Adding a stage: one row here, one entry in stage_commands.cpp and
// its run file (docs/design.md, "How to add a stage").
#include "stage/stage_registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.hpp"

namespace gnssguard {

const std::vector<StageRow>& stage_rows() {
  // Input order is provenance order: changing it makes every existing output look out of date.
  static const std::vector<StageRow> rows = {
      {"synth", {}, "synth", true},
      {"ingest", {{"data", "synth", "synth", true, "", false, true}}, "ingest.h5"},
      {"align", {{"ingest", "ingest.h5", "ingest"}}, "align.h5"},
      {"label", {{"align", "align.h5", "align"}}, "label.h5"},
      {"train", {{"label", "label.h5", "label"}}, "model.h5"},
      {"evaluate", {{"model", "model.h5", "train"}, {"label", "label.h5", "label"}}, "evaluate.h5"},
      {"attack-inject", {{"align", "align.h5", "align"}}, "attacks.h5"},
      {"detect",
       {{"model", "model.h5", "train"},
        {"evaluate", "evaluate.h5", "evaluate"},
        {"attacks", "attacks.h5", "attack-inject", true, "--trace"},
        {"align", "align.h5", "align"},
        {"label", "label.h5", "label"}},
       "detect.h5"},
      {"report",
       {{"align", "align.h5", "align", false, "", true},
        {"label", "label.h5", "label", false, "", true},
        {"model", "model.h5", "train", false, "", true},
        {"evaluate", "evaluate.h5", "evaluate", false, "", true},
        {"attacks", "attacks.h5", "attack-inject", false, "", true},
        {"detect", "detect.h5", "detect", false, "", true}},
       "report", true, OutputPlace::report_folder},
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
