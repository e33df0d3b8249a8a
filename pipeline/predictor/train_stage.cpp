// Training and hyperparameter search on label.h5 (model.h5 is written by schema/model_file).
#include "predictor/train_stage.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "model/lstm_predictor.hpp"
#include "predictor/predictor_data.hpp"

namespace gnssguard {
namespace {

const std::vector<std::string>& searchable_names() {
  static const std::vector<std::string> names = {"hidden_units", "log10_learning_rate", "batch_size",
                                                 "window", "epochs"};
  return names;
}

TrainSearchOptions read_search(ManifestSection section, std::uint64_t seed) {
  TrainSearchOptions options;
  options.search.algorithm = section.string("algorithm", options.search.algorithm);
  options.search.max_trials = static_cast<int>(section.integer("max_trials", 20, 1, 100000));
  options.search.max_seconds = section.number("max_seconds", 0.0, 0.0, 1e7);
  options.search.seed = seed;
  options.objective = section.string("objective", options.objective, {"validation_mae", "validation_max"});
  for (const std::string& name : searchable_names()) {
    if (!section.has(name)) continue;
    const std::vector<double> bounds = section.numbers(name, {});
    if (bounds.size() != 2 || !(bounds[0] < bounds[1])) {
      throw ConfigError(section.file(), section.key_name(name), "expected [lower, upper] with lower < upper");
    }
    const bool integer = name != "log10_learning_rate";
    if (integer && bounds[0] < 1)
      throw ConfigError(section.file(), section.key_name(name), "lower bound must be at least 1");
    options.parameters.push_back({name, bounds[0], bounds[1], integer, false});
  }
  if (options.parameters.empty()) {
    throw ConfigError(section.file(), section.path(),
                      fmt::format("no parameter to search; give bounds for any of {}",
                                  fmt::join(searchable_names(), ", ")));
  }
  section.finish();
  naming_file(section.file(), [&] { options.search.validate(options.parameters); });
  return options;
}

/// The options with one trial's hyperparameters applied.
TrainStageOptions with_trial(TrainStageOptions options, const TrainSearchOptions& search,
                             const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string& name = search.parameters[i].name;
    if (name == "hidden_units")
      options.network.hidden_units.assign(options.network.hidden_units.size(), static_cast<int>(values[i]));
    if (name == "log10_learning_rate") options.training.learning_rate = std::pow(10.0, values[i]);
    if (name == "batch_size") options.training.batch_size = static_cast<int>(values[i]);
    if (name == "window") options.network.window = static_cast<int>(values[i]);
    if (name == "epochs") options.training.epochs = static_cast<int>(values[i]);
  }
  return options;
}

double max_abs_error(const LstmModel& model, const SequenceSet& set) {
  const Eigen::VectorXf predicted = predict(model, set.inputs);
  return static_cast<double>((predicted - set.targets).cwiseAbs().maxCoeff());
}

TrainedModel train_once(const LabelSet& labels, const TrainStageOptions& options, bool show_progress) {
  LstmConfig config = options.network;
  config.input_features = static_cast<int>(labels.features.cols());
  const SequenceSet train = make_split_sequences(labels, kSplitTrain, config.window);
  const SequenceSet validation = make_split_sequences(labels, kSplitValidation, config.window);
  Progress progress("train", "epochs", static_cast<std::size_t>(options.training.epochs));
  const TrainResult result =
      train_lstm(train, validation, config, options.training, [&](const EpochReport& report) {
        if (show_progress)
          progress.update(static_cast<std::size_t>(report.epoch),
                          fmt::format("train {:.4f}  val {:.4f}", report.train_loss, report.validation_loss));
      });
  progress.finish();
  TrainedModel trained;
  trained.model = result.model;
  trained.feature_names = labels.feature_names;
  trained.normalization_min = labels.normalization_min;
  trained.normalization_max = labels.normalization_max;
  trained.training = options.training;
  trained.train_loss = result.train_loss;
  trained.validation_loss = result.validation_loss;
  trained.best_epoch = result.best_epoch;
  trained.stopped_early = result.stopped_early;
  trained.seconds = result.seconds;
  return trained;
}

}  // namespace

TrainStageOptions TrainStageOptions::from_manifest(ManifestSection section, std::uint64_t seed) {
  TrainStageOptions options;
  const std::vector<double> hidden = section.numbers("hidden_units", {50.0}, 1.0, 4096.0);
  options.network.hidden_units.clear();
  for (double units : hidden) options.network.hidden_units.push_back(static_cast<int>(units));
  options.network.window = static_cast<int>(section.integer("window", 1, 1, 1000));
  options.manifest_file = section.file();
  options.window_key = section.key_name("window");
  options.network.init = section.string("init", "keras", {"keras", "pytorch"}) == "keras"
                             ? Initialization::kKeras
                             : Initialization::kPyTorch;
  options.training.epochs = static_cast<int>(section.integer("epochs", 100, 1, 100000));
  options.training.batch_size = static_cast<int>(section.integer("batch_size", 50, 1, 1000000));
  options.training.learning_rate = section.number("learning_rate", 0.01, 1e-8, 10.0);
  options.training.loss.kind = loss_kind_from_string(section.string("loss", "mae", {"mae", "mse", "huber"}));
  options.training.loss.huber_delta = section.number("huber_delta", 1.0, 1e-9, 1e9);
  options.training.shuffle = section.boolean("shuffle", true);
  options.training.patience = static_cast<int>(section.integer("patience", 0, 0, 100000));
  options.training.keep_best = section.string("keep", "best", {"best", "last"}) == "best";
  options.training.seed =
      static_cast<std::uint64_t>(section.integer("seed", static_cast<long long>(seed), 0));
  if (section.has("search")) options.search = read_search(section.table("search"), options.training.seed);
  section.finish();
  naming_file(section.file(), [&] { options.training.validate(); });
  return options;
}

namespace {

// A window longer than every run of samples of a split in one segment leaves nothing to learn
// from (or to validate on): say so naming the key, before training starts.
void check_window_fits(const LabelSet& labels, const TrainStageOptions& options) {
  for (const auto& [split, name] :
       {std::pair{kSplitTrain, "training"}, std::pair{kSplitValidation, "validation"}}) {
    if (make_split_sequences(labels, split, options.network.window).size() == 0) {
      throw ConfigError(
          options.manifest_file, options.window_key,
          fmt::format("window {} leaves no {} sequence: no {} sample has {} earlier samples in its segment",
                      options.network.window, name, name, options.network.window - 1));
    }
  }
}

}  // namespace

TrainedModel train_model(const LabelSet& labels, const TrainStageOptions& options) {
  if (!options.search) {
    check_window_fits(labels, options);
    return train_once(labels, options, true);
  }
  const TrainSearchOptions& search = *options.search;
  Progress progress("search", "trials", static_cast<std::size_t>(search.search.max_trials));
  const SearchResult result = minimise(
      search.parameters, search.search,
      [&](const std::vector<double>& values) {
        const TrainStageOptions trial = with_trial(options, search, values);
        const TrainedModel trained = train_once(labels, trial, false);
        if (search.objective == "validation_mae") {
          return *std::min_element(trained.validation_loss.begin(), trained.validation_loss.end());
        }
        return max_abs_error(trained.model,
                             make_split_sequences(labels, kSplitValidation, trial.network.window));
      },
      [&](const SearchResult& so_far) {
        progress.update(static_cast<std::size_t>(so_far.evaluations),
                        fmt::format("best {:.4f} m", so_far.trials[so_far.best_trial].objective));
      });
  progress.finish();
  TrainedModel best =
      train_once(labels, with_trial(options, search, result.trials[result.best_trial].values), true);
  best.search = result;
  for (const auto& parameter : search.parameters) best.search_parameter_names.push_back(parameter.name);
  best.search_algorithm = search.search.algorithm;
  best.search_objective = search.objective;
  return best;
}

}  // namespace gnssguard
