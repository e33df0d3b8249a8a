// Batch and single-sample LSTM inference on the flat parameters of lstm_model.hpp.
#include "model/lstm_predictor.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/parallel_for.hpp"
#include "model/lstm_network.hpp"

namespace gnssguard {
namespace {

// Fixed chunk width: results never depend on how many threads share the chunks.
constexpr Eigen::Index kPredictChunk = 256;

}  // namespace

template <typename Scalar>
VectorX<Scalar> predict_columns(const BasicLstmModel<Scalar>& model, const MatrixX<Scalar>& samples_by_column,
                                bool parallel) {
  const Eigen::Index count = samples_by_column.cols();
  VectorX<Scalar> predictions(count);
  const Eigen::Index chunks = (count + kPredictChunk - 1) / kPredictChunk;
  // Construct once to validate the configuration before any thread starts.
  LstmBatchEvaluator<Scalar> first(model.config);
  if (chunks <= 1 || !parallel) {
    for (Eigen::Index chunk = 0; chunk < chunks; ++chunk) {
      const Eigen::Index begin = chunk * kPredictChunk;
      const Eigen::Index width = std::min(kPredictChunk, count - begin);
      predictions.segment(begin, width) =
          first.forward(model.parameters, samples_by_column.middleCols(begin, width));
    }
    return predictions;
  }
  // One evaluator (its workspace) per thread; each chunk is written by exactly one thread.
  parallel_for_with_state(
      static_cast<std::size_t>(chunks), [&] { return LstmBatchEvaluator<Scalar>(model.config); },
      [&](LstmBatchEvaluator<Scalar>& evaluator, std::size_t chunk) {
        const Eigen::Index begin = static_cast<Eigen::Index>(chunk) * kPredictChunk;
        const Eigen::Index width = std::min(kPredictChunk, count - begin);
        predictions.segment(begin, width) =
            evaluator.forward(model.parameters, samples_by_column.middleCols(begin, width));
      });
  return predictions;
}

template <typename Scalar>
VectorX<Scalar> predict(const BasicLstmModel<Scalar>& model, const MatrixX<Scalar>& inputs) {
  const MatrixX<Scalar> samples_by_column = inputs.transpose();
  return predict_columns(model, samples_by_column);
}

template VectorX<float> predict<float>(const LstmModel&, const Eigen::MatrixXf&);
template VectorX<double> predict<double>(const LstmModelDouble&, const Eigen::MatrixXd&);
template VectorX<float> predict_columns<float>(const LstmModel&, const Eigen::MatrixXf&, bool);
template VectorX<double> predict_columns<double>(const LstmModelDouble&, const Eigen::MatrixXd&, bool);

LstmStepPredictor::LstmStepPredictor(LstmModel model)
    : model_(std::move(model)), layout_(lstm_layout(model_.config)) {
  if (model_.parameters.size() != layout_.parameter_count) {
    // read_model_file sizes the parameters by the layout: only a bug gets here.
    throw std::logic_error(fmt::format("LstmStepPredictor: expected {} parameters, got {}",
                                       layout_.parameter_count, model_.parameters.size()));
  }
  for (const LstmLayerLayout& layer : layout_.layers) {
    const Eigen::Index gates = 4 * static_cast<Eigen::Index>(layer.hidden_units);
    bias_sum_.emplace_back(gate_bias(model_.parameters, layer));
    gates_.emplace_back(gates);
    cell_.emplace_back(layer.hidden_units);
    hidden_.emplace_back(layer.hidden_units);
  }
}

float LstmStepPredictor::predict(std::span<const float> window_features) {
  const Eigen::Index features = model_.config.input_features;
  const Eigen::Index window = model_.config.window;
  if (window_features.size() != static_cast<std::size_t>(window * features)) {
    throw std::logic_error(
        fmt::format("LstmStepPredictor::predict: expected {} values (window {} x {} features), got {}",
                    window * features, window, features, window_features.size()));
  }
  const float* parameters = model_.parameters.data();
  for (Eigen::Index t = 0; t < window; ++t) {
    for (std::size_t l = 0; l < layout_.layers.size(); ++l) {
      const LstmLayerLayout& layer = layout_.layers[l];
      const Eigen::Index units = layer.hidden_units;
      const Eigen::Map<const RowMajorMatrixX<float>> w_ih(parameters + layer.w_ih, 4 * units,
                                                          layer.input_size);
      const Eigen::Map<const RowMajorMatrixX<float>> w_hh(parameters + layer.w_hh, 4 * units, units);
      Eigen::VectorXf& z = gates_[l];
      if (l == 0) {
        z.noalias() =
            w_ih * Eigen::Map<const Eigen::VectorXf>(window_features.data() + t * features, features);
      } else {
        z.noalias() = w_ih * hidden_[l - 1];
      }
      if (t > 0) z.noalias() += w_hh * hidden_[l];
      z += bias_sum_[l];
      z.head(2 * units) = z.head(2 * units).array().logistic();
      z.segment(2 * units, units) = z.segment(2 * units, units).array().tanh();
      z.tail(units) = z.tail(units).array().logistic();
      if (t > 0) {
        cell_[l] = z.segment(units, units).cwiseProduct(cell_[l]) +
                   z.head(units).cwiseProduct(z.segment(2 * units, units));
      } else {
        cell_[l] = z.head(units).cwiseProduct(z.segment(2 * units, units));
      }
      hidden_[l] = z.tail(units).cwiseProduct(cell_[l].array().tanh().matrix());
    }
  }
  const Eigen::Index top = layout_.b_out - layout_.w_out;
  return hidden_.back().dot(model_.parameters.segment(layout_.w_out, top)) + parameters[layout_.b_out];
}

}  // namespace gnssguard
