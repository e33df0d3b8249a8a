// The LSTM predictor's configuration, its flat parameter vector with a documented layout, and
// the Keras and PyTorch weight initialisations (Dasgupta et al. 2021, section "LSTM model":
// one LSTM layer of 50 units and a dense output of 1; Hochreiter & Schmidhuber 1997 cell).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace gnssguard {

template <typename Scalar>
using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <typename Scalar>
using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
template <typename Scalar>
using RowMajorMatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// How initialise_lstm draws the first weights.
enum class Initialization {
  /// Keras 2 defaults (the paper's library): Glorot-uniform input kernel, orthogonal recurrent
  /// kernel, zero biases except the forget gate's bias of 1 (unit_forget_bias), Glorot-uniform
  /// dense kernel and zero dense bias.
  kKeras,
  /// PyTorch defaults: every LSTM weight and both bias vectors U(-1/sqrt(H), 1/sqrt(H)); dense
  /// weight and bias U(-1/sqrt(in), 1/sqrt(in)).
  kPyTorch,
};

/// Architecture of the stacked LSTM + dense(1) head.
struct LstmConfig {
  int input_features = 3;                ///< features per time step (paper: speed, steering, accel)
  std::vector<int> hidden_units = {50};  ///< units per stacked layer, bottom first (paper: {50})
  int window = 1;                        ///< time steps per sample (paper: 1)
  Initialization init = Initialization::kKeras;

  /// Throws ConfigError naming the key ("model.window", ...) when a value is out of range.
  void validate() const;
};

/// Offsets of one layer's blocks in the flat parameter vector. Gate order is PyTorch's
/// [i, f, g, o] (input, forget, cell candidate, output) and each weight matrix is stored
/// row-major, as `torch.nn.LSTM.state_dict()` tensors flattened:
///   w_ih (4H x in), w_hh (4H x H), b_ih (4H), then for init = pytorch b_hh (4H).
/// init = keras has Keras's one bias per gate (b_ih only, no b_hh): two copies of one bias get
/// identical gradients, so Adam would move their sum twice as far per step as Keras moves its bias.
/// Keras stores kernel (in x 4H) = w_ih^T, recurrent_kernel (H x 4H) = w_hh^T and bias (4H) = b_ih
/// with the same gate order [i, f, c, o]; a PyTorch model imports with b_ih + b_hh as that bias.
struct LstmLayerLayout {
  int input_size = 0;
  int hidden_units = 0;
  Eigen::Index w_ih = 0;
  Eigen::Index w_hh = 0;
  Eigen::Index b_ih = 0;
  Eigen::Index b_hh = -1;  ///< -1: none (the Keras layout)
  bool has_recurrent_bias() const { return b_hh >= 0; }
};

/// The whole flat parameter vector: every layer bottom first, then the dense head
/// w_out (1 x H_top, = torch Linear.weight, = Keras dense kernel^T) and b_out (1).
struct LstmLayout {
  std::vector<LstmLayerLayout> layers;
  Eigen::Index w_out = 0;
  Eigen::Index b_out = 0;
  Eigen::Index parameter_count = 0;
};

/// Computes the layout of `config` (validated first): one bias per gate for init = keras, two
/// (b_ih, b_hh) for init = pytorch.
LstmLayout lstm_layout(const LstmConfig& config);

/// The bias each gate sees (b_ih, plus b_hh where the layout has it), 4H values.
template <typename Scalar>
VectorX<Scalar> gate_bias(const VectorX<Scalar>& parameters, const LstmLayerLayout& layer) {
  const Eigen::Index gates = 4 * static_cast<Eigen::Index>(layer.hidden_units);
  VectorX<Scalar> bias = parameters.segment(layer.b_ih, gates);
  if (layer.has_recurrent_bias()) bias += parameters.segment(layer.b_hh, gates);
  return bias;
}

/// A trained or initialised network: its architecture and flat parameters (see LstmLayout).
template <typename Scalar>
struct BasicLstmModel {
  LstmConfig config;
  VectorX<Scalar> parameters;
};
using LstmModel = BasicLstmModel<float>;
using LstmModelDouble = BasicLstmModel<double>;

/// Draws initial parameters for `config` from the initialisation stream of `seed` (a RandomStream of
/// core/random_numbers). The same seed always gives the same values; float models are drawn in
/// double and rounded.
template <typename Scalar>
BasicLstmModel<Scalar> initialise_lstm(const LstmConfig& config, std::uint64_t seed);

/// Converts a model between float and double.
template <typename To, typename From>
BasicLstmModel<To> cast_model(const BasicLstmModel<From>& model) {
  return BasicLstmModel<To>{model.config, model.parameters.template cast<To>()};
}

}  // namespace gnssguard
