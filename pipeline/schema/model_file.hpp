// model.h5 (train): the LSTM, the input scaling it expects, its training history and the search
// trace. The one reader and writer of the file; layout in docs/hdf5-schema.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/provenance.hpp"
#include "model/lstm_model.hpp"
#include "model/trainer.hpp"
#include "search/hyperparameter_search.hpp"

namespace gnssguard::model_file {
inline constexpr const char* kModel = "/model";
inline constexpr const char* kParameters = "/model/parameters";
inline constexpr const char* kFeatureNames = "/model/feature_names";
inline constexpr const char* kNormalizationMin = "/normalization/min";
inline constexpr const char* kNormalizationMax = "/normalization/max";
inline constexpr const char* kTraining = "/training";
inline constexpr const char* kTrainLoss = "/training/train_loss";
inline constexpr const char* kValidationLoss = "/training/validation_loss";
inline constexpr const char* kSearch = "/search";
inline constexpr const char* kSearchValues = "/search/values";
inline constexpr const char* kSearchObjective = "/search/objective";
inline constexpr const char* kSearchSeconds = "/search/seconds";
inline constexpr const char* kSearchFromCache = "/search/from_cache";
}  // namespace gnssguard::model_file

namespace gnssguard {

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

void write_model_file(const std::filesystem::path& output, const TrainedModel& trained,
                      const Provenance& provenance);
/// The network, scaling and training options (what evaluate and detect need) and the loss curves;
/// not the search trace. DataError naming the file and dataset for a missing or mis-sized one.
TrainedModel read_model_file(const std::filesystem::path& path);

/// The search trace as the report shows it (/search).
struct ModelSearchTrace {
  Eigen::VectorXd objective;
  std::string objective_name;
  std::string algorithm;
  std::int64_t best_trial = -1;
};

/// How the model was trained, as the report shows it: the loss curves, the loss, the best epoch and
/// the search trace when there was a search.
struct ModelHistory {
  Eigen::VectorXd train_loss;
  Eigen::VectorXd validation_loss;
  std::string loss_name;         ///< empty when the file does not record it
  std::int64_t best_epoch = -1;  ///< -1 when the file does not record it
  std::optional<ModelSearchTrace> search;
};

/// The loss curves (DataError naming the file and dataset when missing or mis-sized), the loss name,
/// best epoch and search trace (each absent when the file lacks it).
ModelHistory read_model_history(const std::filesystem::path& path);

/// "50" or "64,32".
std::string hidden_units_text(const std::vector<int>& hidden_units);

}  // namespace gnssguard
