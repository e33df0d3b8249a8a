// The rows of the stage registry. Adding a stage: one row here, its functions in stage_commands.hpp
// and its run file (docs/design.md, "How to add a stage").
#include "stage/stage_registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <utility>

#include "core/error.hpp"
#include "stage/stage_commands.hpp"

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
InputRole input_unless(std::string role, std::string file_name, std::string writer_stage,
                       std::string option) {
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

/// attack-inject's label.h5: read only for scenarios with onsets = N (their test drives), so it may be
/// left out or not exist; the driver passes it only then (a run without drawn onsets, and its
/// provenance, stay as they were, and a label sweep leaves attack-inject shared).
InputRole drawn_onsets_label() {
  InputRole input_role = input("label", "label.h5", "label");
  input_role.required = false;
  input_role.may_be_missing = true;
  input_role.only_for_drawn_onsets = true;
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

StageRow folder_row(std::string name, std::vector<InputRole> inputs, std::string output_name,
                    OutputPlace place) {
  StageRow stage_row = row(std::move(name), std::move(inputs), std::move(output_name));
  stage_row.output_is_folder = true;
  stage_row.output_place = place;
  return stage_row;
}

/// What the stage does: its --help text and its functions (stage/stage_commands.hpp).
StageRow does(StageRow stage_row, std::string description, CheckSettingsFunction check_settings,
              AddOptionsFunction add_options, RunStageFunction run) {
  stage_row.description = std::move(description);
  stage_row.check_settings = check_settings;
  stage_row.add_options = add_options;
  stage_row.run = run;
  return stage_row;
}

}  // namespace

const std::vector<StageRow>& stage_rows() {
  // Input order is provenance order: changing it makes every existing output look out of date.
  static const std::vector<StageRow> rows = {
      does(folder_row("synth", {}, "synth", OutputPlace::run_folder),
           "Write synthetic drives as a comma2k19-shaped tree of .npy files (gnssguard's default data):\n"
           "--out DIR [--road freeway|urban|FILE.toml] [--segments N] [--seed S]; manifest table [synth].\n"
           "Calibration: --calibrate REAL_SEGMENT_DIR [--compare SYNTHETIC_SEGMENT_DIR] prints their "
           "statistics.\n"
           "KML: --write-kml FILE writes the road's first branch (the freeway exit ramp) as a LineString.",
           check_synth_settings, add_synth_options, run_synth_stage),
      does(row("ingest", {data_folder()}, "ingest.h5"),
           "Read every comma2k19 segment below a folder (dataset root, chunk, route or segment), or with "
           "[ingest] format = \"csv\" a drive's CSV logs, into ingest.h5:\n"
           "u-blox GNSS, CAN speed and steering, IMU accelerometer, and gyro, wheel speed and global_pose "
           "when present.\n"
           "Manifest table: [ingest].",
           check_ingest_settings, nullptr, run_ingest_stage),
      does(row("align", {input("ingest", "ingest.h5", "ingest")}, "align.h5"),
           "Interpolate CAN speed, steering and IMU (and gyro) linearly at each u-blox fix's boot time (+ "
           "latency_s);\n"
           "dt_s from utc_timestamp; steps longer than gap_factor x the epoch marked as gaps; fixes "
           "outside the\n"
           "CAN/IMU span dropped (counted), never extrapolated; the rear wheel speeds, where logged, "
           "averaged\n"
           "over the epoch around each fix. Manifest table: [align].",
           check_align_settings, nullptr, run_align_stage),
      does(row("label", {input("align", "align.h5", "align")}, "label.h5"),
           "Build the training table: one sample per step (fix i -> i+1 of a segment), the chosen features "
           "at fix i,\n"
           "the Haversine step distance as target, chronological or per-segment splits, and min-max "
           "normalisation\n"
           "fitted on the training split. Manifest table: [label].",
           check_label_settings, nullptr, run_label_stage),
      does(row("train", {input("label", "label.h5", "label")}, "model.h5"),
           "Train the LSTM step-distance predictor (paper: 50 units, Adam lr 0.01, batch 50, 100 epochs, "
           "MAE) on the\n"
           "training split, scoring the validation split each epoch; with [train.search], search "
           "hyperparameters with\n"
           "NLopt first and keep the best. Manifest table: [train] and [train.search].",
           check_train_settings, nullptr, run_train_stage),
      does(row("evaluate", {input("model", "model.h5", "train"), input("label", "label.h5", "label")},
               "evaluate.h5"),
           "Evaluate the LSTM on the validation and test splits: MAE, RMSE (the real one), max, min, "
           "percentiles,\n"
           "histogram, threshold terms; baselines on the same samples (CAN speed x dt, scaled, linear "
           "regression,\n"
           "GNSS speed x dt for reference); the LSTM retrained over [evaluate].seeds; per-step latency.\n"
           "Manifest table: [evaluate].",
           check_evaluate_settings, nullptr, run_evaluate_stage),
      does(row("attack-inject", {input("align", "align.h5", "align"), drawn_onsets_label()}, "attacks.h5"),
           "Inject spoofing attacks into aligned drives: route (KML/GPX/CSV; naive or at true speed), "
           "turn_by_turn,\n"
           "overshoot, stop, start, wrong_turn, jump, drift, rotate, replay, freeze. Scenarios are\n"
           "[[attack-inject.scenario]] tables; a numeric parameter given as a list expands into one scenario "
           "per value;\n"
           "onsets = N draws N onsets over label.h5's test drives (--label), each its own scenario.",
           check_attack_inject_settings, nullptr, run_attack_inject_stage),
      does(row("detect",
               {input("model", "model.h5", "train"), input("evaluate", "evaluate.h5", "evaluate"),
                input_unless("attacks", "attacks.h5", "attack-inject", "--trace"),
                input("align", "align.h5", "align"), input("label", "label.h5", "label")},
               "detect.h5"),
           "Run the detectors (paper: |GNSS step - LSTM step| > 1.5 m + validation max error; calibrated "
           "thresholds;\n"
           "CUSUM; displacement and heading vs dead reckoning) on every attack scenario and on the clean "
           "test split;\n"
           "metrics, false alarms per hour, ROC, equal-false-alarm comparison, latency. Manifest table: "
           "[detect].\n"
           "External trace: --trace FILE scores your own spoofed track too; with --trace, --attacks may be "
           "left out.\n"
           "FILE is a route (.kml/.gpx/.csv: one vertex per fix from the onset, needs --segment) or an HDF5 "
           "file with\n"
           "the attacks.h5 layout (each scenario names its segment and onset).",
           check_detect_settings, add_detect_options, run_detect_stage),
      does(folder_row("report",
                      {noted_if_missing("align", "align.h5", "align"),
                       noted_if_missing("label", "label.h5", "label"),
                       noted_if_missing("model", "model.h5", "train"),
                       noted_if_missing("evaluate", "evaluate.h5", "evaluate"),
                       noted_if_missing("attacks", "attacks.h5", "attack-inject"),
                       noted_if_missing("detect", "detect.h5", "detect")},
                      "report", OutputPlace::report_folder),
           "Write a report folder: index.html and report.md with the paper's numbers beside ours, baselines, "
           "seeds,\n"
           "threshold ablation and attack suite tables, and gnuplot figures (SVG, PNG, .dat, .gp). Every "
           "input is\n"
           "optional: a missing one is noted in the report, not an error. --out: the report folder. Manifest "
           "table: [report].",
           check_report_settings, nullptr, run_report_stage),
  };
  return rows;
}

const StageRow& stage_row(const std::string& stage, const std::string& source) {
  for (const StageRow& row : stage_rows()) {
    if (row.name == stage) return row;
  }
  throw ConfigError(source, stage, not_a_stage_reason(stage));
}

std::string not_a_stage_reason(const std::string& stage) {
  return fmt::format("\"{}\" is not a stage; the stages are {}", stage, fmt::join(all_stage_names(), ", "));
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
