// Inference with a trained LSTM: batch prediction (const, thread-safe, OpenMP over fixed chunks)
// and a single-sample predictor with preallocated buffers for per-fix latency.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "model/lstm_model.hpp"

namespace gnssguard {

/// Predictions for the rows of `inputs` (N x window*features, as SequenceSet::inputs). Samples
/// are processed in fixed chunks (parallel with OpenMP when not already inside a parallel
/// region), so the result does not depend on the thread count. Safe to call concurrently.
template <typename Scalar>
VectorX<Scalar> predict(const BasicLstmModel<Scalar>& model, const MatrixX<Scalar>& inputs);

/// Same, with one sample per column ((window*features) x N), the layout the trainer keeps.
/// `parallel` false keeps every chunk on the calling thread (the trainer scores validation this
/// way: a few milliseconds of work does not repay waking a second thread on a busy machine).
template <typename Scalar>
VectorX<Scalar> predict_columns(const BasicLstmModel<Scalar>& model, const MatrixX<Scalar>& samples_by_column,
                                bool parallel = true);

/// One prediction at a time without heap allocation after construction. Not thread-safe (it owns
/// its workspace): give each thread its own.
class LstmStepPredictor {
 public:
  explicit LstmStepPredictor(LstmModel model);

  /// `window_features` holds window*features values, time step 0 (oldest) first. Throws
  /// DataError on a wrong length.
  float predict(std::span<const float> window_features);

  const LstmModel& model() const { return model_; }

 private:
  LstmModel model_;
  LstmLayout layout_;
  std::vector<Eigen::VectorXf> bias_sum_;  // per layer gate_bias (b_ih, + b_hh where present)
  std::vector<Eigen::VectorXf> gates_;     // per layer, 4H
  std::vector<Eigen::VectorXf> cell_;      // per layer, H
  std::vector<Eigen::VectorXf> hidden_;    // per layer, H
};

}  // namespace gnssguard
