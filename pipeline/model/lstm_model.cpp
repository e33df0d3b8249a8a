// Parameter layout and initialisations of the LSTM predictor (Keras 2 and PyTorch defaults).
#include "model/lstm_model.hpp"

#include <fmt/format.h>

#include <Eigen/QR>
#include <cmath>

#include "core/error.hpp"
#include "core/random_numbers.hpp"

namespace gnssguard {

void LstmConfig::validate() const {
  if (input_features < 1) {
    throw ConfigError("", "model.input_features", fmt::format("must be >= 1, got {}", input_features));
  }
  if (hidden_units.empty()) throw ConfigError("", "model.hidden_units", "must list at least one layer");
  for (std::size_t l = 0; l < hidden_units.size(); ++l) {
    if (hidden_units[l] < 1) {
      throw ConfigError("", "model.hidden_units",
                        fmt::format("layer {} must have >= 1 unit, got {}", l, hidden_units[l]));
    }
  }
  if (window < 1) throw ConfigError("", "model.window", fmt::format("must be >= 1, got {}", window));
}

LstmLayout lstm_layout(const LstmConfig& config) {
  config.validate();
  LstmLayout layout;
  Eigen::Index offset = 0;
  int input_size = config.input_features;
  for (int units : config.hidden_units) {
    LstmLayerLayout layer;
    layer.input_size = input_size;
    layer.hidden_units = units;
    const Eigen::Index gates = 4 * static_cast<Eigen::Index>(units);
    layer.w_ih = offset;
    layer.w_hh = layer.w_ih + gates * input_size;
    layer.b_ih = layer.w_hh + gates * units;
    offset = layer.b_ih + gates;
    if (config.init == Initialization::kPyTorch) {
      layer.b_hh = offset;
      offset += gates;
    }
    layout.layers.push_back(layer);
    input_size = units;
  }
  layout.w_out = offset;
  layout.b_out = offset + input_size;
  layout.parameter_count = layout.b_out + 1;
  return layout;
}

namespace {

// The initial weights' own stream of the run seed (core/random_numbers), apart from the training
// shuffle's (trainer.cpp) and the synthetic models'.
constexpr std::uint64_t kLstmInitialisationStream = 4001;

void fill_uniform(Eigen::VectorXd& parameters, Eigen::Index offset, Eigen::Index count, double limit,
                  RandomStream& stream) {
  for (Eigen::Index k = 0; k < count; ++k) parameters[offset + k] = stream.uniform(-limit, limit);
}

// Keras Orthogonal for the recurrent kernel (H x 4H): QR of a (4H x H) standard normal matrix,
// columns sign-fixed by diag(R) (Saxe et al. 2014). Its transpose is the kernel, so the matrix
// itself is w_hh (4H x H) with orthonormal columns.
void fill_orthogonal(Eigen::VectorXd& parameters, Eigen::Index offset, int hidden_units,
                     RandomStream& stream) {
  const Eigen::Index rows = 4 * static_cast<Eigen::Index>(hidden_units);
  Eigen::MatrixXd normal(rows, hidden_units);
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (Eigen::Index c = 0; c < hidden_units; ++c) normal(r, c) = stream.normal();
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(normal);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(rows, hidden_units);
  const Eigen::MatrixXd r = qr.matrixQR().topRows(hidden_units).triangularView<Eigen::Upper>();
  for (Eigen::Index c = 0; c < hidden_units; ++c) {
    if (r(c, c) < 0.0) q.col(c) = -q.col(c);
  }
  Eigen::Map<RowMajorMatrixX<double>>(parameters.data() + offset, rows, hidden_units) = q;
}

void initialise_keras(const LstmLayout& layout, Eigen::VectorXd& parameters, RandomStream& stream) {
  for (const LstmLayerLayout& layer : layout.layers) {
    const Eigen::Index gates = 4 * static_cast<Eigen::Index>(layer.hidden_units);
    const double glorot = std::sqrt(6.0 / static_cast<double>(layer.input_size + gates));
    fill_uniform(parameters, layer.w_ih, gates * layer.input_size, glorot, stream);
    fill_orthogonal(parameters, layer.w_hh, layer.hidden_units, stream);
    // unit_forget_bias: the forget block [H, 2H) of the bias starts at 1, everything else at 0.
    parameters.segment(layer.b_ih + layer.hidden_units, layer.hidden_units).setOnes();
  }
  const Eigen::Index top = layout.b_out - layout.w_out;
  const double glorot = std::sqrt(6.0 / static_cast<double>(top + 1));
  fill_uniform(parameters, layout.w_out, top, glorot, stream);
}

void initialise_pytorch(const LstmLayout& layout, Eigen::VectorXd& parameters, RandomStream& stream) {
  for (const LstmLayerLayout& layer : layout.layers) {
    const double limit = 1.0 / std::sqrt(static_cast<double>(layer.hidden_units));
    const Eigen::Index end =
        layer.b_hh + 4 * static_cast<Eigen::Index>(layer.hidden_units);  // w_ih .. b_hh, contiguous
    fill_uniform(parameters, layer.w_ih, end - layer.w_ih, limit, stream);
  }
  const Eigen::Index top = layout.b_out - layout.w_out;
  const double limit = 1.0 / std::sqrt(static_cast<double>(top));
  fill_uniform(parameters, layout.w_out, top + 1, limit, stream);
}

}  // namespace

template <typename Scalar>
BasicLstmModel<Scalar> initialise_lstm(const LstmConfig& config, std::uint64_t seed) {
  const LstmLayout layout = lstm_layout(config);
  Eigen::VectorXd parameters = Eigen::VectorXd::Zero(layout.parameter_count);
  RandomStream stream(seed, kLstmInitialisationStream);
  if (config.init == Initialization::kKeras) {
    initialise_keras(layout, parameters, stream);
  } else {
    initialise_pytorch(layout, parameters, stream);
  }
  return BasicLstmModel<Scalar>{config, parameters.cast<Scalar>()};
}

template BasicLstmModel<float> initialise_lstm<float>(const LstmConfig&, std::uint64_t);
template BasicLstmModel<double> initialise_lstm<double>(const LstmConfig&, std::uint64_t);

}  // namespace gnssguard
