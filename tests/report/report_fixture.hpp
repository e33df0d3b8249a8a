// Small HDF5 files of a whole experiment, written to docs/hdf5-schema.md with Hdf5Writer, so the report
// tests run without the train/evaluate/attack/detect stages. Values a test changes are in FixtureValues.
#pragma once

#include <fmt/format.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/provenance.hpp"
#include "io/hdf5_writer.hpp"
#include "io/provenance_attributes.hpp"
#include "report/report_data.hpp"
#include "schema/detect_file.hpp"
#include "stage/stage_registry.hpp"

namespace gnssguard::report::testing {

struct FixtureValues {
  double lstm_rmse_m = 0.0311;
  double lstm_mae_m = 0.0222;
  double lstm_max_m = 0.0844;
  double lstm_min_m = 0.000071;
  double paper_threshold_m = 1.5844;
  double paper_step_us_median = 123.0;
  double exit_time_to_detect_s = 0.2;
  std::string segment_source = "/data/comma2k19/Chunk_1/b0c9d2329ad1606b|2018-07-27--06-03-57/3";
  int fixes = 120;
  int onset_fix = 60;
};

inline std::filesystem::path fresh_folder(const std::string& name) {
  const auto folder =
      std::filesystem::temp_directory_path() / fmt::format("gnssguard-report-test-{}-{}", name, getpid());
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

inline void stamp(Hdf5Writer& writer, const std::string& stage) {
  write_provenance(writer, make_provenance(stage, "[" + stage + "]\nsetting = 1\n", 7, {}));
}

inline DatasetAttributes units(const std::string& unit, std::vector<std::string> names = {}) {
  return DatasetAttributes{unit, std::move(names), ""};
}

inline Eigen::VectorXd constant(Eigen::Index n, double value) { return Eigen::VectorXd::Constant(n, value); }
inline Eigen::MatrixXd constant_matrix(Eigen::Index rows, Eigen::Index cols, double value) {
  return Eigen::MatrixXd::Constant(rows, cols, value);
}

inline Eigen::VectorXd ramp(int n, double first, double step) {
  return Eigen::VectorXd::LinSpaced(n, first, first + step * (n - 1));
}

/// A straight drive north at 25 m/s, 10 Hz.
inline Eigen::VectorXd track_lat_deg(int n) { return ramp(n, 37.4, 2.5 / 111195.0); }

inline void write_align(const std::filesystem::path& path, const FixtureValues& v) {
  Hdf5Writer writer(path);
  stamp(writer, "align");
  const std::string g = "/segments/0";
  writer.create_group(g);
  writer.set_attribute(g, "source", v.segment_source);
  writer.set_attribute(g, "fixes_in", std::int64_t{v.fixes});
  writer.set_attribute(g, "fixes_dropped_outside_span", std::int64_t{0});
  writer.set_attribute(g, "gaps", std::int64_t{1});
  const int n = v.fixes;
  Eigen::VectorXd dt = constant(n, 0.1);
  dt(n - 1) = NAN;
  writer.write(g + "/t_boot_s", ramp(n, 100.0, 0.1), units("s"));
  writer.write(g + "/t_utc_s", ramp(n, 1.5e9, 0.1), units("s"));
  writer.write(g + "/dt_s", dt, units("s"));
  writer.write(g + "/lat_deg", track_lat_deg(n), units("deg"));
  writer.write(g + "/lon_deg", constant(n, -122.1), units("deg"));
  for (const char* name : {"gnss_speed_mps", "can_speed_mps"})
    writer.write(g + "/" + name, constant(n, 25.0), units("m/s"));
  writer.write(g + "/bearing_deg", constant(n, 0.0), units("deg"));
  writer.write(g + "/steering_deg", constant(n, 0.0), units("deg"));
  for (const char* name : {"accel_forward_mps2", "accel_right_mps2", "accel_down_mps2"}) {
    writer.write(g + "/" + name, constant(n, 0.0), units("m/s^2"));
  }
  std::vector<std::uint8_t> gap(static_cast<std::size_t>(n), 0);
  gap[10] = 1;
  writer.write(g + "/gap", gap, units("1"));
  writer.create_group("/summary");
  for (const char* name : {"segments", "fixes_in", "fixes_dropped_outside_span", "gaps"}) {
    writer.set_attribute("/summary", name,
                         std::int64_t{std::string(name) == "segments" ? 1
                                      : std::string(name) == "gaps"   ? 1
                                                                      : 0});
  }
  writer.set_attribute("/summary", "latency_s", 0.0);
  writer.set_attribute("/summary", "gap_threshold_s", 0.15);
  writer.commit();
}

inline void write_label(const std::filesystem::path& path, const FixtureValues& v) {
  Hdf5Writer writer(path);
  stamp(writer, "label");
  const int n = v.fixes - 1;
  Eigen::MatrixXd features(n, 3);
  features.col(0).setConstant(25.0);
  features.col(1).setZero();
  features.col(2) = ramp(n, -0.5, 1.0 / n);
  writer.write("/samples/features", features,
               units("1", {"can_speed_mps", "steering_deg", "accel_forward_mps2"}));
  writer.write("/samples/target_step_m", Eigen::VectorXd(ramp(n, 2.4, 0.2 / n)), units("m"));
  writer.write("/samples/dt_s", constant(n, 0.1), units("s"));
  writer.write("/samples/can_speed_mps", constant(n, 25.0), units("m/s"));
  writer.write("/samples/gnss_speed_mps", constant(n, 25.0), units("m/s"));
  std::vector<std::int64_t> zeros(static_cast<std::size_t>(n), 0), index(static_cast<std::size_t>(n)),
      split(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    index[static_cast<std::size_t>(i)] = i;
    split[static_cast<std::size_t>(i)] = i < n * 6 / 10 ? 0 : (i < n * 8 / 10 ? 1 : 2);
  }
  writer.write("/samples/segment", zeros, units("1"));
  writer.write("/samples/fix_index", index, units("1"));
  writer.write("/samples/split", split, units("1"));
  writer.write("/samples/gap", std::vector<std::uint8_t>(static_cast<std::size_t>(n), 0), units("1"));
  writer.write("/normalization/min", Eigen::VectorXd(Eigen::Vector3d(25.0, 0.0, -0.5)), units("1"));
  writer.write("/normalization/max", Eigen::VectorXd(Eigen::Vector3d(25.0, 0.0, 0.5)), units("1"));
  writer.create_group("/summary");
  writer.set_attribute("/summary", "samples", std::int64_t{n});
  writer.set_attribute("/summary", "gap_steps_dropped", std::int64_t{0});
  writer.set_attribute("/summary", "gap_policy", std::string("drop"));
  writer.set_attribute("/summary", "split", std::string("fractions"));
  writer.commit();
}

inline void write_model(const std::filesystem::path& path, bool with_search) {
  Hdf5Writer writer(path);
  stamp(writer, "train");
  writer.write("/model/parameters", constant(10, 0.1), units("1"));
  writer.set_attribute("/model", "hidden_units", std::string("50"));
  writer.write("/model/feature_names",
               std::vector<std::string>{"can_speed_mps", "steering_deg", "accel_forward_mps2"}, units("1"));
  const int epochs = 20;
  Eigen::VectorXd train(epochs), validation(epochs);
  for (int e = 0; e < epochs; ++e) {
    train(e) = 0.02 + 0.5 * std::exp(-0.3 * e);
    validation(e) = 0.025 + 0.5 * std::exp(-0.28 * e);
  }
  writer.write("/training/train_loss", train, units("m"));
  writer.write("/training/validation_loss", validation, units("m"));
  writer.set_attribute("/training", "loss", std::string("mae"));
  writer.set_attribute("/training", "best_epoch", std::int64_t{17});
  writer.set_attribute("/training", "epochs_run", std::int64_t{epochs});
  if (with_search) {
    const Eigen::VectorXd objective = (Eigen::VectorXd(6) << 0.05, 0.04, 0.06, 0.03, 0.035, 0.028).finished();
    Eigen::MatrixXd values(6, 2);
    values.col(0) = ramp(6, 16, 8);
    values.col(1) = ramp(6, 0.001, 0.002);
    writer.write("/search/values", values, units("1", {"hidden_units", "learning_rate"}));
    writer.write("/search/objective", objective, units("m"));
    writer.write("/search/seconds", constant(6, 1.0), units("s"));
    writer.write("/search/from_cache", std::vector<std::uint8_t>(6, 0), units("1"));
    writer.set_attribute("/search", "algorithm", std::string("LN_SBPLX"));
    writer.set_attribute("/search", "objective", std::string("validation_mae"));
    writer.set_attribute("/search", "best_trial", std::int64_t{5});
  }
  writer.commit();
}

inline const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = {"mae_m", "rmse_m", "max_m", "min_m",  "p50_m",
                                                 "p90_m", "p95_m",  "p99_m", "p99_9_m"};
  return names;
}

inline void write_metrics(Hdf5Writer& writer, const std::string& split, const FixtureValues& v,
                          double scale) {
  const std::vector<std::string> methods = {"lstm", "can_speed_dt", "can_speed_dt_scaled",
                                            "linear_regression", "gnss_speed_dt"};
  Eigen::MatrixXd metrics(5, 9);
  for (int m = 0; m < 5; ++m) {
    metrics.row(m) << v.lstm_mae_m, v.lstm_rmse_m, v.lstm_max_m, v.lstm_min_m, 0.02, 0.04, 0.05, 0.07, 0.08;
    metrics.row(m) *= (m == 0 ? 1.0 : 0.5 + 0.2 * m) * scale;
  }
  writer.write("/metrics/" + split, metrics, units("m", metric_names()));
  writer.write("/metrics/" + split + "_methods", methods, units("1"));
}

inline void write_evaluate(const std::filesystem::path& path, const FixtureValues& v) {
  Hdf5Writer writer(path);
  stamp(writer, "evaluate");
  for (const std::string split : {"validation", "test"}) {
    const int n = 24;
    const Eigen::VectorXd target = ramp(n, 2.45, 0.005);
    Eigen::VectorXd predicted = target;
    for (int i = 0; i < n; ++i) predicted(i) += 0.02 * std::sin(i);
    std::vector<std::int64_t> index(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) index[static_cast<std::size_t>(i)] = 70 + i;
    const std::string g = "/predictions/" + split;
    writer.write(g + "/sample_index", index, units("1"));
    writer.write(g + "/target_step_m", target, units("m"));
    writer.write(g + "/predicted_step_m", predicted, units("m"));
    writer.write(g + "/abs_error_m", Eigen::VectorXd((predicted - target).cwiseAbs()), units("m"));
    write_metrics(writer, split, v, split == "test" ? 1.0 : 0.9);
    writer.write("/histogram/" + split + "/bin_edges_m", ramp(11, 0.0, v.lstm_max_m / 10), units("m"));
    writer.write("/histogram/" + split + "/counts", Eigen::VectorXd(ramp(10, 9, -1)), units("1"));
    writer.write("/threshold_terms/" + split,
                 (Eigen::VectorXd(6) << v.lstm_max_m, 0.02, 0.04, 0.05, 0.07, 0.08).finished(),
                 units("m", {"max", "p50", "p90", "p95", "p99", "p99_9"}));
  }
  writer.write("/seeds/seed", std::vector<std::int64_t>{1, 2, 3}, units("1"));
  writer.write("/seeds/metrics", constant_matrix(3, 9, 0.03), units("m", metric_names()));
  writer.write("/seeds/summary", constant_matrix(4, 9, 0.03), units("m", metric_names()));
  writer.write("/seeds/summary_rows", std::vector<std::string>{"mean", "sd", "min", "max"}, units("1"));
  writer.set_attribute("/", "can_speed_scale", 1.009);
  writer.set_attribute("/", "primary_split", std::string("test"));
  writer.set_attribute("/", "rmse_formula",
                       std::string("sqrt(mean(e^2)) (the paper prints (1/N)·sqrt(Σe²), a typo)"));
  writer.set_attribute("/", "step_latency_us_median", 45.0);
  writer.commit();
}

inline void write_attacks(const std::filesystem::path& path, const FixtureValues& v) {
  Hdf5Writer writer(path);
  stamp(writer, "attack-inject");
  const int n = v.fixes;
  const char* names[] = {"exit_ramp", "jump"};
  const char* types[] = {"route", "jump"};
  for (int k = 0; k < 2; ++k) {
    const std::string g = fmt::format("/scenarios/{}", k);
    writer.create_group(g);
    writer.set_attribute(g, "name", std::string(names[k]));
    writer.set_attribute(g, "type", std::string(types[k]));
    writer.set_attribute(g, "segment", std::int64_t{0});
    writer.set_attribute(g, "onset_s", 0.1 * v.onset_fix);
    writer.set_attribute(g, "duration_s", 0.1 * (n - v.onset_fix));
    writer.set_attribute(g, "onset_fix", std::int64_t{v.onset_fix});
    writer.set_attribute(g, "parameters", std::string("type = \"route\"\n"));
    writer.set_attribute(g, "seed", std::int64_t{7});
    Eigen::VectorXd offset = constant(n, 0.0);
    std::vector<std::uint8_t> attacked(static_cast<std::size_t>(n), 0);
    for (int i = v.onset_fix; i < n; ++i) {
      offset(i) = k == 0 ? 0.05 * (i - v.onset_fix) * (i - v.onset_fix) : 30.0;
      attacked[static_cast<std::size_t>(i)] = 1;
    }
    const Eigen::VectorXd lat = track_lat_deg(n);
    const Eigen::VectorXd lon = constant(n, -122.1);
    const Eigen::VectorXd spoofed_lon =
        lon.array() + offset.array() / (111195.0 * std::cos(37.4 * M_PI / 180.0));
    writer.write(g + "/t_boot_s", ramp(n, 100.0, 0.1), units("s"));
    writer.write(g + "/true_lat_deg", lat, units("deg"));
    writer.write(g + "/true_lon_deg", lon, units("deg"));
    writer.write(g + "/spoofed_lat_deg", lat, units("deg"));
    writer.write(g + "/spoofed_lon_deg", spoofed_lon, units("deg"));
    writer.write(g + "/spoofed_speed_mps", constant(n, 25.0), units("m/s"));
    writer.write(g + "/attacked", attacked, units("1"));
    writer.write(g + "/offset_m", offset, units("m"));
  }
  writer.commit();
}

/// A detector's score and alarms on scenario `k`: quiet before the onset, rising after it.
inline DetectorScores detector_scores(int k, double threshold, const FixtureValues& v) {
  const int n = v.fixes;
  DetectorScores scores;
  scores.score.resize(n);
  for (int i = 0; i < n; ++i) {
    scores.score(i) = i < v.onset_fix ? 0.05 + 0.02 * std::sin(i) : 0.3 * (i - v.onset_fix + 1) * (k + 1);
  }
  scores.score(n - 1) = NAN;  // the last fix has no step
  scores.alarm.assign(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    scores.alarm[static_cast<std::size_t>(i)] =
        std::isfinite(scores.score(i)) && scores.score(i) > threshold ? 1 : 0;
  }
  return scores;
}

/// detect.h5 through the schema's writer (schema/detect_file.hpp), so the report reads it as it reads
/// detect's.
inline void write_detect(const std::filesystem::path& path, const FixtureValues& v) {
  DetectResult result;
  const std::vector<std::string> detectors = {"paper", "calibrated_max"};
  const double thresholds[] = {v.paper_threshold_m, 0.12};
  for (std::size_t d = 0; d < 2; ++d) {
    result.detectors.push_back({detectors[d], thresholds[d], d == 0 ? "gnss_error_plus_max" : "clean_max",
                                "m", "step residual", std::nullopt, NAN});
    NamedMatrix by_speed;  // three speed bins, the middle one empty
    by_speed.values.resize(3, 6);
    by_speed.values << 0.0, 0.3, 50.0, 0.1, 0.4, 0.5,  //
        0.3, 2.0, 0.0, NAN, NAN, NAN,                  //
        2.0, 5.0, 80.0, 0.2, 0.6 + 0.1 * static_cast<double>(d), 0.9;
    by_speed.column_names = {"speed_low_mps",      "speed_high_mps",  "fixes",
                             "median_score_ratio", "p99_score_ratio", "max_score_ratio"};
    result.clean.push_back({0.4, static_cast<std::int64_t>(d), d == 0 ? 0.0 : 2.5, NAN, by_speed});
    RocRecord roc;
    roc.threshold = ramp(5, 2.0, -0.5);
    roc.false_alarm_rate = (Eigen::VectorXd(5) << 0, 0, 0.01, 0.2, 1).finished();
    roc.false_alarms_per_hour = (Eigen::VectorXd(5) << 0, 0, 3, 40, 200).finished();
    roc.detection_probability = (Eigen::VectorXd(5) << 0, 0.5, 1, 1, 1).finished();
    roc.auc = d == 0 ? 0.97 : 0.99;
    result.roc.push_back(roc);
  }
  const char* names[] = {"exit_ramp", "jump"};
  for (int k = 0; k < 2; ++k) {
    ScenarioRecord scenario;
    scenario.id = std::to_string(k);
    scenario.name = names[k];
    scenario.source = "attacks.h5";
    scenario.predicted_step_m = constant(v.fixes, 2.5);
    scenario.gnss_step_m = constant(v.fixes, 2.5);
    for (int d = 0; d < 2; ++d) scenario.detectors.push_back(detector_scores(k, thresholds[d], v));
    result.scenarios.push_back(std::move(scenario));
  }
  result.results.values.resize(4, 5);
  result.results.values << 1, v.exit_time_to_detect_s, 0.05, 0.01, 0,  //
      1, 0.1, 0.01, 0.0, 1,                                            //
      1, 0.0, 30, 0, 0,                                                //
      1, 0.0, 30, 0, 1;
  result.results.column_names = detect_result_columns();
  result.result_scenario = {"exit_ramp", "exit_ramp", "jump", "jump"};
  result.result_detector = {"paper", "calibrated_max", "paper", "calibrated_max"};
  result.step_us_median = {v.paper_step_us_median, 110.0};
  write_detect_file(path, result, make_provenance("detect", "[detect]\nsetting = 1\n", 7, {}));
}

/// The report row's roles (stage/stage_registry.hpp), each with its path in `given` (by role) or
/// not given, as the report stage passes them.
inline std::vector<ReportInput> report_inputs(const std::map<std::string, std::filesystem::path>& given) {
  std::vector<ReportInput> inputs;
  for (const InputRole& role : stage_row("report").inputs) {
    const auto path = given.find(role.role);
    inputs.push_back({role.role, role.file_name, role.writer_stage, path == given.end() ? "" : path->second});
  }
  return inputs;
}

/// All six inputs in `folder`, in the registry's order: align, label, model, evaluate, attacks, detect.
inline std::vector<ReportInput> write_experiment(const std::filesystem::path& folder,
                                                 const FixtureValues& v = {}) {
  const std::vector<ReportInput> inputs = report_inputs({{"align", folder / "align.h5"},
                                                         {"label", folder / "label.h5"},
                                                         {"model", folder / "model.h5"},
                                                         {"evaluate", folder / "evaluate.h5"},
                                                         {"attacks", folder / "attacks.h5"},
                                                         {"detect", folder / "detect.h5"}});
  write_align(inputs[0].path, v);
  write_label(inputs[1].path, v);
  write_model(inputs[2].path, true);
  write_evaluate(inputs[3].path, v);
  write_attacks(inputs[4].path, v);
  write_detect(inputs[5].path, v);
  return inputs;
}

}  // namespace gnssguard::report::testing
