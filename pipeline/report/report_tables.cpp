// Building the report's tables; only the paper's column comes from paper_reference.hpp.
#include "report/report_tables.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.hpp"
#include "report/paper_reference.hpp"
#include "report/report_figures.hpp"
#include "schema/evaluate_file.hpp"
#include "stats/percentile.hpp"

namespace gnssguard::report {
namespace {

constexpr const char* kAbsent = "—";

std::string format_difference(std::optional<double> ours, double paper_value) {
  if (!ours || !std::isfinite(*ours)) return kAbsent;
  return fmt::format("{:+.4g}", *ours - paper_value);
}

bool is_synthetic_source(const std::filesystem::path& source) {
  std::error_code error;
  for (std::filesystem::path folder = source; !folder.empty() && folder != folder.root_path();
       folder = folder.parent_path()) {
    if (folder.filename() == "synth" || std::filesystem::exists(folder / "synth.h5", error)) return true;
  }
  return false;
}

/// The results row of (scenario, detector): detect labels rows by scenario name, or else by id.
Eigen::Index result_row(const DetectData& detect, const AttacksData& attacks, std::size_t scenario,
                        const std::string& detector) {
  const Eigen::Index by_name = detect.result_row(attacks.scenarios[scenario].name, detector);
  return by_name >= 0 ? by_name : detect.result_row(attacks.scenario_ids[scenario], detector);
}

std::optional<double> result_value(const DetectData& detect, Eigen::Index row, const std::string& column) {
  if (row < 0) return std::nullopt;
  const auto& names = detect.results.column_names;
  const auto it = std::find(names.begin(), names.end(), column);
  if (it == names.end()) return std::nullopt;
  return detect.results.values(row, it - names.begin());
}

std::vector<std::string> metric_row(const std::string& label, std::optional<double> paper_value,
                                    std::optional<double> ours, const std::string& note) {
  return {label, paper_value ? format_number(paper_value) : kAbsent, format_number(ours),
          paper_value ? format_difference(ours, *paper_value) : kAbsent, note};
}

std::vector<std::string> exit_ramp_row(const ReportData& data, const std::string& detector) {
  const std::string label = "exit-ramp attack: time to detect (s)";
  const std::string paper_text = "at onset (0)";
  if (!data.attacks || !data.detect)
    return {label, paper_text, kAbsent, kAbsent, "needs attacks.h5 and detect.h5"};
  const auto scenario = exit_ramp_scenario(*data.attacks);
  if (!scenario) return {label, paper_text, kAbsent, kAbsent, "attacks.h5 holds no scenario"};
  const Eigen::Index row = result_row(*data.detect, *data.attacks, *scenario, detector);
  const auto detected = result_value(*data.detect, row, "detected");
  const auto time_to_detect = result_value(*data.detect, row, "time_to_detect_s");
  const std::string note =
      fmt::format("scenario '{}' ({}), detector '{}'; the paper's step is 0.1 s",
                  data.attacks->scenarios[*scenario].name, data.attacks->scenarios[*scenario].type, detector);
  if (!detected) return {label, paper_text, kAbsent, kAbsent, note + "; no result row in detect.h5"};
  if (*detected == 0.0) return {label, paper_text, "not detected", kAbsent, note};
  return {label, paper_text, format_number(time_to_detect),
          format_difference(time_to_detect, paper::kTimeToDetectS), note};
}

std::vector<std::string> latency_row(const ReportData& data, const std::string& detector) {
  const std::string label = "latency per detection step (ms)";
  std::optional<double> ours_ms;
  std::string note = "different hardware from the paper's";
  const DetectorInfo* info = data.detect ? data.detect->detector(detector) : nullptr;
  if (info && info->step_us_median) {
    ours_ms = *info->step_us_median / 1000.0;
    note = fmt::format("median, detect.h5 /latency {}_step_us_median; {}", detector, note);
  } else if (data.evaluate && data.evaluate->step_latency_us_median) {
    ours_ms = *data.evaluate->step_latency_us_median / 1000.0;
    note = "median LSTM prediction only (evaluate.h5; no detect.h5 latency); " + note;
  } else {
    note = "needs detect.h5 /latency or evaluate.h5 step_latency_us_median";
  }
  return metric_row(label, paper::kStepLatencyMs, ours_ms, note);
}

/// gamma = 1.5 m + the validation maximum, as detect sets it; never from the split the table shows
/// (test), which would tune gamma on the data it is judged on.
std::vector<std::string> gamma_row(const ReportData& data, const std::string& detector) {
  const std::string label = "gamma, detection threshold (m)";
  const DetectorInfo* info = data.detect ? data.detect->detector(detector) : nullptr;
  if (info) {
    return metric_row(label, paper::kGammaM, info->threshold,
                      fmt::format("detect.h5 detector '{}' threshold ({})", detector,
                                  info->threshold_rule.empty() ? "rule not recorded" : info->threshold_rule));
  }
  if (!data.evaluate)
    return metric_row(label, paper::kGammaM, std::nullopt, "needs evaluate.h5 or detect.h5");
  const auto terms = data.evaluate->threshold_terms.find("validation");
  const std::optional<double> validation_max_m =
      terms == data.evaluate->threshold_terms.end() ? std::nullopt : terms->second.find("lstm", "max");
  if (!validation_max_m) {
    throw DataError(
        data.input("evaluate").path.string(), evaluate_file::threshold_terms_path("validation"),
        "no validation maximum to compute gamma from (the report never takes it from the test split)");
  }
  return metric_row(label, paper::kGammaM, paper::kGnssPositionErrorM + *validation_max_m,
                    "no detect.h5: the paper's 1.5 m GNSS error + our validation max abs error");
}

}  // namespace

std::string format_number(std::optional<double> value) {
  if (!value || !std::isfinite(*value)) return kAbsent;
  return fmt::format("{:.4g}", *value);
}

std::string data_source_description(const ReportData& data) {
  if (!data.align) return "unknown (no align.h5)";
  std::size_t synthetic = 0;
  for (const std::string& source : data.align->segment_sources)
    synthetic += is_synthetic_source(source) ? 1 : 0;
  const std::size_t total = data.align->segment_sources.size();
  if (total > 0 && synthetic == total) return fmt::format("synthetic (gnssguard synth, {} segments)", total);
  if (synthetic == 0) return fmt::format("real comma2k19 ({} segments)", total);
  return fmt::format("mixed ({} of {} segments synthetic)", synthetic, total);
}

std::optional<std::size_t> exit_ramp_scenario(const AttacksData& attacks) {
  if (attacks.scenarios.empty()) return std::nullopt;
  for (std::size_t i = 0; i < attacks.scenarios.size(); ++i) {
    if (attacks.scenarios[i].name.find("exit") != std::string::npos) return i;
  }
  for (std::size_t i = 0; i < attacks.scenarios.size(); ++i) {
    if (attacks.scenarios[i].type == "route") return i;
  }
  return 0;
}

Table paper_comparison_table(const ReportData& data, const std::string& detector) {
  Table table{"Paper versus ours", {"quantity", "paper", "ours", "ours − paper", "note"}, {}, {}};
  std::string split;
  const NamedTable* metrics = nullptr;
  if (data.evaluate) {
    split = shown_split(*data.evaluate);
    const auto it = data.evaluate->metrics.find(split);
    if (it != data.evaluate->metrics.end()) metrics = &it->second;
  }
  auto ours = [&](const char* column) { return metrics ? metrics->find("lstm", column) : std::nullopt; };
  const std::string where = metrics ? fmt::format("LSTM, {} split", split) : "needs evaluate.h5 /metrics";
  table.rows.push_back(metric_row(
      "RMSE (m)", paper::kRmseM, ours("rmse_m"),
      where + (metrics ? "; real RMSE sqrt(mean e²): the paper prints (1/N)·sqrt(Σe²), a typo" : "")));
  table.rows.push_back(metric_row("MAE (m)", paper::kMaeM, ours("mae_m"), where));
  table.rows.push_back(metric_row("max absolute error (m)", paper::kMaxAbsErrorM, ours("max_m"), where));
  table.rows.push_back(metric_row("min absolute error (m)", paper::kMinAbsErrorM, ours("min_m"), where));
  table.rows.push_back(gamma_row(data, detector));
  table.rows.push_back(exit_ramp_row(data, detector));
  table.rows.push_back(latency_row(data, detector));
  const std::string source = data_source_description(data);
  table.notes.push_back(fmt::format(
      "Data: ours {}; the paper's real comma2k19 (one chunk, {} training and {} validation samples).", source,
      paper::kTrainingSamples, paper::kValidationSamples));
  if (source.rfind("real", 0) != 0)
    table.notes.push_back("Not like for like: our data are not the paper's real drives.");
  if (data.evaluate && !data.evaluate->rmse_formula.empty()) {
    table.notes.push_back("RMSE formula (evaluate.h5): " + data.evaluate->rmse_formula);
  }
  return table;
}

std::vector<Table> baseline_tables(const EvaluateData& evaluate) {
  std::vector<Table> tables;
  for (const auto& [split, metrics] : evaluate.metrics) {
    Table table{fmt::format("Baselines, {} split (m)", split), {"method"}, {}, {}};
    table.header.insert(table.header.end(), metrics.column_names.begin(), metrics.column_names.end());
    for (Eigen::Index row = 0; row < metrics.values.rows(); ++row) {
      std::vector<std::string> cells = {metrics.row_names[static_cast<std::size_t>(row)]};
      for (Eigen::Index col = 0; col < metrics.values.cols(); ++col)
        cells.push_back(format_number(metrics.values(row, col)));
      table.rows.push_back(std::move(cells));
    }
    table.notes.push_back(
        "gnss_speed_dt uses the GNSS speed, which a spoofer controls: a reference, not a detector input.");
    if (evaluate.can_speed_scale) {
      table.notes.push_back(
          fmt::format("can_speed_dt_scaled uses the CAN speed scale {} fitted on the training split.",
                      format_number(evaluate.can_speed_scale)));
    }
    tables.push_back(std::move(table));
  }
  return tables;
}

std::optional<Table> seed_table(const EvaluateData& evaluate) {
  if (!evaluate.seed_summary && !evaluate.seed_metrics) return std::nullopt;
  const NamedTable& shape = evaluate.seed_summary ? *evaluate.seed_summary : *evaluate.seed_metrics;
  Table table{"LSTM over seeds (m)", {"seed / statistic"}, {}, {}};
  table.header.insert(table.header.end(), shape.column_names.begin(), shape.column_names.end());
  const NamedTable* seeds = evaluate.seed_metrics ? &*evaluate.seed_metrics : nullptr;
  const NamedTable* summary = evaluate.seed_summary ? &*evaluate.seed_summary : nullptr;
  for (const NamedTable* part : {seeds, summary}) {
    if (!part) continue;
    for (Eigen::Index row = 0; row < part->values.rows(); ++row) {
      const std::string& name = part->row_names[static_cast<std::size_t>(row)];
      std::vector<std::string> cells = {part == summary ? name : "seed " + name};
      for (const std::string& column : shape.column_names) {
        const auto it = std::find(part->column_names.begin(), part->column_names.end(), column);
        cells.push_back(it == part->column_names.end()
                            ? kAbsent
                            : format_number(part->values(row, it - part->column_names.begin())));
      }
      table.rows.push_back(std::move(cells));
    }
  }
  table.notes.push_back("Each seed retrains the LSTM; compare methods by these spreads, not by one run.");
  return table;
}

namespace {
bool is_control(const DetectData& detect, const std::string& scenario) {
  return std::find(detect.control_scenarios.begin(), detect.control_scenarios.end(), scenario) !=
         detect.control_scenarios.end();
}
}  // namespace

Table threshold_ablation_table(const DetectData& detect, std::size_t scenario_count) {
  Table table{"Threshold ablation: detectors and their threshold rules",
              {"detector", "rule", "threshold", "units", "attacks detected", "median time to detect (s)",
               "largest undetected offset (m)", "designed false alarms / h", "clean false alarms / h",
               "upper 95 % / h", "alarm events", "clean hours", "ROC AUC"},
              {},
              {}};
  for (const DetectorInfo& info : detect.detectors) {
    std::size_t detected = 0;
    std::size_t rows = 0;
    std::vector<double> times;
    double largest_undetected_m = -INFINITY;
    for (std::size_t row = 0; row < detect.result_detectors.size(); ++row) {
      if (detect.result_detectors[row] != info.name) continue;
      if (detect.drawn_scenarios.contains(detect.result_scenarios[row])) continue;  // the many-onset table
      if (is_control(detect, detect.result_scenarios[row]))
        continue;  // no attack: its alarms are false alarms
      ++rows;
      const auto r = static_cast<Eigen::Index>(row);
      if (const auto value = result_value(detect, r, "detected"); value && *value != 0.0) {
        ++detected;
        if (const auto t = result_value(detect, r, "time_to_detect_s"); t && std::isfinite(*t))
          times.push_back(*t);
      }
      if (const auto offset = result_value(detect, r, "max_undetected_offset_m");
          offset && std::isfinite(*offset)) {
        largest_undetected_m = std::max(largest_undetected_m, *offset);
      }
    }
    std::optional<double> median_s;
    if (!times.empty()) median_s = finite_percentile(times, 50.0);
    table.rows.push_back(
        {info.name, info.threshold_rule.empty() ? kAbsent : info.threshold_rule,
         format_number(info.threshold), info.units.empty() ? kAbsent : info.units,
         fmt::format("{} of {}", detected, rows), format_number(median_s),
         format_number(std::isfinite(largest_undetected_m) ? std::optional<double>(largest_undetected_m)
                                                           : std::nullopt),
         format_number(info.designed_false_alarms_per_hour), format_number(info.false_alarms_per_hour),
         format_number(info.false_alarms_per_hour_upper95), format_number(info.alarm_events),
         format_number(info.clean_hours), format_number(info.auc)});
  }
  if (!detect.control_scenarios.empty()) {
    table.notes.push_back(fmt::format(
        "The no-attack control ({}) is not counted as an attack: any alarm on it is a false alarm.",
        fmt::join(detect.control_scenarios, ", ")));
  }
  table.notes.push_back(
      "A rate is only as good as its hours: the upper 95 % bound is the exact Poisson bound from the alarm "
      "events "
      "and clean hours (3.0 / hours with none); a designed rate is judged by whether it lies within it.");
  table.notes.push_back(
      fmt::format("Attack suite of {} scenarios (detect.h5 /results); false alarms on the held-out clean "
                  "drives (detect.h5 /clean).",
                  scenario_count));
  return table;
}

Table attack_suite_table(const AttacksData& attacks, const DetectData* detect) {
  Table table{"Attack suite",
              {"scenario", "name", "type", "segment", "onset (s)", "duration (s)", "largest offset (m)"},
              {},
              {}};
  if (detect) {
    for (const DetectorInfo& info : detect->detectors)
      table.header.push_back(info.name + ": time to detect (s)");
  }
  std::size_t drawn = 0;
  for (std::size_t i = 0; i < attacks.scenarios.size(); ++i) {
    const AttackScenario& scenario = attacks.scenarios[i];
    if (scenario.draw >= 0) {  // one row per draw would bury the table: the many-onset table has them
      ++drawn;
      continue;
    }
    const double largest_offset_m = scenario.offset_m.size() > 0 ? scenario.offset_m.maxCoeff() : NAN;
    std::vector<std::string> cells = {attacks.scenario_ids[i],
                                      scenario.name,
                                      scenario.type,
                                      std::to_string(scenario.segment),
                                      format_number(scenario.onset_s),
                                      format_number(scenario.duration_s),
                                      format_number(largest_offset_m)};
    if (detect) {
      for (const DetectorInfo& info : detect->detectors) {
        const Eigen::Index row = result_row(*detect, attacks, i, info.name);
        const auto detected = result_value(*detect, row, "detected");
        cells.push_back(!detected ? kAbsent
                                  : (*detected == 0.0
                                         ? "missed"
                                         : format_number(result_value(*detect, row, "time_to_detect_s"))));
      }
    }
    table.rows.push_back(std::move(cells));
  }
  if (!detect) table.notes.push_back("No detect.h5: times to detect are missing.");
  if (drawn > 0)
    table.notes.push_back(
        fmt::format("{} scenarios drawn at many onsets are summarised in the many-onset "
                    "table, not listed here.",
                    drawn));
  return table;
}

namespace {
std::string interval_cell(const NamedMatrix& table, Eigen::Index row, const std::string& prefix) {
  const double p = table.values(row, table.column_index(prefix + "_probability"));
  const double lower = table.values(row, table.column_index(prefix + "_lower95"));
  const double upper = table.values(row, table.column_index(prefix + "_upper95"));
  return fmt::format("{:.2f} [{:.2f}, {:.2f}]", p, lower, upper);
}

std::string count_cell(const NamedMatrix& table, Eigen::Index row, const std::string& column) {
  return fmt::format("{:.0f} of {:.0f}", table.values(row, table.column_index(column)),
                     table.values(row, table.column_index("onsets")));
}
}  // namespace

std::vector<std::string> onset_attacks(const OnsetSummaryRecord& onsets) {
  std::vector<std::string> attacks;
  for (const std::string& attack : onsets.attack)
    if (std::find(attacks.begin(), attacks.end(), attack) == attacks.end()) attacks.push_back(attack);
  return attacks;
}

std::optional<Table> onset_table(const DetectData& detect) {
  if (!detect.onsets) return std::nullopt;
  const OnsetSummaryRecord& onsets = *detect.onsets;
  const NamedMatrix& named = onsets.table;
  const std::string early = fmt::format("caught before {} m", format_number(onsets.caught_before_offset_m));
  Table table{
      "Many onsets: detection probability per attack and detector",
      {"#", "attack", "detector", "condition", "onsets", early, early + ": p [95 %]", "detected",
       "detected: p [95 %]", "offset at detection (m): median / p90", "time to detect (s): median / p90"},
      {},
      {}};
  const std::vector<std::string> attacks = onset_attacks(onsets);
  for (Eigen::Index r = 0; r < named.values.rows(); ++r) {
    const auto index = std::find(attacks.begin(), attacks.end(), onsets.attack[r]) - attacks.begin();
    auto at = [&](const char* column) { return named.values(r, named.column_index(column)); };
    const bool control = at("control") > 0.5;
    auto pair = [&](const char* median, const char* p90) {
      return fmt::format("{} / {}", format_number(at(median)), format_number(at(p90)));
    };
    table.rows.push_back({std::to_string(index + 1), onsets.attack[r] + (control ? " (control)" : ""),
                          onsets.detector[r], onsets.condition[r], format_number(at("onsets")),
                          count_cell(named, r, "caught_early"), interval_cell(named, r, "caught_early"),
                          count_cell(named, r, "detected"), interval_cell(named, r, "detection"),
                          pair("offset_at_detection_median_m", "offset_at_detection_p90_m"),
                          pair("time_to_detect_median_s", "time_to_detect_p90_s")});
  }
  table.notes.push_back(fmt::format(
      "Each attack injected at many onsets drawn over the test drives, stratified by what the car does at "
      "the onset (standing, straight, turning); intervals: {}. Caught before {} m: an alarm after the onset "
      "before the fake has been that far from the truth undetected (a replay caught at its first fix "
      "counts). For the no-attack control, "
      "\"detected\" is the probability of a false alarm after an onset. Offsets and times over the "
      "detected onsets (detect.h5 /onsets).",
      onsets.interval, format_number(onsets.caught_before_offset_m)));
  return table;
}

std::optional<Table> smallest_drift_rate_table(const DetectData& detect) {
  if (!detect.onsets || detect.onsets->smallest_drift_rate.values.rows() == 0) return std::nullopt;
  const OnsetSummaryRecord& onsets = *detect.onsets;
  const NamedMatrix& named = onsets.smallest_drift_rate;
  Table table{fmt::format("Smallest cross-track drift rate caught at least half the time before {} m",
                          format_number(onsets.caught_before_offset_m)),
              {"detector", "test car", "rate, estimate >= 0.5 (m/s)", "p [95 %] at that rate",
               "rate, lower 95 % bound >= 0.5 (m/s)", "rates tried"},
              {},
              {}};
  for (Eigen::Index r = 0; r < named.values.rows(); ++r) {
    auto at = [&](const char* column) { return named.values(r, named.column_index(column)); };
    const double rate = at("rate_point_mps");
    const double lower_rate = at("rate_lower95_mps");
    table.rows.push_back({onsets.drift_rate_detector[r], onsets.drift_rate_car[r],
                          std::isfinite(rate) ? format_number(rate) : "none",
                          std::isfinite(rate) ? interval_cell(named, r, "caught_early") : kAbsent,
                          std::isfinite(lower_rate) ? format_number(lower_rate) : "none",
                          format_number(at("rates_tried"))});
  }
  table.notes.push_back(
      "Over the drift scenarios with a constant rate across the course: the smallest listed rate whose "
      "caught-early estimate reaches 0.5, and the smallest whose Clopper-Pearson lower bound does "
      "(\"none\": no listed rate).");
  return table;
}

std::optional<Table> equal_false_alarm_table(const DetectData& detect) {
  if (!detect.equal_false_alarm) return std::nullopt;
  const EqualFalseAlarmData& equal = *detect.equal_false_alarm;
  Table table{"Detectors at equal false-alarm rates",
              {"detector", "target false alarms / h", "threshold", "achieved false alarms / h",
               "upper 95 % / h", "attacks detected", "median time to detect (s)"},
              {},
              {}};
  auto column = [&](Eigen::Index row, const std::string& name) -> std::optional<double> {
    const auto index = equal.summary.find_column(name);
    if (!index) return std::nullopt;
    return equal.summary.values(row, *index);
  };
  for (Eigen::Index row = 0; row < equal.summary.values.rows(); ++row) {
    const auto detected = column(row, "detected_scenarios");
    const auto rate = column(row, "detection_rate");
    const std::string detected_text = detected && rate && *rate > 0.0
                                          ? fmt::format("{:.0f} of {:.0f}", *detected, *detected / *rate)
                                      : detected ? fmt::format("{:.0f}", *detected)
                                                 : kAbsent;
    table.rows.push_back({equal.summary.row_names[static_cast<std::size_t>(row)],
                          format_number(column(row, "target_per_hour")),
                          format_number(column(row, "threshold")),
                          format_number(column(row, "false_alarms_per_hour")),
                          format_number(column(row, "false_alarms_per_hour_upper95")), detected_text,
                          format_number(column(row, "median_time_to_detect_s"))});
  }
  table.notes.push_back(fmt::format(
      "Each threshold is the lowest at which the detector raises at most the target number of alarm "
      "events per hour on the clean test drives (in-sample: a point of its ROC). With {} clean hours a "
      "rate can only be a multiple of {} per hour, so targets between multiples round down.",
      format_number(equal.clean_hours), format_number(equal.resolution_per_hour)));
  return table;
}

std::optional<Table> external_trace_table(const DetectData& detect) {
  if (detect.external_scenarios.empty()) return std::nullopt;
  Table table{"External traces", {"trace", "file", "segment", "onset fix"}, {}, {}};
  for (const DetectorInfo& info : detect.detectors)
    table.header.push_back(info.name + ": time to detect (s)");
  for (const ExternalScenario& scenario : detect.external_scenarios) {
    std::vector<std::string> cells = {scenario.name, scenario.source, std::to_string(scenario.segment),
                                      std::to_string(scenario.onset_fix)};
    for (const DetectorInfo& info : detect.detectors) {
      const Eigen::Index row = detect.result_row(scenario.name, info.name);
      const auto detected = result_value(detect, row, "detected");
      cells.push_back(
          !detected
              ? kAbsent
              : (*detected == 0.0 ? "missed" : format_number(result_value(detect, row, "time_to_detect_s"))));
    }
    table.rows.push_back(std::move(cells));
  }
  table.notes.push_back(
      "Spoofed tracks supplied as files (gnssguard detect --trace, [[detect.trace]]), scored with the same "
      "detectors, "
      "thresholds and metrics as the injected attacks.");
  return table;
}

Table provenance_table(const ReportData& data) {
  Table table{"Provenance",
              {"input", "file", "stage", "git commit", "seed", "settings SHA-256", "created (UTC)"},
              {},
              {}};
  for (const InputFile& file : data.inputs) {
    if (!file.provenance) {
      table.rows.push_back({file.stage, file.path.string(), "missing", kAbsent, kAbsent, kAbsent, kAbsent});
      continue;
    }
    const Provenance& p = *file.provenance;
    table.rows.push_back({file.stage, file.path.string(), p.stage, p.git_commit, std::to_string(p.seed),
                          p.settings_sha256.substr(0, 12), p.created_utc});
  }
  table.notes.push_back("Data source: " + data_source_description(data));
  return table;
}

}  // namespace gnssguard::report
