// The stage commands, row for row with stage_registry.cpp (a test checks that they match).
#include "stage/stage_commands.hpp"

#include "core/error.hpp"

namespace gnssguard {

const std::vector<StageCommand>& stage_commands() {
  static const std::vector<StageCommand> commands = {
      {"synth",
       "Write synthetic drives as a comma2k19-shaped tree of .npy files (gnssguard's default data):\n"
       "--out DIR [--road freeway|urban|FILE.toml] [--segments N] [--seed S]; manifest table [synth].\n"
       "Calibration: --calibrate REAL_SEGMENT_DIR [--compare SYNTHETIC_SEGMENT_DIR] prints their statistics.\n"
       "KML: --write-kml FILE writes the road's first branch (the freeway exit ramp) as a LineString.",
       check_synth_settings, add_synth_options, run_synth_stage},
      {"ingest",
       "Read every comma2k19 segment below a folder (dataset root, chunk, route or segment) into ingest.h5:\n"
       "u-blox GNSS, CAN speed and steering, IMU accelerometer, and gyro, wheel speed and global_pose when present.\n"
       "Manifest table: [ingest].",
       check_ingest_settings, nullptr, run_ingest_stage},
      {"align",
       "Interpolate CAN speed, steering and IMU (and gyro) linearly at each u-blox fix's boot time (+ latency_s);\n"
       "dt_s from utc_timestamp; steps longer than gap_factor x nominal_step_s marked as gaps; fixes outside the\n"
       "CAN/IMU span dropped (counted), never extrapolated. Manifest table: [align].",
       check_align_settings, nullptr, run_align_stage},
      {"label",
       "Build the training table: one sample per step (fix i -> i+1 of a segment), the chosen features at fix i,\n"
       "the Haversine step distance as target, chronological or per-segment splits, and min-max normalisation\n"
       "fitted on the training split. Manifest table: [label].",
       check_label_settings, nullptr, run_label_stage},
      {"train",
       "Train the LSTM step-distance predictor (paper: 50 units, Adam lr 0.01, batch 50, 100 epochs, MAE) on the\n"
       "training split, scoring the validation split each epoch; with [train.search], search hyperparameters with\n"
       "NLopt first and keep the best. Manifest table: [train] and [train.search].",
       check_train_settings, nullptr, run_train_stage},
      {"evaluate",
       "Evaluate the LSTM on the validation and test splits: MAE, RMSE (the real one), max, min, percentiles,\n"
       "histogram, threshold terms; baselines on the same samples (CAN speed x dt, scaled, linear regression,\n"
       "GNSS speed x dt for reference); the LSTM retrained over [evaluate].seeds; per-step latency.\n"
       "Manifest table: [evaluate].",
       check_evaluate_settings, nullptr, run_evaluate_stage},
      {"attack-inject",
       "Inject spoofing attacks into aligned drives: route (KML/GPX/CSV; naive or at true speed), turn_by_turn,\n"
       "overshoot, stop, start, wrong_turn, jump, drift, rotate, replay, freeze. Scenarios are\n"
       "[[attack-inject.scenario]] tables; a numeric parameter given as a list expands into one scenario per value.",
       check_attack_inject_settings, nullptr, run_attack_inject_stage},
      {"detect",
       "Run the detectors (paper: |GNSS step - LSTM step| > 1.5 m + validation max error; calibrated thresholds;\n"
       "CUSUM; displacement and heading vs dead reckoning) on every attack scenario and on the clean test split;\n"
       "metrics, false alarms per hour, ROC, equal-false-alarm comparison, latency. Manifest table: [detect].\n"
       "External trace: --trace FILE scores your own spoofed track too; with --trace, --attacks may be left out.\n"
       "FILE is a route (.kml/.gpx/.csv: one vertex per fix from the onset, needs --segment) or an HDF5 file with\n"
       "the attacks.h5 layout (each scenario names its segment and onset).",
       check_detect_settings, add_detect_options, run_detect_stage},
      {"report",
       "Write a report folder: index.html and report.md with the paper's numbers beside ours, baselines, seeds,\n"
       "threshold ablation and attack suite tables, and gnuplot figures (SVG, PNG, .dat, .gp). Every input is\n"
       "optional: a missing one is noted in the report, not an error. --out: the report folder. Manifest table: [report].",
       check_report_settings, nullptr, run_report_stage},
  };
  return commands;
}

const StageCommand& stage_command(const std::string& stage) {
  for (const StageCommand& command : stage_commands()) {
    if (command.stage == stage) return command;
  }
  throw ConfigError("", stage, "not a stage");
}

}  // namespace gnssguard
