// Batch forward pass and backpropagation through time of the stacked LSTM + dense(1) head, on the
// flat parameter vector of lstm_model.hpp. Batches are matrices with one sample per column, so
// every gate computation is one matrix product over the batch.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "model/loss.hpp"
#include "model/lstm_model.hpp"

namespace gnssguard {

/// Holds the activations of one batch for backpropagation; reuse it across batches so the inner
/// training loop does not allocate (buffers are resized only when the batch width changes).
/// Not thread-safe: use one per thread.
///
/// Cell (Hochreiter & Schmidhuber 1997, with forget gate as in Keras and PyTorch):
///   z = w_ih x_t + w_hh h_{t-1} + b_ih (+ b_hh, PyTorch layout),  [i, f, g, o] = [sig, sig, tanh, sig](z)
///   c_t = f * c_{t-1} + i * g,  h_t = o * tanh(c_t),  h_0 = c_0 = 0,
///   prediction = w_out h_T (top layer) + b_out.
template <typename Scalar>
class LstmBatchEvaluator {
 public:
  using Matrix = MatrixX<Scalar>;
  using Vector = VectorX<Scalar>;

  explicit LstmBatchEvaluator(const LstmConfig& config);

  /// Forward pass. `batch` is (window*features) x B; rows [t*F, (t+1)*F) of a column hold time
  /// step t, oldest first. Returns the B predictions (valid until the next call).
  const Vector& forward(const Vector& parameters, const Eigen::Ref<const Matrix>& batch);

  /// Gradient of sum_b d_prediction[b] * prediction[b] with respect to every parameter, for the
  /// last forward(), which must have seen the same `parameters` and `batch`. Written (not
  /// accumulated) into `gradient`, resized to fit.
  void backward(const Vector& parameters, const Eigen::Ref<const Matrix>& batch, const Vector& d_prediction,
                Vector& gradient);

  const LstmLayout& layout() const { return layout_; }

 private:
  void resize(Eigen::Index batch_width);
  void forward_layer(const Vector& parameters, std::size_t layer, const Eigen::Ref<const Matrix>& batch);
  void backward_layer(const Vector& parameters, std::size_t layer, const Eigen::Ref<const Matrix>& batch,
                      Vector& gradient);
  Matrix& at(std::vector<Matrix>& buffers, std::size_t layer, int step) {
    return buffers[layer * static_cast<std::size_t>(window_) + static_cast<std::size_t>(step)];
  }

  LstmLayout layout_;
  int window_ = 1;
  int features_ = 0;
  Eigen::Index batch_width_ = -1;
  std::vector<Matrix> gates_;      // per (layer, step): activated [i, f, g, o], 4H x B
  std::vector<Matrix> cell_;       // per (layer, step): c_t, H x B
  std::vector<Matrix> tanh_cell_;  // per (layer, step): tanh(c_t), H x B
  std::vector<Matrix> hidden_;     // per (layer, step): h_t, H x B
  std::vector<Matrix> d_hidden_;   // per (layer, step): dLoss/dh_t arriving from above, H x B
  std::vector<Vector> bias_sum_;   // per layer: gate_bias (b_ih, + b_hh where present)
  Matrix d_gates_, d_cell_, d_h_, d_h_next_, d_cell_next_;
  Vector predictions_;
};

/// Mean loss of `model` on the samples (columns of `samples_by_column`) and its gradient with
/// respect to every parameter: the building block of training and of the gradient check.
template <typename Scalar>
Scalar lstm_loss_and_gradient(const BasicLstmModel<Scalar>& model, const MatrixX<Scalar>& samples_by_column,
                              const VectorX<Scalar>& targets, const Loss& loss, VectorX<Scalar>& gradient);

}  // namespace gnssguard
