// Building each figure's series from the report data.
#include "report/report_figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "geo/enu.hpp"
#include "report/decimate.hpp"
#include "report/report_tables.hpp"

namespace gnssguard::report {
namespace {

Series xy_series(std::string title, std::vector<std::string> names, const Eigen::VectorXd& x,
                 const Eigen::VectorXd& y, SeriesStyle style) {
  Series series{std::move(title), std::move(names), Eigen::MatrixXd(x.size(), 2), style};
  series.columns.col(0) = x;
  series.columns.col(1) = y;
  return series;
}

/// Adds y(x) to `figure`, min/max-decimated when longer than kMaxDrawnPoints (x in increasing
/// order: sample index or time), and says so once in the caption with the source in HDF5.
void add_drawn_series(Figure& figure, std::string title, std::vector<std::string> names,
                      const Eigen::VectorXd& x, const Eigen::VectorXd& y, SeriesStyle style,
                      const char* source) {
  const Eigen::VectorX<Eigen::Index> rows = min_max_rows(y);
  if (rows.size() == y.size()) {
    figure.series.push_back(xy_series(std::move(title), std::move(names), x, y, style));
    return;
  }
  figure.series.push_back(xy_series(std::move(title), std::move(names), x(rows), y(rows), style));
  const std::string note = fmt::format(
      " Series longer than {} samples are drawn as the smallest and largest value of each of "
      "{} runs of consecutive samples, so every peak is shown; every sample is in {}.",
      kMaxDrawnPoints, kMaxDrawnPoints / 2, source);
  if (figure.caption.find(note) == std::string::npos) figure.caption += note;
}

Eigen::VectorXd counting_from(double first, Eigen::Index count) {
  return Eigen::VectorXd::LinSpaced(count, first, first + static_cast<double>(count) - 1.0);
}

/// Seconds since the scenario's first fix, so figures of different segments read alike.
Eigen::VectorXd seconds_since_start(const AttackScenario& scenario) {
  if (scenario.t_boot_s.size() == 0) return {};
  return scenario.t_boot_s.array() - scenario.t_boot_s(0);
}

double onset_time_s(const AttackScenario& scenario) {
  const Eigen::Index onset = std::clamp<Eigen::Index>(
      scenario.onset_fix, 0, std::max<Eigen::Index>(scenario.t_boot_s.size() - 1, 0));
  return scenario.t_boot_s.size() == 0 ? NAN : scenario.t_boot_s(onset) - scenario.t_boot_s(0);
}

const char* split_label(std::int64_t split) {
  switch (split) {
    case 0:
      return "train";
    case 1:
      return "validation";
    case 2:
      return "test";
    default:
      return "other";
  }
}

}  // namespace

std::string shown_split(const EvaluateData& evaluate) {
  for (const std::string& split : {evaluate.primary_split, std::string("test"), std::string("validation")}) {
    if (!split.empty() && (evaluate.predictions.count(split) || evaluate.metrics.count(split))) return split;
  }
  if (!evaluate.predictions.empty()) return evaluate.predictions.begin()->first;
  if (!evaluate.metrics.empty()) return evaluate.metrics.begin()->first;
  return {};
}

Figure step_distance_figure(const LabelData& label) {
  Figure figure{"fig3_step_distance",
                "Step distance to the next fix (paper Figure 3)",
                "Haversine distance from each fix to the next, the LSTM's target, by sample and split.",
                "sample index",
                "step distance (m)",
                {},
                {},
                false,
                false};
  for (std::int64_t split = 0; split <= 2; ++split) {
    std::vector<Eigen::Index> rows;
    for (std::size_t i = 0; i < label.split.size(); ++i) {
      if (label.split[i] == split) rows.push_back(static_cast<Eigen::Index>(i));
    }
    if (rows.empty()) continue;
    Eigen::VectorXd x(static_cast<Eigen::Index>(rows.size()));
    Eigen::VectorXd y(x.size());
    for (Eigen::Index k = 0; k < x.size(); ++k) {
      x(k) = static_cast<double>(rows[static_cast<std::size_t>(k)]);
      y(k) = label.target_step_m(rows[static_cast<std::size_t>(k)]);
    }
    add_drawn_series(figure, fmt::format("{} ({} samples)", split_label(split), rows.size()),
                     {"sample_index", "target_step_m"}, x, y, SeriesStyle::kPoints,
                     "label.h5 /samples/target_step_m");
  }
  return figure;
}

Figure loss_figure(const ModelData& model) {
  const std::string loss = model.loss_name.empty() ? "loss" : model.loss_name;
  Figure figure{"fig4_loss",
                fmt::format("Training and validation {} per epoch (paper Figure 4)", loss),
                "Loss of the LSTM on the training and validation splits after each epoch.",
                "epoch",
                fmt::format("{} (m)", loss),
                {},
                {},
                false,
                false};
  figure.series.push_back(xy_series("training", {"epoch", "train_loss_m"},
                                    counting_from(1, model.train_loss.size()), model.train_loss,
                                    SeriesStyle::kLines));
  figure.series.push_back(xy_series("validation", {"epoch", "validation_loss_m"},
                                    counting_from(1, model.validation_loss.size()), model.validation_loss,
                                    SeriesStyle::kLines));
  if (model.best_epoch >= 0) {
    figure.markers.push_back({Marker::Axis::kVertical, static_cast<double>(model.best_epoch),
                              fmt::format("best epoch {}", model.best_epoch)});
  }
  return figure;
}

Figure search_figure(const SearchTrace& search) {
  const Eigen::Index trials = search.objective.size();
  Eigen::VectorXd best(trials);
  double best_so_far = INFINITY;
  for (Eigen::Index i = 0; i < trials; ++i) {
    if (std::isfinite(search.objective(i))) best_so_far = std::min(best_so_far, search.objective(i));
    best(i) = std::isfinite(best_so_far) ? best_so_far : NAN;
  }
  const std::string objective = search.objective_name.empty() ? "objective" : search.objective_name;
  Figure figure{"search_trace",
                fmt::format("Hyperparameter search{}: {} per trial",
                            search.algorithm.empty() ? "" : " (" + search.algorithm + ")", objective),
                "Objective of every NLopt trial in trial order and the best found so far.",
                "trial",
                fmt::format("{} (m)", objective),
                {},
                {},
                false,
                false};
  const Eigen::VectorXd trial = counting_from(1, trials);
  figure.series.push_back(
      xy_series("trial", {"trial", "objective_m"}, trial, search.objective, SeriesStyle::kPoints));
  figure.series.push_back(
      xy_series("best so far", {"trial", "best_objective_m"}, trial, best, SeriesStyle::kSteps));
  return figure;
}

Figure prediction_figure(const EvaluateData& evaluate, const std::string& split) {
  const SplitPredictions& predictions = evaluate.predictions.at(split);
  Figure figure{
      "fig5_prediction_" + split,
      fmt::format("True and predicted step distance, {} split (paper Figure 5)", split),
      fmt::format("Ground-truth Haversine step distance and the LSTM's prediction for each {} sample.",
                  split),
      "sample of the split",
      "step distance (m)",
      {},
      {},
      false,
      false};
  const Eigen::VectorXd index = counting_from(0, predictions.target_step_m.size());
  const std::string source = "evaluate.h5 /predictions/" + split;
  add_drawn_series(figure, "ground truth", {"sample", "target_step_m"}, index, predictions.target_step_m,
                   SeriesStyle::kLines, source.c_str());
  add_drawn_series(figure, "LSTM prediction", {"sample", "predicted_step_m"}, index,
                   predictions.predicted_step_m, SeriesStyle::kLines, source.c_str());
  return figure;
}

Figure error_histogram_figure(const EvaluateData& evaluate, const std::string& split) {
  const Histogram& histogram = evaluate.histograms.at(split);
  const Eigen::Index bins = histogram.counts.size();
  Series boxes{"absolute error",
               {"bin_centre_m", "count", "bin_width_m"},
               Eigen::MatrixXd(bins, 3),
               SeriesStyle::kBoxes};
  for (Eigen::Index b = 0; b < bins; ++b) {
    const double left = histogram.bin_edges_m(b);
    const double right = histogram.bin_edges_m(b + 1);
    boxes.columns.row(b) << 0.5 * (left + right), histogram.counts(b), right - left;
  }
  Figure figure{"fig8_error_histogram_" + split,
                fmt::format("Absolute prediction error, {} split (paper Figure 8)", split),
                "Histogram of |predicted - true| step distance with the maximum and upper percentiles.",
                "absolute error (m)",
                "samples",
                {std::move(boxes)},
                {},
                false,
                false};
  const auto terms = evaluate.threshold_terms.find(split);
  if (terms != evaluate.threshold_terms.end()) {
    for (const char* term : {"max", "p95", "p99", "p99_9"}) {
      if (const auto value = terms->second.find("lstm", term)) {
        figure.markers.push_back({Marker::Axis::kVertical, *value, fmt::format("{} {:.4g} m", term, *value)});
      }
    }
  }
  return figure;
}

Figure offset_figure(const std::string& scenario_id, const AttackScenario& scenario) {
  Figure figure{
      "fig9a_offset_" + scenario_id,
      fmt::format("Scenario {} ({}): true-to-spoofed distance (paper Figure 9a)", scenario.name,
                  scenario.type),
      "Distance between the true and the spoofed position at each fix; the dashed line is the attack onset.",
      "time since segment start (s)",
      "true-to-spoofed distance (m)",
      {},
      {},
      false,
      false};
  add_drawn_series(figure, "offset", {"t_s", "offset_m"}, seconds_since_start(scenario), scenario.offset_m,
                   SeriesStyle::kLines, "attacks.h5 /scenarios/<k>/offset_m");
  figure.markers.push_back({Marker::Axis::kVertical, onset_time_s(scenario), "attack onset"});
  return figure;
}

Eigen::Index first_alarm_at_or_after(const std::vector<std::uint8_t>& alarm, std::int64_t onset_fix) {
  for (std::size_t i = static_cast<std::size_t>(std::max<std::int64_t>(onset_fix, 0)); i < alarm.size();
       ++i) {
    if (alarm[i] != 0) return static_cast<Eigen::Index>(i);
  }
  return -1;
}

Figure residual_figure(const std::string& scenario_id, const AttackScenario& scenario,
                       const DetectorInfo& detector, const DetectorTrace& trace) {
  const std::string units = detector.units.empty() ? "" : " (" + detector.units + ")";
  Figure figure{"fig9b_residual_" + scenario_id,
                fmt::format("Scenario {}: {} detector score against its threshold (paper Figure 9b)",
                            scenario.name, detector.name),
                fmt::format("The {} detector's statistic at each fix, its threshold ({}), the attack onset "
                            "and the first alarm.",
                            detector.name,
                            detector.threshold_rule.empty() ? "rule not recorded" : detector.threshold_rule),
                "time since segment start (s)",
                "score" + units,
                {},
                {},
                false,
                false};
  const Eigen::VectorXd t_s = seconds_since_start(scenario);
  if (t_s.size() == trace.score.size()) {
    add_drawn_series(figure, detector.name + " score", {"t_s", "score"}, t_s, trace.score,
                     SeriesStyle::kLines, "detect.h5 /scenarios/<k>/<d>/score");
  }
  figure.markers.push_back(
      {Marker::Axis::kHorizontal, detector.threshold, fmt::format("threshold {:.4g}", detector.threshold)});
  figure.markers.push_back({Marker::Axis::kVertical, onset_time_s(scenario), "attack onset"});
  const Eigen::Index first = first_alarm_at_or_after(trace.alarm, scenario.onset_fix);
  if (first >= 0 && first < t_s.size()) {
    figure.markers.push_back(
        {Marker::Axis::kVertical, t_s(first), fmt::format("first alarm {:.2f} s", t_s(first))});
  }
  return figure;
}

Figure track_figure(const std::string& scenario_id, const AttackScenario& scenario) {
  Figure figure{"track_" + scenario_id,
                fmt::format("Scenario {}: true and spoofed tracks", scenario.name),
                "Positions in metres east and north of the first true fix (exact WGS-84 ENU frame).",
                "east (m)",
                "north (m)",
                {},
                {},
                true,
                false};
  const Eigen::Index n = scenario.true_lat_deg.size();
  if (n == 0) return figure;
  const EnuFrame frame(Geodetic{scenario.true_lat_deg(0), scenario.true_lon_deg(0), 0.0});
  auto to_enu = [&](const Eigen::VectorXd& lat, const Eigen::VectorXd& lon, const std::string& title) {
    Eigen::VectorXd east(n), north(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d enu = frame.enu_from_geodetic(Geodetic{lat(i), lon(i), 0.0});
      east(i) = enu.x();
      north(i) = enu.y();
    }
    return xy_series(title, {"east_m", "north_m"}, east, north, SeriesStyle::kLines);
  };
  figure.series.push_back(to_enu(scenario.true_lat_deg, scenario.true_lon_deg, "true track"));
  figure.series.push_back(to_enu(scenario.spoofed_lat_deg, scenario.spoofed_lon_deg, "spoofed track"));
  return figure;
}

std::optional<Figure> roc_figure(const DetectData& detect) {
  Figure figure{
      "roc",
      "ROC per detector",
      "Fraction of attacks detected against the fraction of clean fixes that alarm, over a threshold sweep.",
      "false-alarm rate (clean fixes)",
      "detection probability (attacks)",
      {},
      {},
      false,
      false};
  for (const DetectorInfo& info : detect.detectors) {
    if (info.roc_false_alarm_rate.size() == 0) continue;
    const std::string title = info.auc ? fmt::format("{} (AUC {:.3f})", info.name, *info.auc) : info.name;
    figure.series.push_back(xy_series(title, {"false_alarm_rate", "detection_probability"},
                                      info.roc_false_alarm_rate, info.roc_detection_probability,
                                      SeriesStyle::kLinesPoints));
  }
  if (figure.series.empty()) return std::nullopt;
  return figure;
}

std::optional<Figure> score_by_speed_figure(const DetectData& detect) {
  Figure figure{"clean_score_by_speed",
                "Clean test scores against speed",
                "99th percentile of each detector's score on the clean test fixes per CAN speed bin, as a "
                "multiple of its "
                "threshold (1: alarm; points at the bins' middles, log scale). A noise model that holds "
                "keeps its line flat and under 1.",
                "CAN speed (m/s)",
                "score / threshold, 99th percentile",
                {},
                {{Marker::Axis::kHorizontal, 1.0, "threshold"}},
                false,
                true};
  for (const DetectorInfo& info : detect.detectors) {
    if (info.by_speed_mps.size() == 0) continue;
    figure.series.push_back(xy_series(info.name, {"speed_mps", "p99_score_ratio"}, info.by_speed_mps,
                                      info.by_speed_p99_ratio, SeriesStyle::kLinesPoints));
  }
  if (figure.series.empty()) return std::nullopt;
  return figure;
}

std::optional<Figure> onset_figure(const DetectData& detect) {
  if (!detect.onsets) return std::nullopt;
  const OnsetSummaryRecord& onsets = *detect.onsets;
  const NamedMatrix& table = onsets.table;
  const Eigen::MatrixXd& values = table.values;
  const std::vector<std::string> attacks = onset_attacks(onsets);
  Figure figure{
      "onsets_caught_early",
      fmt::format("Caught before {} m over many onsets", format_number(onsets.caught_before_offset_m)),
      fmt::format("Probability that each attack (numbered as in the many-onset table) is caught "
                  "before the fake is {} m off, over all its onsets, with its {} interval; one "
                  "colour per detector (no-attack controls: in the table).",
                  format_number(onsets.caught_before_offset_m), onsets.interval),
      "attack (# of the many-onset table)",
      "probability caught early",
      {},
      {{Marker::Axis::kHorizontal, 0.5, "half"}},
      false,
      false};
  std::vector<std::string> detectors;
  for (const std::string& id : onsets.detector)
    if (std::find(detectors.begin(), detectors.end(), id) == detectors.end()) detectors.push_back(id);
  for (std::size_t d = 0; d < detectors.size(); ++d) {
    std::vector<Eigen::Index> rows;
    for (Eigen::Index r = 0; r < values.rows(); ++r)
      if (onsets.detector[r] == detectors[d] && onsets.condition[r] == "all" &&
          values(r, table.column_index("control")) < 0.5)  // a control's alarms are in the table
        rows.push_back(r);
    Eigen::MatrixXd columns(static_cast<Eigen::Index>(rows.size()), 4);
    // Side by side within an attack's slot, so the intervals do not hide each other.
    const double shift = (static_cast<double>(d) - 0.5 * static_cast<double>(detectors.size() - 1)) * 0.1;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const Eigen::Index r = rows[k];
      const auto index = std::find(attacks.begin(), attacks.end(), onsets.attack[r]) - attacks.begin();
      columns.row(static_cast<Eigen::Index>(k)) << static_cast<double>(index + 1) + shift,
          values(r, table.column_index("caught_early_probability")),
          values(r, table.column_index("caught_early_lower95")),
          values(r, table.column_index("caught_early_upper95"));
    }
    figure.series.push_back(
        {detectors[d], {"attack", "probability", "lower95", "upper95"}, columns, SeriesStyle::kErrorBars});
  }
  if (!has_plottable_data(figure)) return std::nullopt;
  return figure;
}

}  // namespace gnssguard::report
