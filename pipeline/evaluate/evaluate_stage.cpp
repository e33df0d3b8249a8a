// Evaluating the LSTM and its baselines.
#include "evaluate/evaluate_stage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <iostream>

#include "core/error.hpp"
#include "evaluate/baselines.hpp"
#include "evaluate/error_metrics.hpp"
#include "io/hdf5_writer.hpp"
#include "label/label.hpp"
#include "model/lstm_predictor.hpp"
#include "model/trainer.hpp"
#include "predictor/predictor_data.hpp"
#include "predictor/train_stage.hpp"
#include "stats/moments.hpp"
#include "stats/percentile.hpp"

namespace gnssguard {
namespace {

Eigen::VectorXd lstm_predictions(const LstmModel& model, const SequenceSet& set) {
  return predict(model, set.inputs).cast<double>();
}

Eigen::VectorXd targets_of(const LabelSet& labels, const std::vector<Eigen::Index>& rows) {
  Eigen::VectorXd target(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k) target[static_cast<Eigen::Index>(k)] = labels.target_step_m[rows[k]];
  return target;
}

Eigen::MatrixXd metrics_table(const std::vector<ErrorMetrics>& metrics) {
  Eigen::MatrixXd table(static_cast<Eigen::Index>(metrics.size()), static_cast<Eigen::Index>(metric_names().size()));
  for (std::size_t r = 0; r < metrics.size(); ++r) {
    const std::vector<double> row = metrics[r].as_row();
    for (std::size_t c = 0; c < row.size(); ++c) table(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[c];
  }
  return table;
}

struct SplitEvaluation {
  std::string name;
  std::vector<Eigen::Index> rows;
  Eigen::VectorXd predicted;
  Eigen::VectorXd target;
  ErrorMetrics lstm;
};

void write_split(Hdf5Writer& writer, const LabelSet& labels, const BaselineModels& baselines, const SplitEvaluation& split,
                 int histogram_bins) {
  const std::string predictions = "/predictions/" + split.name;
  const Eigen::VectorXd abs_error = (split.predicted - split.target).cwiseAbs();
  writer.write(predictions + "/sample_index", std::vector<std::int64_t>(split.rows.begin(), split.rows.end()), {"1", {}, "row in label.h5 /samples"});
  writer.write(predictions + "/target_step_m", split.target, {"m", {}, "Haversine step distance"});
  writer.write(predictions + "/predicted_step_m", split.predicted, {"m", {}, "LSTM prediction"});
  writer.write(predictions + "/abs_error_m", abs_error, {"m", {}, "|predicted - target|"});

  std::vector<ErrorMetrics> rows = {split.lstm};
  std::vector<std::string> methods = {"lstm"};
  const auto baseline = baseline_predictions(labels, baselines, split.rows);
  for (std::size_t b = 0; b < baseline.size(); ++b) {
    rows.push_back(compute_error_metrics(baseline[b], split.target));
    methods.push_back(baseline_names()[b]);
  }
  writer.write("/metrics/" + split.name, metrics_table(rows), {"m", metric_names(), "rows: /metrics/" + split.name + "_methods"});
  writer.write("/metrics/" + split.name + "_methods", methods, {"1", {}, "row names of /metrics/" + split.name});

  const Histogram histogram = make_histogram(abs_error, histogram_bins);
  writer.write("/histogram/" + split.name + "/bin_edges_m", histogram.bin_edges, {"m", {}, ""});
  writer.write("/histogram/" + split.name + "/counts", histogram.counts, {"1", {}, "samples per bin"});

  Eigen::VectorXd terms(1 + static_cast<Eigen::Index>(reported_percentiles().size()));
  terms[0] = split.lstm.max_m;
  for (std::size_t p = 0; p < split.lstm.percentiles_m.size(); ++p) terms[static_cast<Eigen::Index>(p) + 1] = split.lstm.percentiles_m[p];
  writer.write("/threshold_terms/" + split.name, terms, {"m", {"max", "p50", "p90", "p95", "p99", "p99_9"}, "candidate prediction-error terms"});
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
    micros.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
  }
  return finite_percentile(micros, 50.0);
}

}  // namespace

EvaluateOptions EvaluateOptions::from_manifest(ManifestSection section) {
  EvaluateOptions options;
  const std::vector<double> seeds = section.numbers("seeds", {1, 2, 3}, 0, 1e15);
  options.seeds.assign(seeds.begin(), seeds.end());
  options.histogram_bins = static_cast<int>(section.integer("histogram_bins", options.histogram_bins, 1, 10000));
  options.latency_steps = static_cast<int>(section.integer("latency_steps", options.latency_steps, 1, 10000000));
  section.finish();
  return options;
}

void run_evaluate(const std::filesystem::path& model_file, const std::filesystem::path& label_file,
                  const std::filesystem::path& output, const EvaluateOptions& options, const Provenance& provenance) {
  const TrainedModel trained = read_model_file(model_file);
  LabelSet labels = read_label_file(label_file);
  if (labels.feature_names != trained.feature_names) {
    throw DataError(label_file.string(), "/samples/features", "features differ from the model's (/model/feature_names)");
  }
  // The model owns its scaling: apply model.h5's, whatever label.h5 says.
  labels.normalization_min = trained.normalization_min;
  labels.normalization_max = trained.normalization_max;
  const int window = trained.model.config.window;
  const BaselineModels baselines = fit_baselines(labels);

  Hdf5Writer writer(output);
  std::vector<SplitEvaluation> splits;
  for (const auto& [id, name] : {std::pair{kSplitValidation, "validation"}, std::pair{kSplitTest, "test"}}) {
    SplitEvaluation split;
    split.name = name;
    const SequenceSet set = make_split_sequences(labels, id, window, &split.rows);
    if (set.size() == 0) continue;
    split.predicted = lstm_predictions(trained.model, set);
    split.target = targets_of(labels, split.rows);
    split.lstm = compute_error_metrics(split.predicted, split.target);
    write_split(writer, labels, baselines, split, options.histogram_bins);
    splits.push_back(std::move(split));
  }
  if (splits.empty()) throw DataError(label_file.string(), "/samples/split", "no validation or test sample to evaluate");
  const SplitEvaluation& primary = splits.back();  // test when there is one

  // Seed spread: retrain with each seed (same data, hyperparameters), score the primary split.
  const SplitId primary_id = primary.name == "test" ? kSplitTest : kSplitValidation;
  const SequenceSet train = make_split_sequences(labels, kSplitTrain, window);
  const SequenceSet validation = make_split_sequences(labels, kSplitValidation, window);
  const SequenceSet primary_set = make_split_sequences(labels, primary_id, window);
  std::vector<ErrorMetrics> seed_metrics(options.seeds.size());
  const auto seed_count = static_cast<long>(options.seeds.size());
#pragma omp parallel for schedule(static, 1)
  for (long s = 0; s < seed_count; ++s) {
    TrainOptions training = trained.training;
    training.seed = static_cast<std::uint64_t>(options.seeds[static_cast<std::size_t>(s)]);
    const TrainResult result = train_lstm(train, validation, trained.model.config, training);
    seed_metrics[static_cast<std::size_t>(s)] = compute_error_metrics(lstm_predictions(result.model, primary_set), primary.target);
  }
  if (!seed_metrics.empty()) {
    const Eigen::MatrixXd table = metrics_table(seed_metrics);
    writer.write("/seeds/seed", std::vector<std::int64_t>(options.seeds.begin(), options.seeds.end()), {"1", {}, "training seed"});
    writer.write("/seeds/metrics", table, {"m", metric_names(), "LSTM retrained per seed, on the " + primary.name + " split"});
    Eigen::MatrixXd summary(4, table.cols());
    for (Eigen::Index c = 0; c < table.cols(); ++c) {
      const Eigen::VectorXd column = table.col(c);
      const std::span<const double> values(column.data(), static_cast<std::size_t>(column.size()));
      summary(0, c) = mean(values);
      summary(1, c) = sample_standard_deviation(values);
      summary(2, c) = column.minCoeff();
      summary(3, c) = column.maxCoeff();
    }
    writer.write("/seeds/summary", summary, {"m", metric_names(), "rows: /seeds/summary_rows"});
    writer.write("/seeds/summary_rows", std::vector<std::string>{"mean", "sd", "min", "max"}, {"1", {}, ""});
  }

  writer.set_attribute("/", "can_speed_scale", baselines.can_speed_scale);
  writer.set_attribute("/", "primary_split", primary.name);
  writer.set_attribute("/", "rmse_formula", std::string("sqrt(mean(e^2)); the paper prints (1/N)*sqrt(sum e^2), a typo"));
  writer.set_attribute("/", "step_latency_us_median", median_step_latency_us(trained.model, primary_set, options.latency_steps));
  write_provenance(writer, provenance);
  writer.commit();
  std::cout << fmt::format("evaluate: {} split: LSTM MAE {:.4f} m, RMSE {:.4f} m, max {:.4f} m; CAN speed x dt (scaled) MAE {:.4f} m\n",
                           primary.name, primary.lstm.mae_m, primary.lstm.rmse_m, primary.lstm.max_m,
                           compute_error_metrics(baseline_predictions(labels, baselines, primary.rows)[1], primary.target).mae_m);
}

}  // namespace gnssguard
