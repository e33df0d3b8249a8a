// Reading each run's key results and writing the sweep's table as CSV and HDF5.
#include "experiment/sweep_summary.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "io/hdf5_writer.hpp"
#include "schema/detect_file.hpp"
#include "schema/evaluate_file.hpp"
#include "schema/model_file.hpp"
#include "schema/named_matrix.hpp"
#include "schema/sweep_file.hpp"

namespace gnssguard {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const StagePlan* plan_of(const std::vector<StagePlan>& plans, const std::string& stage,
                         const std::vector<std::filesystem::path>& outputs_to_read) {
  for (const StagePlan& plan : plans) {
    if (plan.stage != stage) continue;
    const bool readable =
        std::find(outputs_to_read.begin(), outputs_to_read.end(), plan.output) != outputs_to_read.end();
    return readable ? &plan : nullptr;
  }
  return nullptr;
}

void add_training_results(const TrainedModel& model, std::vector<NamedValue>& results) {
  const std::vector<double>& validation_loss = model.validation_loss;
  const int best_epoch = model.best_epoch;
  results.push_back({"train_seconds", model.seconds});
  results.push_back({"epochs_run", static_cast<double>(model.train_loss.size())});
  results.push_back({"best_epoch", static_cast<double>(best_epoch)});
  const bool has_best = best_epoch >= 1 && static_cast<std::size_t>(best_epoch) <= validation_loss.size();
  results.push_back(
      {"best_validation_loss", has_best ? validation_loss[static_cast<std::size_t>(best_epoch - 1)] : kNaN});
}

/// The named column at `row`, NaN when the file has no such column (an older or partial output).
double value_or_nan(const NamedMatrix& table, Eigen::Index row, const std::string& name) {
  const auto column = table.find_column(name);
  return column && row < table.values.rows() ? table.values(row, *column) : kNaN;
}

void add_evaluation_results(const EvaluateResult& evaluation, std::vector<NamedValue>& results) {
  for (const SplitEvaluationRecord& split : evaluation.splits) {  // validation, then test
    const auto lstm = split.metrics.find_row("lstm");
    if (!lstm) continue;
    for (const char* metric : {"mae_m", "rmse_m", "max_m", "p99_m"}) {
      results.push_back({split.name + "_" + metric, value_or_nan(split.metrics, *lstm, metric)});
    }
  }
  if (evaluation.seed_spread) {
    const NamedMatrix& summary = evaluation.seed_spread->summary;
    results.push_back({"seeds_mae_mean_m", value_or_nan(summary, 0, "mae_m")});
    results.push_back({"seeds_mae_sd_m", value_or_nan(summary, 1, "mae_m")});
    results.push_back({"seeds_max_mean_m", value_or_nan(summary, 0, "max_m")});
  }
}

void add_detection_results(const DetectResult& detection, std::vector<NamedValue>& results) {
  const std::vector<std::string>& row_detector = detection.result_detector;
  const Eigen::MatrixXd& table = detection.results.values;
  const Eigen::Index detected_column = detection.results.column_index("detected");
  const Eigen::Index time_column = detection.results.column_index("time_to_detect_s");
  for (std::size_t d = 0; d < detection.detectors.size(); ++d) {
    const std::string& detector = detection.detectors[d].id;
    results.push_back({detector + "_threshold", detection.detectors[d].threshold});
    double scenarios = 0.0, detected = 0.0, time_sum_s = 0.0;
    for (std::size_t r = 0; r < row_detector.size() && static_cast<Eigen::Index>(r) < table.rows(); ++r) {
      if (row_detector[r] != detector) continue;
      const auto row = static_cast<Eigen::Index>(r);
      scenarios += 1.0;
      if (table(row, detected_column) > 0.5) {
        detected += 1.0;
        time_sum_s += table(row, time_column);
      }
    }
    results.push_back({detector + "_detection_rate", scenarios > 0.0 ? detected / scenarios : kNaN});
    results.push_back({detector + "_mean_time_to_detect_s", detected > 0.0 ? time_sum_s / detected : kNaN});
    results.push_back({detector + "_false_alarms_per_hour", detection.clean[d].false_alarms_per_hour});
  }
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

/// One unit per column, comma-separated as detect.h5's /results/table does; axis values and counts are "1".
std::string column_units(const std::string& column) {
  if (column.ends_with("_per_hour")) return "1/h";
  if (column.ends_with("_m")) return "m";
  if (column.ends_with("_s") || column.ends_with("_seconds")) return "s";
  return "1";
}

std::optional<double> result_of(const SweepRow& row, const std::string& name) {
  for (const NamedValue& value : row.results) {
    if (value.name == name) return value.value;
  }
  return std::nullopt;
}

}  // namespace

const char* run_status_name(RunStatus status) {
  switch (status) {
    case RunStatus::ok:
      return "ok";
    case RunStatus::failed:
      return "failed";
    case RunStatus::not_run:
      return "not_run";
  }
  return "ok";  // unreachable: every enumerator is named above
}

std::vector<NamedValue> read_run_results(const std::vector<StagePlan>& plans,
                                         const std::vector<std::filesystem::path>& outputs_to_read) {
  std::vector<NamedValue> results;
  if (const StagePlan* train = plan_of(plans, "train", outputs_to_read)) {
    add_training_results(read_model_file(train->output), results);
  }
  if (const StagePlan* evaluate = plan_of(plans, "evaluate", outputs_to_read)) {
    add_evaluation_results(read_evaluate_file(evaluate->output), results);
  }
  if (const StagePlan* detect = plan_of(plans, "detect", outputs_to_read)) {
    add_detection_results(read_detect_file(detect->output), results);
  }
  return results;
}

std::vector<std::string> SweepTable::result_names() const {
  std::vector<std::string> names;
  for (const SweepRow& row : rows) {
    for (const NamedValue& value : row.results) {
      if (std::find(names.begin(), names.end(), value.name) == names.end()) names.push_back(value.name);
    }
  }
  return names;
}

std::vector<std::size_t> SweepTable::numeric_axes() const {
  std::vector<std::size_t> axes;
  for (std::size_t a = 0; a < axis_keys.size(); ++a) {
    const bool numeric = std::all_of(rows.begin(), rows.end(),
                                     [&](const SweepRow& row) { return row.value_numbers[a].has_value(); });
    if (numeric && !rows.empty()) axes.push_back(a);
  }
  return axes;
}

std::string format_sweep_csv(const SweepTable& table) {
  const std::vector<std::string> results = table.result_names();
  std::vector<std::string> lines;
  std::vector<std::string> header = {"run", "status", "failed_stage", "exit_code"};
  for (const std::string& key : table.axis_keys) header.push_back(csv_field(key));
  for (const std::string& name : results) header.push_back(csv_field(name));
  lines.push_back(fmt::format("{}", fmt::join(header, ",")));
  for (const SweepRow& row : table.rows) {
    std::vector<std::string> fields = {csv_field(row.run_id), run_status_name(row.status),
                                       csv_field(row.failed_stage), std::to_string(row.exit_code)};
    for (const std::string& value : row.value_texts) fields.push_back(csv_field(value));
    for (const std::string& name : results) {
      const std::optional<double> value = result_of(row, name);
      fields.push_back(value && std::isfinite(*value) ? fmt::format("{}", *value) : std::string());
    }
    lines.push_back(fmt::format("{}", fmt::join(fields, ",")));
  }
  return fmt::format("{}\n", fmt::join(lines, "\n"));
}

void write_sweep_summary(const SweepTable& table, const SweepSpec& spec, const std::string& manifest_source,
                         const std::filesystem::path& csv_path, const std::filesystem::path& h5_path) {
  write_text_file_atomically(csv_path, format_sweep_csv(table), "the sweep table");

  Hdf5Writer writer(h5_path);
  std::vector<std::string> ids, statuses, failed_stages;
  std::vector<std::int64_t> exit_codes;
  for (const SweepRow& row : table.rows) {
    ids.push_back(row.run_id);
    statuses.push_back(run_status_name(row.status));
    failed_stages.push_back(row.failed_stage);
    exit_codes.push_back(row.exit_code);
  }
  writer.write(sweep_file::kRunsId, ids, {"1", {}, "run folder under runs/<experiment>/"});
  writer.write(sweep_file::kRunsStatus, statuses, {"1", {}, "ok, failed or not_run"});
  writer.write(sweep_file::kRunsFailedStage, failed_stages,
               {"1", {}, "the stage that failed, empty otherwise"});
  writer.write(sweep_file::kRunsExitCode, exit_codes,
               {"1", {}, "the failed stage's exit code (2 config, 3 data, 4 numerics), 0 otherwise"});
  for (std::size_t a = 0; a < table.axis_keys.size(); ++a) {
    std::vector<std::string> values;
    for (const SweepRow& row : table.rows) values.push_back(row.value_texts[a]);
    writer.write(std::string(sweep_file::kAxes) + "/" + table.axis_keys[a], values,
                 {"1", {}, "axis value of each run (as in the run id)"});
  }
  std::vector<std::string> columns;
  for (std::size_t a : table.numeric_axes()) columns.push_back(table.axis_keys[a]);
  const std::vector<std::string> results = table.result_names();
  columns.insert(columns.end(), results.begin(), results.end());
  if (!columns.empty()) {
    Eigen::MatrixXd values(static_cast<Eigen::Index>(table.rows.size()),
                           static_cast<Eigen::Index>(columns.size()));
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      const SweepRow& row = table.rows[r];
      std::size_t c = 0;
      for (std::size_t a : table.numeric_axes())
        values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c++)) = *row.value_numbers[a];
      for (const std::string& name : results) {
        values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c++)) =
            result_of(row, name).value_or(kNaN);
      }
    }
    std::vector<std::string> units;
    for (const std::string& column : columns) units.push_back(column_units(column));
    writer.write(sweep_file::kTable, values,
                 {fmt::format("{}", fmt::join(units, ",")), columns,
                  "one row per run: numeric axes, then results; NaN where a run has no such result"});
  }
  std::int64_t failed = 0;
  for (const SweepRow& row : table.rows) failed += row.status == RunStatus::failed ? 1 : 0;
  writer.set_attribute("/", "manifest", manifest_source);
  writer.set_attribute("/", "mode", std::string(spec.mode == SweepMode::grid ? "grid" : "zip"));
  writer.set_attribute("/", "axes", table.axis_keys);
  writer.set_attribute("/", "runs", static_cast<std::int64_t>(table.rows.size()));
  writer.set_attribute("/", "failed", failed);
  writer.commit();
}

}  // namespace gnssguard
