// What the report reads from each stage's HDF5 file (docs/hdf5-schema.md), as plain values. Every
// number in the report comes from here; nothing is typed in except the paper's own (paper_reference.hpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/provenance.hpp"
#include "schema/detect_file.hpp"
#include "schema/model_file.hpp"
#include "schema/named_matrix.hpp"

namespace gnssguard::report {

/// A matrix with named rows and columns (evaluate `/metrics/<split>`, detect `/results/table`); rows
/// without a row-name dataset are numbered "0", "1", ….
using NamedTable = NamedMatrix;

struct AlignData {
  std::vector<std::string> segment_sources;  ///< the `source` attribute of each segment
  std::int64_t fixes = 0;
  std::int64_t gaps = 0;
};

struct LabelData {
  Eigen::VectorXd target_step_m;
  std::vector<std::int64_t> split;  ///< 0 train, 1 validation, 2 test
  std::string gap_policy;
};

using SearchTrace = ModelSearchTrace;
using ModelData = ModelHistory;  ///< model.h5 as schema/model_file's read_model_history reads it

struct SplitPredictions {
  Eigen::VectorXd target_step_m;
  Eigen::VectorXd predicted_step_m;
  Eigen::VectorXd abs_error_m;
};

struct Histogram {
  Eigen::VectorXd bin_edges_m;
  Eigen::VectorXd counts;
};

struct EvaluateData {
  std::map<std::string, SplitPredictions> predictions;  ///< by split name
  std::map<std::string, NamedTable> metrics;
  std::map<std::string, Histogram> histograms;
  std::map<std::string, NamedTable> threshold_terms;  ///< one row "lstm"
  std::optional<NamedTable> seed_metrics;             ///< rows: the seeds
  std::optional<NamedTable> seed_summary;             ///< rows mean, sd, min, max
  std::string primary_split;
  std::string rmse_formula;
  std::optional<double> can_speed_scale;
  std::optional<double> step_latency_us_median;
};

struct AttackScenario {
  std::string name;
  std::string type;
  std::int64_t segment = 0;
  double onset_s = 0.0;
  double duration_s = 0.0;
  std::int64_t onset_fix = 0;
  Eigen::VectorXd t_boot_s;
  Eigen::VectorXd true_lat_deg, true_lon_deg;
  Eigen::VectorXd spoofed_lat_deg, spoofed_lon_deg;
  std::vector<std::uint8_t> attacked;
  Eigen::VectorXd offset_m;
  std::int64_t draw = -1;  ///< a draw of a scenario with many onsets (the many-onset table shows it)
};

struct AttacksData {
  std::vector<std::string> scenario_ids;  ///< the group names under /scenarios, matched by detect.h5
  std::vector<AttackScenario> scenarios;
};

struct DetectorInfo {
  std::string name;
  double threshold = 0.0;
  std::string threshold_rule;
  std::string units;
  std::string description;
  std::optional<double> false_alarms_per_hour;  ///< /clean/<d>
  std::optional<double> clean_hours;
  std::optional<double> alarm_events;
  std::optional<double> false_alarms_per_hour_upper95;   ///< exact 95 % Poisson bound
  std::optional<double> designed_false_alarms_per_hour;  ///< /detectors/<d>; absent or NaN: a rule
  std::optional<double> auc;                             ///< /roc/<d>
  Eigen::VectorXd roc_false_alarm_rate;
  Eigen::VectorXd roc_detection_probability;
  std::optional<double> step_us_median;  ///< /latency
  /// /clean/<d>/by_speed: each speed bin's middle (m/s) and the clean test scores' 99th percentile
  /// and maximum there as multiples of the threshold; empty when absent or the bin has no score.
  Eigen::VectorXd by_speed_mps, by_speed_p99_ratio, by_speed_max_ratio;
};

struct DetectorTrace {
  Eigen::VectorXd score;
  std::vector<std::uint8_t> alarm;
};

/// A spoofed track detect read from an external trace file (/scenarios/<id> with external = 1).
struct ExternalScenario {
  std::string id;
  std::string name;
  std::string source;
  std::int64_t segment = 0;
  std::int64_t onset_fix = 0;
};

/// /equal_far: every detector at common false-alarm budgets on the clean test drives.
struct EqualFalseAlarmData {
  NamedTable summary;  ///< rows: detector ids (one per budget), columns as in docs/hdf5-schema.md
  double clean_hours = 0.0;
  double resolution_per_hour = 0.0;
};

struct DetectData {
  std::vector<DetectorInfo> detectors;
  std::vector<ExternalScenario> external_scenarios;
  std::optional<EqualFalseAlarmData> equal_false_alarm;
  /// traces[scenario id][detector name]
  std::map<std::string, std::map<std::string, DetectorTrace>> traces;
  NamedTable results;  ///< rows "scenario / detector"
  std::vector<std::string> result_scenarios;
  std::vector<std::string> result_detectors;
  /// Names of the no-attack controls (/scenarios/<id> control = 1): their alarms are false alarms.
  std::vector<std::string> control_scenarios;
  /// Names of the drawn scenarios (/scenarios/<id> draw): summarised in /onsets, not one by one.
  std::set<std::string> drawn_scenarios;
  std::optional<OnsetSummaryRecord> onsets;  ///< /onsets

  const DetectorInfo* detector(const std::string& name) const;
  /// The results row of (scenario name, detector name), or -1.
  Eigen::Index result_row(const std::string& scenario, const std::string& detector) const;
};

/// One input of the report as the report stage's registry row names it (stage/stage_registry.hpp).
struct ReportInput {
  std::string role;            ///< align, label, model, evaluate, attacks, detect: the --<role> option
  std::string file_name;       ///< "model.h5": the writer's output name, shown in the report's notes
  std::string writer_stage;    ///< "train": the stage whose output it is
  std::filesystem::path path;  ///< empty when not given
};

/// One input file of the report: where it is and, when present, its provenance.
struct InputFile {
  std::string role;       ///< the registry's role (ReportInput::role)
  std::string stage;      ///< the stage that writes it: align, label, train, evaluate, attack-inject, detect
  std::string file_name;  ///< "model.h5"
  std::filesystem::path path;  ///< the file name when not given
  bool given = false;          ///< a path was given for the role
  bool present = false;        ///< given and the file exists
  std::optional<Provenance> provenance;
};

/// Everything the report shows; each part is absent when its file is.
struct ReportData {
  std::vector<InputFile> inputs;  ///< one per role of the report's registry row, in its order
  std::optional<AlignData> align;
  std::optional<LabelData> label;
  std::optional<ModelData> model;
  std::optional<EvaluateData> evaluate;
  std::optional<AttacksData> attacks;
  std::optional<DetectData> detect;

  const InputFile& input(const std::string& role) const;
};

AlignData read_align_data(const std::filesystem::path& path);
LabelData read_label_data(const std::filesystem::path& path);
ModelData read_model_data(const std::filesystem::path& path);
EvaluateData read_evaluate_data(const std::filesystem::path& path);
AttacksData read_attacks_data(const std::filesystem::path& path);
DetectData read_detect_data(const std::filesystem::path& path);

/// Each input with its provenance when its file exists. A file written by another stage than its
/// role's writer is a DataError naming the file and both stages (`--model detect.h5` is refused
/// instead of shown as the detect input).
std::vector<InputFile> locate_inputs(const std::vector<ReportInput>& inputs);

/// Reads every present input.
ReportData read_report_data(const std::vector<ReportInput>& inputs);

}  // namespace gnssguard::report
