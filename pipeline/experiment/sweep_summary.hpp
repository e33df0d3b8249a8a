// The summary table of a sweep: one row per run, the axis values and the run's key results read from
// its outputs (model.h5, evaluate.h5, detect.h5), written as runs/<experiment>/sweep.csv and sweep.h5.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiment/experiment.hpp"
#include "experiment/sweep.hpp"

namespace gnssguard {

struct NamedValue {
  std::string name;  ///< e.g. "test_mae_m", "paper_detection_rate"
  double value = 0.0;
};

/// The key results of one run, from the outputs of `plans` that are listed in `outputs_to_read`
/// (the driver passes only outputs whose provenance matches the run, so no cell comes from a stale
/// file): training seconds and best epoch; validation and test MAE, RMSE, max and p99 of the LSTM and
/// the seed spread; per detector its threshold, detection rate over the scenarios, mean time to
/// detect and false alarms per hour on clean drives.
std::vector<NamedValue> read_run_results(const std::vector<StagePlan>& plans,
                                         const std::vector<std::filesystem::path>& outputs_to_read);

/// How a run of a sweep ended, as sweep.csv and sweep.h5 /runs/status write it (run_status_name).
enum class RunStatus {
  ok,
  failed,
  not_run,  ///< after a failure with on_failure = "stop", or (Slurm) its job has not ended well
};

/// "ok", "failed", "not_run".
const char* run_status_name(RunStatus status);

struct SweepRow {
  std::string run_id;
  RunStatus status = RunStatus::ok;
  std::string failed_stage;  ///< for failed
  int exit_code = 0;         ///< for failed: the stage's exit code (2 configuration, 3 data, 4 numerics, ...)
  std::vector<std::string> value_texts;              ///< per axis
  std::vector<std::optional<double>> value_numbers;  ///< per axis
  std::vector<NamedValue> results;
};

struct SweepTable {
  std::vector<std::string> axis_keys;
  std::vector<SweepRow> rows;

  /// Every result name of any row, in order of first appearance (rows may differ, e.g. a detector axis).
  std::vector<std::string> result_names() const;
  /// The axes whose values are all scalar numbers: these are also columns of sweep.h5's /table.
  std::vector<std::size_t> numeric_axes() const;
};

/// CSV: run, status, failed_stage, exit_code, one column per axis, one per result; a missing result is empty.
std::string format_sweep_csv(const SweepTable& table);

/// Writes sweep.csv and sweep.h5 (docs/hdf5-schema.md), each atomically.
void write_sweep_summary(const SweepTable& table, const SweepSpec& spec, const std::string& manifest_source,
                         const std::filesystem::path& csv_path, const std::filesystem::path& h5_path);

}  // namespace gnssguard
