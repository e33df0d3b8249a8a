// Summarising the drawn onsets: counts, exact intervals and percentiles per attack and detector.
#include "detection/evaluation/onset_summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "attack/onset_draw.hpp"
#include "stats/percentile.hpp"
#include "stats/proportion_interval.hpp"

namespace gnssguard {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kHalf = 0.5;  // "caught at least half the time"

struct Tally {
  std::size_t onsets = 0, detected = 0, caught_early = 0;
  std::vector<double> offsets_m, times_s;

  void add(const AttackDetection& detection, double caught_before_offset_m) {
    ++onsets;
    if (!detection.detected) return;
    ++detected;
    // Before the fake was that far off undetected: a replay or a large jump caught at its first
    // fix counts, as it does in the single-onset "caught before 3.5 m" counts.
    if (detection.max_undetected_offset_m < caught_before_offset_m) ++caught_early;
    offsets_m.push_back(detection.offset_at_detection_m);
    times_s.push_back(detection.time_to_detect_s);
  }
};

double percentile_or_nan(const std::vector<double>& values, double p) {
  return values.empty() ? kNan : finite_percentile(values, p);
}

std::vector<double> tally_row(const Tally& tally, bool control, double rate_mps) {
  const ProportionInterval detected = proportion_interval(tally.detected, tally.onsets);
  const ProportionInterval early = proportion_interval(tally.caught_early, tally.onsets);
  return {control ? 1.0 : 0.0,
          static_cast<double>(tally.onsets),
          static_cast<double>(tally.detected),
          detected.estimate,
          detected.lower,
          detected.upper,
          static_cast<double>(tally.caught_early),
          early.estimate,
          early.lower,
          early.upper,
          percentile_or_nan(tally.offsets_m, 50.0),
          percentile_or_nan(tally.offsets_m, 90.0),
          percentile_or_nan(tally.times_s, 50.0),
          percentile_or_nan(tally.times_s, 90.0),
          rate_mps};
}

NamedMatrix matrix_of(const std::vector<std::vector<double>>& rows, const std::vector<std::string>& columns) {
  NamedMatrix matrix;
  matrix.column_names = columns;
  matrix.values.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < columns.size(); ++c)
      matrix.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
  return matrix;
}

/// Per (detector, car): each cross-track rate's tally, then the smallest rates that reach half.
void add_smallest_drift_rates(OnsetSummaryRecord& record, const std::vector<ScenarioRun>& runs,
                              const std::vector<std::string>& detector_ids,
                              const std::vector<std::string>& segment_sources,
                              double caught_before_offset_m) {
  std::vector<std::string> cars;
  for (const ScenarioRun& run : runs) {
    if (!run.drawn || !std::isfinite(run.drawn->cross_track_rate_mps) || run.control) continue;
    const std::string car = test_car(segment_sources.at(run.segment));
    if (std::find(cars.begin(), cars.end(), car) == cars.end()) cars.push_back(car);
  }
  std::vector<std::vector<double>> rows;
  for (std::size_t d = 0; d < detector_ids.size(); ++d) {
    for (const std::string& car : cars) {
      std::map<double, Tally> by_rate;  // ordered by rate
      for (const ScenarioRun& run : runs) {
        if (!run.drawn || !std::isfinite(run.drawn->cross_track_rate_mps) || run.control) continue;
        if (test_car(segment_sources.at(run.segment)) != car) continue;
        by_rate[run.drawn->cross_track_rate_mps].add(run.detections[d], caught_before_offset_m);
      }
      std::vector<double> row = {kNan, kNan, kNan, kNan, kNan, static_cast<double>(by_rate.size())};
      for (const auto& [rate_mps, tally] : by_rate) {
        const ProportionInterval early = proportion_interval(tally.caught_early, tally.onsets);
        if (std::isnan(row[0]) && early.estimate >= kHalf)
          row = {rate_mps, early.estimate, early.lower, early.upper, row[4], row[5]};
        if (std::isnan(row[4]) && early.lower >= kHalf) row[4] = rate_mps;
      }
      rows.push_back(row);
      record.drift_rate_detector.push_back(detector_ids[d]);
      record.drift_rate_car.push_back(car);
    }
  }
  record.smallest_drift_rate = matrix_of(rows, smallest_drift_rate_columns());
}

}  // namespace

std::string test_car(const std::string& segment_source) {
  const std::size_t bar = segment_source.rfind('|');
  if (bar == std::string::npos) return kAllConditions;
  const std::size_t slash = segment_source.rfind('/', bar);
  return segment_source.substr(slash == std::string::npos ? 0 : slash + 1,
                               bar - (slash == std::string::npos ? 0 : slash + 1));
}

std::optional<OnsetSummaryRecord> summarise_onsets(const std::vector<ScenarioRun>& runs,
                                                   const std::vector<std::string>& detector_ids,
                                                   const std::vector<std::string>& segment_sources,
                                                   double caught_before_offset_m) {
  std::vector<std::string> attacks;
  for (const ScenarioRun& run : runs) {
    if (run.drawn && std::find(attacks.begin(), attacks.end(), run.drawn->base_name) == attacks.end())
      attacks.push_back(run.drawn->base_name);
  }
  if (attacks.empty()) return std::nullopt;
  OnsetSummaryRecord record;
  record.caught_before_offset_m = caught_before_offset_m;
  record.interval = "Clopper-Pearson (exact binomial), two-sided 95 %";
  std::vector<std::string> conditions = {kAllConditions};
  for (const DriveCondition condition : kDriveConditions) conditions.emplace_back(to_string(condition));
  std::vector<std::vector<double>> rows;
  for (const std::string& attack : attacks) {
    for (std::size_t d = 0; d < detector_ids.size(); ++d) {
      for (const std::string& condition : conditions) {
        Tally tally;
        bool control = false;
        double rate_mps = kNan;
        for (const ScenarioRun& run : runs) {
          if (!run.drawn || run.drawn->base_name != attack) continue;
          if (condition != kAllConditions && run.drawn->condition != condition) continue;
          control = run.control;
          rate_mps = run.drawn->cross_track_rate_mps;
          tally.add(run.detections[d], caught_before_offset_m);
        }
        if (tally.onsets == 0) continue;
        rows.push_back(tally_row(tally, control, rate_mps));
        record.attack.push_back(attack);
        record.detector.push_back(detector_ids[d]);
        record.condition.push_back(condition);
      }
    }
  }
  record.table = matrix_of(rows, onset_summary_columns());
  add_smallest_drift_rates(record, runs, detector_ids, segment_sources, caught_before_offset_m);
  return record;
}

std::string onset_summary_lines(const DetectResult& result) {
  if (!result.onsets) return "";
  const OnsetSummaryRecord& onsets = *result.onsets;
  const NamedMatrix& table = onsets.table;
  std::string text = fmt::format(
      "detect: many onsets: caught before {} m off of n [{} interval] (detected at all); "
      "a control: onsets with a false alarm after the onset\n",
      onsets.caught_before_offset_m, onsets.interval);
  const Eigen::Index n = table.column_index("onsets"), early = table.column_index("caught_early"),
                     low = table.column_index("caught_early_lower95"),
                     high = table.column_index("caught_early_upper95"),
                     detected = table.column_index("detected"), control = table.column_index("control");
  std::string line;
  for (Eigen::Index r = 0; r < table.values.rows(); ++r) {
    if (onsets.condition[r] != kAllConditions) continue;
    if (line.empty() || (r > 0 && onsets.attack[r] != onsets.attack[r - 1]) || line.size() > 100) {
      if (!line.empty()) text += line + "\n";
      line = fmt::format("detect: {:<26}", onsets.attack[r]);
    }
    if (table.values(r, control) > 0.5) {
      line +=
          fmt::format(" {}:{}/{} alarmed", onsets.detector[r], table.values(r, detected), table.values(r, n));
    } else {
      line += fmt::format(" {}:{}/{} [{:.2f},{:.2f}] ({})", onsets.detector[r], table.values(r, early),
                          table.values(r, n), table.values(r, low), table.values(r, high),
                          table.values(r, detected));
    }
  }
  if (!line.empty()) text += line + "\n";
  const NamedMatrix& rates = onsets.smallest_drift_rate;
  for (Eigen::Index r = 0; r < rates.values.rows(); ++r) {
    auto rate = [&](const char* column) {
      const double value = rates.values(r, rates.column_index(column));
      return std::isfinite(value) ? fmt::format("{} m/s", value) : std::string("none");
    };
    text += fmt::format(
        "detect: smallest cross-track drift caught >= half the time before {} m, {} on {}: "
        "{} (estimate), {} (lower 95 % bound)\n",
        onsets.caught_before_offset_m, onsets.drift_rate_detector[r], onsets.drift_rate_car[r],
        rate("rate_point_mps"), rate("rate_lower95_mps"));
  }
  return text;
}

}  // namespace gnssguard
