// Mini-batch training of the LSTM predictor with Adam, as the paper trains it in Keras
// (Dasgupta et al. 2021: Adam, learning rate 0.01, batch 50, 100 epochs, MAE loss).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "model/adam.hpp"
#include "model/loss.hpp"
#include "model/lstm_model.hpp"
#include "model/sequence_set.hpp"

namespace gnssguard {

struct TrainOptions {
  int epochs = 100;             ///< paper: 100
  int batch_size = 50;          ///< paper: 50; the last batch of an epoch may be smaller (as Keras)
  double learning_rate = 0.01;  ///< Adam step size; paper: 0.01
  double adam_beta1 = 0.9;
  double adam_beta2 = 0.999;
  double adam_epsilon = 1e-7;  ///< Keras default (PyTorch: 1e-8)
  Loss loss;                   ///< paper: MAE
  std::uint64_t seed = 0;      ///< initial weights (seed) and per-epoch shuffles (a derived stream)
  bool shuffle = true;         ///< reshuffle the training samples every epoch (Keras default)
  int patience = 0;            ///< stop after this many epochs without a better validation loss; 0 never
  bool keep_best = true;       ///< return the weights of the best validation epoch, not the last

  void validate() const;  ///< ConfigError naming "train.<key>"
};

/// What on_epoch sees after every epoch.
struct EpochReport {
  int epoch = 0;  ///< 1-based
  int epochs = 0;
  double train_loss = 0.0;       ///< sample-weighted mean of the epoch's batch losses (Keras)
  double validation_loss = 0.0;  ///< loss on the whole validation set after the epoch; NaN if empty
  int best_epoch = 0;
  double seconds = 0.0;  ///< since training started
};

struct TrainResult {
  LstmModel model;                      ///< best (keep_best) or last weights
  std::vector<double> train_loss;       ///< per epoch
  std::vector<double> validation_loss;  ///< per epoch (NaN when there is no validation set)
  int best_epoch = 0;                   ///< 1-based epoch of the lowest validation (else training) loss
  bool stopped_early = false;
  double seconds = 0.0;  ///< wall time of the whole training
};

/// Trains a new LSTM of `config` on `train`, scoring `validation` after each epoch. The result
/// depends only on the data, config and options (bit-identical for a seed at any OpenMP thread
/// count). Throws ConfigError on bad options, DataError on inconsistent data and NumericError
/// when the loss becomes NaN or infinite.
TrainResult train_lstm(const SequenceSet& train, const SequenceSet& validation, const LstmConfig& config,
                       const TrainOptions& options,
                       const std::function<void(const EpochReport&)>& on_epoch = {});

}  // namespace gnssguard
