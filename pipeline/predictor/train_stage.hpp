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
#include "schema/model_file.hpp"
#include "search/hyperparameter_search.hpp"

namespace gnssguard {

/// [train.search]: which hyperparameters to search, within which bounds, by which NLopt algorithm.
struct TrainSearchOptions {
  SearchOptions search;
  std::vector<SearchParameter>
      parameters;  ///< names: hidden_units, log10_learning_rate, batch_size, window, epochs
  std::string objective = "validation_mae";  ///< or "validation_max" (the threshold uses the maximum)
};

/// [train].
struct TrainStageOptions {
  LstmConfig network;  ///< input_features is set from the label file
  TrainOptions training;
  std::optional<TrainSearchOptions> search;
  std::string manifest_file;                ///< for errors about values that do not fit the label file
  std::string window_key = "train.window";  ///< "train.window (line N)"

  static TrainStageOptions from_manifest(ManifestSection section, std::uint64_t seed);
};

/// Trains (after the search, if any) on the label set. Deterministic for the options' seed.
TrainedModel train_model(const LabelSet& labels, const TrainStageOptions& options);

}  // namespace gnssguard
