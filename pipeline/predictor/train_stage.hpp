// The train stage: label.h5 -> model.h5. Trains the paper's LSTM (or any configuration the
// manifest gives) and, with [train.search], searches hyperparameters with NLopt first.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "core/provenance.hpp"
#include "label/label.hpp"
#include "model/lstm_model.hpp"
#include "model/trainer.hpp"
#include "search/hyperparameter_search.hpp"

namespace gnssguard {

/// [train.search]: which hyperparameters to search, within which bounds, by which NLopt algorithm.
struct TrainSearchOptions {
  SearchOptions search;
  std::vector<SearchParameter> parameters;  ///< names: hidden_units, log10_learning_rate, batch_size, window, epochs
  std::string objective = "validation_mae";  ///< or "validation_max" (the threshold uses the maximum)
};

/// [train].
struct TrainStageOptions {
  LstmConfig network;   ///< input_features is set from the label file
  TrainOptions training;
  std::optional<TrainSearchOptions> search;
  std::string manifest_file;               ///< for errors about values that do not fit the label file
  std::string window_key = "train.window";  ///< "train.window (line N)"

  static TrainStageOptions from_manifest(ManifestSection section, std::uint64_t seed);
};

/// Everything model.h5 holds: the network and the scaling it expects, its training history and
/// the search trace.
struct TrainedModel {
  LstmModel model;
  std::vector<std::string> feature_names;
  Eigen::VectorXd normalization_min;
  Eigen::VectorXd normalization_max;
  TrainOptions training;
  std::vector<double> train_loss;
  std::vector<double> validation_loss;
  int best_epoch = 0;
  bool stopped_early = false;
  double seconds = 0.0;
  std::optional<SearchResult> search;
  std::vector<std::string> search_parameter_names;
  std::string search_algorithm;
  std::string search_objective;
};

/// Trains (after the search, if any) on the label set. Deterministic for the options' seed.
TrainedModel train_model(const LabelSet& labels, const TrainStageOptions& options);

void write_model_file(const std::filesystem::path& output, const TrainedModel& trained, const Provenance& provenance);
TrainedModel read_model_file(const std::filesystem::path& path);

/// "50" or "64,32".
std::string hidden_units_text(const std::vector<int>& hidden_units);

}  // namespace gnssguard
