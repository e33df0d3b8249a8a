// The report's figures, built from the data read from HDF5: the paper's Figures 3, 4, 5, 8 and 9
// (Dasgupta et al., TRB 2021) and ours (spoofed tracks on an ENU plane, ROC, hyperparameter search).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "report/gnuplot_figure.hpp"
#include "report/report_data.hpp"

namespace gnssguard::report {

/// Figure 3: the target step distance of every sample against its index, one series per split.
Figure step_distance_figure(const LabelData& label);

/// Figure 4: training and validation loss per epoch, the best epoch marked when recorded.
Figure loss_figure(const ModelData& model);

/// The search trace: objective per trial and the best so far.
Figure search_figure(const SearchTrace& search);

/// Figure 5: true and predicted step distance over the samples of `split`.
Figure prediction_figure(const EvaluateData& evaluate, const std::string& split);

/// Figure 8: histogram of the absolute LSTM error on `split` with its max and percentile lines.
Figure error_histogram_figure(const EvaluateData& evaluate, const std::string& split);

/// Figure 9a: distance between the true and spoofed position over time, onset marked.
Figure offset_figure(const std::string& scenario_id, const AttackScenario& scenario);

/// Figure 9b: `detector`'s score on the scenario against its threshold, onset and first alarm marked.
Figure residual_figure(const std::string& scenario_id, const AttackScenario& scenario,
                       const DetectorInfo& detector, const DetectorTrace& trace);

/// The true and spoofed tracks in metres east/north of the first true fix (exact ENU frame).
Figure track_figure(const std::string& scenario_id, const AttackScenario& scenario);

/// ROC of every detector that has one: detection probability against clean false-alarm rate.
std::optional<Figure> roc_figure(const DetectData& detect);
/// The clean test scores' 99th percentile per CAN speed bin, as multiples of each detector's
/// threshold (1 = alarm), log scale: a normalisation that holds is flat and below 1.
std::optional<Figure> score_by_speed_figure(const DetectData& detect);

/// detect.h5 /onsets: each attack's probability of being caught before caught_before_offset_m, with
/// its 95 % interval, one series per detector (attacks numbered as in the many-onset table, the
/// detectors side by side); nullopt without /onsets.
std::optional<Figure> onset_figure(const DetectData& detect);

/// Index of the first alarm at or after `onset_fix`, or -1.
Eigen::Index first_alarm_at_or_after(const std::vector<std::uint8_t>& alarm, std::int64_t onset_fix);

/// The split a report shows first: evaluate's primary_split, else test, else validation, else any.
std::string shown_split(const EvaluateData& evaluate);

}  // namespace gnssguard::report
