// The report's tables as text cells: the paper's numbers beside ours (every one of ours read from
// HDF5), the baselines, seeds, threshold ablation, attack suite and provenance.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "report/report_data.hpp"

namespace gnssguard::report {

struct Table {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  ///< each as long as header
  std::vector<std::string> notes;              ///< shown under the table
};

/// A number with 4 significant digits ("0.02421", "1.565", "4.6e-05"); "—" when absent or not finite.
std::string format_number(std::optional<double> value);

/// How the data compare with the paper's (real comma2k19, one chunk): "synthetic (…)", "real comma2k19
/// (…)" or "unknown (…)", decided from align.h5's segment `source` paths (a synthetic tree holds synth.h5).
std::string data_source_description(const ReportData& data);

/// The scenario standing for the paper's exit-ramp spoof: the first whose name holds "exit", else
/// the first of type "route", else the first; nullopt without scenarios.
std::optional<std::size_t> exit_ramp_scenario(const AttacksData& attacks);

/// Paper versus ours: RMSE, MAE, max, min, gamma, exit-ramp detection, latency per detection step.
/// `detector` is the detector that stands for the paper's (normally "paper").
Table paper_comparison_table(const ReportData& data, const std::string& detector);

/// One table per split of evaluate `/metrics/<split>`.
std::vector<Table> baseline_tables(const EvaluateData& evaluate);

/// The LSTM retrained per seed: each seed's metrics and the mean/sd/min/max summary.
std::optional<Table> seed_table(const EvaluateData& evaluate);

/// Each detector's threshold rule with its detections over the attack suite and clean false alarms.
Table threshold_ablation_table(const DetectData& detect, std::size_t scenario_count);

/// Each scenario (name, type, onset, duration, largest offset) and each detector's time to detect.
Table attack_suite_table(const AttacksData& attacks, const DetectData* detect);

/// Every detector at each common false-alarm budget (detect.h5 /equal_far): its threshold there,
/// the rate it achieves, and how many attacks it then detects and how fast; nullopt without /equal_far.
std::optional<Table> equal_false_alarm_table(const DetectData& detect);

/// The external traces detect scored (--trace, [[detect.trace]]) with each detector's time to
/// detect; nullopt when there were none.
std::optional<Table> external_trace_table(const DetectData& detect);

/// The base attacks of /onsets in the order of their first row (numbered from 1 in the table and figure).
std::vector<std::string> onset_attacks(const OnsetSummaryRecord& onsets);

/// detect.h5 /onsets: per attack, detector and condition, caught early and detected with their
/// intervals, offsets and times at detection; nullopt without /onsets.
std::optional<Table> onset_table(const DetectData& detect);

/// detect.h5 /onsets/smallest_drift_rate per detector and test car; nullopt without it.
std::optional<Table> smallest_drift_rate_table(const DetectData& detect);

/// One row per input: stage, commit, seed, settings hash, creation time.
Table provenance_table(const ReportData& data);

}  // namespace gnssguard::report
