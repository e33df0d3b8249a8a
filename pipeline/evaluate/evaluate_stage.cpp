// Evaluating the LSTM and its baselines: the evaluation computed as one EvaluateResult, then written once.
#include "evaluate/evaluate_stage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <span>

#include "core/error.hpp"
#include "core/parallel_for.hpp"
#include "core/sha256.hpp"
#include "evaluate/baselines.hpp"
#include "evaluate/error_metrics.hpp"
#include "io/provenance_attributes.hpp"
#include "label/label.hpp"
#include "model/lstm_predictor.hpp"
#include "model/trainer.hpp"
#include "predictor/predictor_data.hpp"
#include "schema/evaluate_file.hpp"
#include "schema/label_file.hpp"
#include "schema/model_file.hpp"
#include "stats/moments.hpp"
#include "stats/percentile.hpp"

namespace gnssguard {
namespace {

Eigen::VectorXd lstm_predictions(const LstmModel& model, const SequenceSet& set) {
  return predict(model, set.inputs).cast<double>();
}

Eigen::VectorXd targets_of(const LabelSet& labels, const std::vector<Eigen::Index>& rows) {
  Eigen::VectorXd target(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k)
    target[static_cast<Eigen::Index>(k)] = labels.target_step_m[rows[k]];
  return target;
}

Eigen::MatrixXd metrics_table(const std::vector<ErrorMetrics>& metrics) {
  Eigen::MatrixXd table(static_cast<Eigen::Index>(metrics.size()),
                        static_cast<Eigen::Index>(metric_names().size()));
  for (std::size_t r = 0; r < metrics.size(); ++r) {
    const std::vector<double> row = metrics[r].as_row();
    for (std::size_t c = 0; c < row.size(); ++c)
      table(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[c];
  }
  return table;
}

/// One split's LSTM predictions, before its baselines and histogram are added.
struct SplitEvaluation {
  std::string name;
  std::vector<Eigen::Index> rows;
  Eigen::VectorXd predicted;
  Eigen::VectorXd target;
  ErrorMetrics lstm;
};

NamedMatrix named_metrics(const std::vector<ErrorMetrics>& metrics, std::vector<std::string> row_names) {
  NamedMatrix table;
  table.values = metrics_table(metrics);
  table.column_names = metric_names();
  table.row_names = std::move(row_names);
  return table;
}

SplitEvaluationRecord split_record(const LabelSet& labels, const BaselineModels& baselines,
                                   const SplitEvaluation& split, int histogram_bins) {
  SplitEvaluationRecord record;
  record.name = split.name;
  record.sample_index.assign(split.rows.begin(), split.rows.end());
  record.target_step_m = split.target;
  record.predicted_step_m = split.predicted;
  record.abs_error_m = (split.predicted - split.target).cwiseAbs();
  std::vector<ErrorMetrics> rows = {split.lstm};
  std::vector<std::string> methods = {"lstm"};
  const auto baseline = baseline_predictions(labels, baselines, split.rows);
  for (std::size_t b = 0; b < baseline.size(); ++b) {
    rows.push_back(compute_error_metrics(baseline[b], split.target));
    methods.push_back(baseline_names()[b]);
  }
  record.metrics = named_metrics(rows, std::move(methods));
  const Histogram histogram = make_histogram(record.abs_error_m, histogram_bins);
  record.histogram_bin_edges_m = histogram.bin_edges;
  record.histogram_counts = histogram.counts;
  record.threshold_terms.values.resize(1, 1 + static_cast<Eigen::Index>(reported_percentiles().size()));
  record.threshold_terms.values(0, 0) = split.lstm.max_m;
  for (std::size_t p = 0; p < split.lstm.percentiles_m.size(); ++p)
    record.threshold_terms.values(0, static_cast<Eigen::Index>(p) + 1) = split.lstm.percentiles_m[p];
  record.threshold_terms.column_names = threshold_term_names();
  return record;
}

/// Rows mean, sd (n - 1), min, max of every column.
NamedMatrix seed_summary(const Eigen::MatrixXd& table) {
  NamedMatrix summary;
  summary.values.resize(4, table.cols());
  for (Eigen::Index c = 0; c < table.cols(); ++c) {
    const Eigen::VectorXd column = table.col(c);
    const std::span<const double> values(column.data(), static_cast<std::size_t>(column.size()));
    summary.values(0, c) = mean(values);
    summary.values(1, c) = sample_standard_deviation(values);
    summary.values(2, c) = column.minCoeff();
    summary.values(3, c) = column.maxCoeff();
  }
  summary.column_names = metric_names();
  summary.row_names = {"mean", "sd", "min", "max"};
  return summary;
}

/// The LSTM retrained with each seed (same data, hyperparameters), scored on the primary split.
/// A seed model.h5 was itself trained with is not trained again when `reuse_model_seed`: train
/// used the same options and data, so a retrain would give model.h5's network bit for bit.
SeedSpread seed_spread(const TrainedModel& trained, const LabelSet& labels, const SplitEvaluation& primary,
                       const std::vector<std::int64_t>& seeds, bool reuse_model_seed) {
  const int window = trained.model.config.window;
  const SplitId primary_id = primary.name == "test" ? kSplitTest : kSplitValidation;
  const SequenceSet train = make_split_sequences(labels, kSplitTrain, window);
  const SequenceSet validation = make_split_sequences(labels, kSplitValidation, window);
  const SequenceSet primary_set = make_split_sequences(labels, primary_id, window);
  std::vector<ErrorMetrics> seed_metrics(seeds.size());
  parallel_for(seeds.size(), [&](std::size_t s) {
    TrainOptions training = trained.training;
    training.seed = static_cast<std::uint64_t>(seeds[s]);
    if (reuse_model_seed && training.seed == trained.training.seed) {
      seed_metrics[s] = primary.lstm;  // model.h5's network on the primary split
      return;
    }
    const TrainResult result = train_lstm(train, validation, trained.model.config, training);
    seed_metrics[s] = compute_error_metrics(lstm_predictions(result.model, primary_set), primary.target);
  });
  SeedSpread spread;
  spread.seeds = seeds;
  spread.metrics = named_metrics(seed_metrics, {});
  spread.summary = seed_summary(spread.metrics.values);
  spread.split = primary.name;
  return spread;
}

double median_step_latency_us(const LstmModel& model, const SequenceSet& set, int steps) {
  LstmStepPredictor predictor(model);
  std::vector<double> micros;
  const Eigen::Index width = set.inputs.cols();
  std::vector<float> window(static_cast<std::size_t>(width));
  volatile float sink = 0.0f;
  for (int s = 0; s < steps && set.size() > 0; ++s) {
    const Eigen::Index row = s % set.size();
    for (Eigen::Index c = 0; c < width; ++c) window[static_cast<std::size_t>(c)] = set.inputs(row, c);
    const auto start = std::chrono::steady_clock::now();
    sink = sink + predictor.predict(window);
    micros.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
  }
  return finite_percentile(micros, 50.0);
}

}  // namespace

EvaluateOptions EvaluateOptions::from_manifest(ManifestSection section) {
  EvaluateOptions options;
  const std::vector<double> seeds = section.numbers("seeds", {1, 2, 3}, 0, 1e15);
  options.seeds.assign(seeds.begin(), seeds.end());
  options.histogram_bins =
      static_cast<int>(section.integer("histogram_bins", options.histogram_bins, 1, 10000));
  options.latency_steps =
      static_cast<int>(section.integer("latency_steps", options.latency_steps, 1, 10000000));
  section.finish();
  return options;
}

bool model_trained_on(const std::filesystem::path& model_file, const std::filesystem::path& label_file) {
  Provenance model_provenance;
  try {
    model_provenance = read_provenance(model_file);
  } catch (const DataError&) {
    return false;  // a model.h5 not written by train: nothing proves what it was trained on
  }
  const std::string label_sha256 = sha256_file(label_file);
  for (const ProvenanceInput& input : model_provenance.inputs) {
    if (input.sha256 == label_sha256) return true;
  }
  return false;
}

EvaluateResult compute_evaluation(const TrainedModel& trained, LabelSet labels,
                                  const EvaluateOptions& options, bool trained_on_labels,
                                  const std::string& label_file) {
  if (labels.feature_names != trained.feature_names) {
    throw DataError(label_file, label_file::kFeatures,
                    fmt::format("features differ from the model's ({})", model_file::kFeatureNames));
  }
  // The model owns its scaling: apply model.h5's, whatever label.h5 says.
  labels.normalization_min = trained.normalization_min;
  labels.normalization_max = trained.normalization_max;
  const int window = trained.model.config.window;
  const BaselineModels baselines = fit_baselines(labels);
  EvaluateResult result;
  std::vector<SplitEvaluation> splits;
  for (const auto& [id, name] : {std::pair{kSplitValidation, "validation"}, std::pair{kSplitTest, "test"}}) {
    SplitEvaluation split;
    split.name = name;
    const SequenceSet set = make_split_sequences(labels, id, window, &split.rows);
    if (set.size() == 0) continue;
    split.predicted = lstm_predictions(trained.model, set);
    split.target = targets_of(labels, split.rows);
    split.lstm = compute_error_metrics(split.predicted, split.target);
    result.splits.push_back(split_record(labels, baselines, split, options.histogram_bins));
    splits.push_back(std::move(split));
  }
  if (splits.empty()) {
    throw DataError(label_file, label_file::kSplit, "no validation or test sample to evaluate");
  }
  const SplitEvaluation& primary = splits.back();  // test when there is one
  if (!options.seeds.empty())
    result.seed_spread = seed_spread(trained, labels, primary, options.seeds, trained_on_labels);
  result.can_speed_scale = baselines.can_speed_scale;
  result.primary_split = primary.name;
  result.rmse_formula = "sqrt(mean(e^2)); the paper prints (1/N)*sqrt(sum e^2), a typo";
  const SequenceSet primary_set =
      make_split_sequences(labels, primary.name == "test" ? kSplitTest : kSplitValidation, window);
  result.step_latency_us_median = median_step_latency_us(trained.model, primary_set, options.latency_steps);
  return result;
}

void run_evaluate(const std::filesystem::path& model_file, const std::filesystem::path& label_file,
                  const std::filesystem::path& output, const EvaluateOptions& options,
                  const Provenance& provenance) {
  const TrainedModel trained = read_model_file(model_file);
  const EvaluateResult result =
      compute_evaluation(trained, read_label_file(label_file), options,
                         model_trained_on(model_file, label_file), label_file.string());
  write_evaluate_file(output, result, provenance);
  const SplitEvaluationRecord& primary = result.splits.back();
  const NamedMatrix& metrics = primary.metrics;
  std::cout << fmt::format(
      "evaluate: {} split: LSTM MAE {:.4f} m, RMSE {:.4f} m, max {:.4f} m; CAN speed x dt (scaled) MAE "
      "{:.4f} m\n",
      primary.name, *metrics.find("lstm", "mae_m"), *metrics.find("lstm", "rmse_m"),
      *metrics.find("lstm", "max_m"), *metrics.find(baseline_names()[1], "mae_m"));
}

}  // namespace gnssguard
