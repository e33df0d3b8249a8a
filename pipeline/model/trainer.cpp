// Mini-batch Adam training loop with Keras-style loss reporting, shuffling and early stopping.
#include "model/trainer.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.hpp"
#include "core/random_numbers.hpp"
#include "model/lstm_network.hpp"
#include "model/lstm_predictor.hpp"

namespace gnssguard {

void TrainOptions::validate() const {
  if (epochs < 1) throw ConfigError("", "train.epochs", fmt::format("must be >= 1, got {}", epochs));
  if (batch_size < 1)
    throw ConfigError("", "train.batch_size", fmt::format("must be >= 1, got {}", batch_size));
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate)) {
    throw ConfigError("", "train.learning_rate", fmt::format("must be > 0, got {}", learning_rate));
  }
  if (!(adam_beta1 >= 0.0 && adam_beta1 < 1.0) || !(adam_beta2 >= 0.0 && adam_beta2 < 1.0)) {
    throw ConfigError(
        "", "train.adam_beta",
        fmt::format("beta1 and beta2 must be in [0, 1), got {} and {}", adam_beta1, adam_beta2));
  }
  if (!(adam_epsilon > 0.0))
    throw ConfigError("", "train.adam_epsilon", fmt::format("must be > 0, got {}", adam_epsilon));
  if (patience < 0) throw ConfigError("", "train.patience", fmt::format("must be >= 0, got {}", patience));
  loss.validate();
}

namespace {

// The training shuffle's own stream of the run seed (core/random_numbers), apart from the initial
// weights' (lstm_model.cpp).
constexpr std::uint64_t kTrainingShuffleStream = 4002;

void check_matches(const SequenceSet& set, const std::string& name, const LstmConfig& config,
                   bool allow_empty) {
  set.validate(name);
  if (set.features != config.input_features || set.window != config.window) {
    throw DataError("", name,
                    fmt::format("expected window {} x {} features (model), got window {} x {} features",
                                config.window, config.input_features, set.window, set.features));
  }
  if (!allow_empty && set.size() == 0) throw DataError("", name, "expected at least one sample, got 0");
}

// Fisher-Yates with uniform_index, so the order is the same with every standard library.
void shuffle_indices(std::vector<Eigen::Index>& order, RandomStream& stream) {
  for (std::size_t k = order.size(); k > 1; --k) {
    std::swap(order[k - 1], order[uniform_index(stream.engine(), k)]);
  }
}

// Runs one epoch of mini-batches over `order`; returns the sample-weighted mean batch loss.
struct EpochWorkspace {
  LstmBatchEvaluator<float> evaluator;
  AdamState<float> adam;
  Eigen::MatrixXf batch;
  Eigen::VectorXf batch_targets, d_prediction, gradient;
};

double run_epoch(const Eigen::MatrixXf& samples, const Eigen::VectorXf& targets,
                 const std::vector<Eigen::Index>& order, const TrainOptions& options, const AdamOptions& adam,
                 Eigen::VectorXf& parameters, EpochWorkspace& work) {
  const auto count = static_cast<Eigen::Index>(order.size());
  double weighted_loss = 0.0;
  for (Eigen::Index begin = 0; begin < count; begin += options.batch_size) {
    const Eigen::Index width = std::min<Eigen::Index>(options.batch_size, count - begin);
    work.batch.resize(samples.rows(), width);
    work.batch_targets.resize(width);
    for (Eigen::Index b = 0; b < width; ++b) {
      work.batch.col(b) = samples.col(order[begin + b]);
      work.batch_targets[b] = targets[order[begin + b]];
    }
    const Eigen::VectorXf& predictions = work.evaluator.forward(parameters, work.batch);
    const float batch_loss =
        loss_value_and_gradient<float>(options.loss, predictions, work.batch_targets, work.d_prediction);
    work.evaluator.backward(parameters, work.batch, work.d_prediction, work.gradient);
    adam_step(adam, work.adam, work.gradient, parameters);
    weighted_loss += static_cast<double>(batch_loss) * static_cast<double>(width);
  }
  return weighted_loss / static_cast<double>(count);
}

}  // namespace

TrainResult train_lstm(const SequenceSet& train, const SequenceSet& validation, const LstmConfig& config,
                       const TrainOptions& options, const std::function<void(const EpochReport&)>& on_epoch) {
  const auto start = std::chrono::steady_clock::now();
  config.validate();
  options.validate();
  check_matches(train, "train", config, false);
  check_matches(validation, "validation", config, true);

  TrainResult result;
  result.model = initialise_lstm<float>(config, options.seed);
  const Eigen::MatrixXf train_columns =
      train.inputs.transpose();  // one sample per column: contiguous gathers
  const Eigen::MatrixXf validation_columns = validation.inputs.transpose();
  const AdamOptions adam{options.learning_rate, options.adam_beta1, options.adam_beta2, options.adam_epsilon};
  EpochWorkspace work{LstmBatchEvaluator<float>(config), {}, {}, {}, {}, {}};
  RandomStream shuffle_stream(options.seed, kTrainingShuffleStream);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(train.size()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});

  Eigen::VectorXf best_parameters = result.model.parameters;
  double best_loss = std::numeric_limits<double>::infinity();
  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    if (options.shuffle) shuffle_indices(order, shuffle_stream);
    const double train_loss =
        run_epoch(train_columns, train.targets, order, options, adam, result.model.parameters, work);
    double validation_loss = std::numeric_limits<double>::quiet_NaN();
    if (validation.size() > 0) {
      const Eigen::VectorXf predictions = predict_columns(result.model, validation_columns, false);
      validation_loss = static_cast<double>(loss_value<float>(options.loss, predictions, validation.targets));
    }
    if (!std::isfinite(train_loss) || (validation.size() > 0 && !std::isfinite(validation_loss))) {
      throw NumericError("", "train",
                         fmt::format("loss is not finite at epoch {}: training {}, validation {}", epoch,
                                     train_loss, validation_loss));
    }
    result.train_loss.push_back(train_loss);
    result.validation_loss.push_back(validation_loss);
    const double score = validation.size() > 0 ? validation_loss : train_loss;
    if (score < best_loss) {
      best_loss = score;
      result.best_epoch = epoch;
      best_parameters = result.model.parameters;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (on_epoch)
      on_epoch(EpochReport{epoch, options.epochs, train_loss, validation_loss, result.best_epoch, seconds});
    if (options.patience > 0 && epoch - result.best_epoch >= options.patience) {
      result.stopped_early = epoch < options.epochs;
      break;
    }
  }
  if (options.keep_best) result.model.parameters = best_parameters;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace gnssguard
