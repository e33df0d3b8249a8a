// Forward pass and backpropagation through time of the stacked LSTM, one matrix product per gate
// block over the batch. Derivatives follow Graves (2012, "Supervised sequence labelling", ch. 4).
#include "model/lstm_network.hpp"

#include <fmt/format.h>
#include <omp.h>

#include "core/error.hpp"

namespace gnssguard {
namespace {

template <typename Scalar>
Eigen::Map<const RowMajorMatrixX<Scalar>> weights(const VectorX<Scalar>& parameters, Eigen::Index offset,
                                                  Eigen::Index rows, Eigen::Index cols) {
  return Eigen::Map<const RowMajorMatrixX<Scalar>>(parameters.data() + offset, rows, cols);
}

template <typename Scalar>
Eigen::Map<RowMajorMatrixX<Scalar>> weights(VectorX<Scalar>& parameters, Eigen::Index offset,
                                            Eigen::Index rows, Eigen::Index cols) {
  return Eigen::Map<RowMajorMatrixX<Scalar>>(parameters.data() + offset, rows, cols);
}

// Eigen splits large products across OpenMP threads by itself. At batch widths of tens of samples
// the fork/join costs far more than it saves (15x slower training on a loaded 2-core machine), so
// the evaluator's products run on the calling thread; callers parallelise over batches instead.
// omp_set_num_threads changes only the calling thread's setting, restored on scope exit.
class SerialProductsScope {
 public:
  SerialProductsScope() : saved_threads_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SerialProductsScope() { omp_set_num_threads(saved_threads_); }
  SerialProductsScope(const SerialProductsScope&) = delete;
  SerialProductsScope& operator=(const SerialProductsScope&) = delete;

 private:
  int saved_threads_;
};

}  // namespace

template <typename Scalar>
LstmBatchEvaluator<Scalar>::LstmBatchEvaluator(const LstmConfig& config)
    : layout_(lstm_layout(config)), window_(config.window), features_(config.input_features) {
  const std::size_t slots = layout_.layers.size() * static_cast<std::size_t>(window_);
  gates_.resize(slots);
  cell_.resize(slots);
  tanh_cell_.resize(slots);
  hidden_.resize(slots);
  d_hidden_.resize(slots);
  bias_sum_.resize(layout_.layers.size());
}

template <typename Scalar>
void LstmBatchEvaluator<Scalar>::resize(Eigen::Index batch_width) {
  if (batch_width == batch_width_) return;
  batch_width_ = batch_width;
  Eigen::Index widest = 0;
  for (std::size_t l = 0; l < layout_.layers.size(); ++l) {
    const Eigen::Index units = layout_.layers[l].hidden_units;
    widest = std::max(widest, units);
    for (int t = 0; t < window_; ++t) {
      at(gates_, l, t).resize(4 * units, batch_width);
      at(cell_, l, t).resize(units, batch_width);
      at(tanh_cell_, l, t).resize(units, batch_width);
      at(hidden_, l, t).resize(units, batch_width);
      at(d_hidden_, l, t).resize(units, batch_width);
    }
  }
  d_gates_.resize(4 * widest, batch_width);
  d_cell_.resize(widest, batch_width);
  d_h_.resize(widest, batch_width);
  d_h_next_.resize(widest, batch_width);
  d_cell_next_.resize(widest, batch_width);
  predictions_.resize(batch_width);
}

template <typename Scalar>
void LstmBatchEvaluator<Scalar>::forward_layer(const Vector& parameters, std::size_t l,
                                               const Eigen::Ref<const Matrix>& batch) {
  const LstmLayerLayout& layer = layout_.layers[l];
  const Eigen::Index units = layer.hidden_units;
  const auto w_ih = weights(parameters, layer.w_ih, 4 * units, layer.input_size);
  const auto w_hh = weights(parameters, layer.w_hh, 4 * units, units);
  bias_sum_[l] = gate_bias(parameters, layer);
  for (int t = 0; t < window_; ++t) {
    Matrix& z = at(gates_, l, t);
    if (l == 0) {
      z.noalias() = w_ih * batch.middleRows(static_cast<Eigen::Index>(t) * features_, features_);
    } else {
      z.noalias() = w_ih * at(hidden_, l - 1, t);
    }
    if (t > 0) z.noalias() += w_hh * at(hidden_, l, t - 1);  // h_0 = 0: nothing to add at t = 0
    z.colwise() += bias_sum_[l];
    z.topRows(2 * units) = z.topRows(2 * units).array().logistic();                  // i, f
    z.middleRows(2 * units, units) = z.middleRows(2 * units, units).array().tanh();  // g
    z.bottomRows(units) = z.bottomRows(units).array().logistic();                    // o
    Matrix& c = at(cell_, l, t);
    c = z.topRows(units).cwiseProduct(z.middleRows(2 * units, units));
    if (t > 0) c += z.middleRows(units, units).cwiseProduct(at(cell_, l, t - 1));
    at(tanh_cell_, l, t) = c.array().tanh();
    at(hidden_, l, t) = z.bottomRows(units).cwiseProduct(at(tanh_cell_, l, t));
  }
}

template <typename Scalar>
const typename LstmBatchEvaluator<Scalar>::Vector& LstmBatchEvaluator<Scalar>::forward(
    const Vector& parameters, const Eigen::Ref<const Matrix>& batch) {
  if (parameters.size() != layout_.parameter_count) {
    // read_model_file and train_lstm size the parameters by the layout: only a bug gets here.
    throw std::logic_error(fmt::format("LstmBatchEvaluator: expected {} parameters, got {}",
                                       layout_.parameter_count, parameters.size()));
  }
  if (batch.rows() != static_cast<Eigen::Index>(window_) * features_) {
    // Callers build the samples from the model's own window and features: only a bug gets here.
    throw std::logic_error(
        fmt::format("LstmBatchEvaluator: expected {} rows per sample (window {} x {} features), got {}",
                    window_ * features_, window_, features_, batch.rows()));
  }
  resize(batch.cols());
  const SerialProductsScope serial;
  for (std::size_t l = 0; l < layout_.layers.size(); ++l) forward_layer(parameters, l, batch);
  const Eigen::Index top = layout_.b_out - layout_.w_out;
  const Matrix& last = at(hidden_, layout_.layers.size() - 1, window_ - 1);
  predictions_.noalias() = last.transpose() * parameters.segment(layout_.w_out, top);
  predictions_.array() += parameters[layout_.b_out];
  return predictions_;
}

template <typename Scalar>
void LstmBatchEvaluator<Scalar>::backward_layer(const Vector& parameters, std::size_t l,
                                                const Eigen::Ref<const Matrix>& batch, Vector& gradient) {
  const LstmLayerLayout& layer = layout_.layers[l];
  const Eigen::Index units = layer.hidden_units;
  const bool top = l + 1 == layout_.layers.size();
  const auto w_ih = weights(parameters, layer.w_ih, 4 * units, layer.input_size);
  const auto w_hh = weights(parameters, layer.w_hh, 4 * units, units);
  auto dw_ih = weights(gradient, layer.w_ih, 4 * units, layer.input_size);
  auto dw_hh = weights(gradient, layer.w_hh, 4 * units, units);
  auto d_h = d_h_.topRows(units);
  auto d_h_next = d_h_next_.topRows(units);
  auto d_c = d_cell_.topRows(units);
  auto d_c_next = d_cell_next_.topRows(units);
  auto dz = d_gates_.topRows(4 * units);
  for (int t = window_ - 1; t >= 0; --t) {
    const bool last = t == window_ - 1;
    // dL/dh_t: from the layer above (or the head, only at the last step) plus from step t+1.
    if (!top || last) {
      d_h = at(d_hidden_, l, t);
      if (!last) d_h += d_h_next;
    } else {
      d_h = d_h_next;
    }
    const Matrix& z = at(gates_, l, t);
    const auto i = z.topRows(units).array();
    const auto f = z.middleRows(units, units).array();
    const auto g = z.middleRows(2 * units, units).array();
    const auto o = z.bottomRows(units).array();
    const auto tanh_c = at(tanh_cell_, l, t).array();
    d_c.array() = d_h.array() * o * (Scalar(1) - tanh_c.square());
    if (!last) d_c += d_c_next;
    dz.bottomRows(units).array() = d_h.array() * tanh_c * o * (Scalar(1) - o);
    dz.topRows(units).array() = d_c.array() * g * i * (Scalar(1) - i);
    dz.middleRows(2 * units, units).array() = d_c.array() * i * (Scalar(1) - g.square());
    if (t > 0) {
      dz.middleRows(units, units).array() = d_c.array() * at(cell_, l, t - 1).array() * f * (Scalar(1) - f);
      d_c_next.array() = d_c.array() * f;
    } else {
      dz.middleRows(units, units).setZero();  // c_0 = 0
    }
    if (l == 0) {
      dw_ih.noalias() +=
          dz * batch.middleRows(static_cast<Eigen::Index>(t) * features_, features_).transpose();
    } else {
      dw_ih.noalias() += dz * at(hidden_, l - 1, t).transpose();
      at(d_hidden_, l - 1, t).noalias() = w_ih.transpose() * dz;
    }
    if (t > 0) {
      dw_hh.noalias() += dz * at(hidden_, l, t - 1).transpose();
      d_h_next.noalias() = w_hh.transpose() * dz;
    }
    gradient.segment(layer.b_ih, 4 * units) += dz.rowwise().sum();
  }
  if (layer.has_recurrent_bias())
    gradient.segment(layer.b_hh, 4 * units) = gradient.segment(layer.b_ih, 4 * units);  // same sum
}

template <typename Scalar>
void LstmBatchEvaluator<Scalar>::backward(const Vector& parameters, const Eigen::Ref<const Matrix>& batch,
                                          const Vector& d_prediction, Vector& gradient) {
  if (d_prediction.size() != batch_width_) {
    throw std::logic_error(
        fmt::format("LstmBatchEvaluator::backward: expected {} values (the last batch), got {}", batch_width_,
                    d_prediction.size()));
  }
  gradient.setZero(layout_.parameter_count);
  const SerialProductsScope serial;
  const std::size_t top_layer = layout_.layers.size() - 1;
  const Eigen::Index top = layout_.b_out - layout_.w_out;
  const auto w_out = parameters.segment(layout_.w_out, top);
  gradient.segment(layout_.w_out, top).noalias() = at(hidden_, top_layer, window_ - 1) * d_prediction;
  gradient[layout_.b_out] = d_prediction.sum();
  at(d_hidden_, top_layer, window_ - 1).noalias() = w_out * d_prediction.transpose();
  for (std::size_t l = layout_.layers.size(); l-- > 0;) backward_layer(parameters, l, batch, gradient);
}

template <typename Scalar>
Scalar lstm_loss_and_gradient(const BasicLstmModel<Scalar>& model, const MatrixX<Scalar>& samples_by_column,
                              const VectorX<Scalar>& targets, const Loss& loss, VectorX<Scalar>& gradient) {
  LstmBatchEvaluator<Scalar> evaluator(model.config);
  const VectorX<Scalar>& predictions = evaluator.forward(model.parameters, samples_by_column);
  VectorX<Scalar> d_prediction;
  const Scalar value = loss_value_and_gradient<Scalar>(loss, predictions, targets, d_prediction);
  evaluator.backward(model.parameters, samples_by_column, d_prediction, gradient);
  return value;
}

template class LstmBatchEvaluator<float>;
template class LstmBatchEvaluator<double>;
template float lstm_loss_and_gradient<float>(const LstmModel&, const Eigen::MatrixXf&, const Eigen::VectorXf&,
                                             const Loss&, Eigen::VectorXf&);
template double lstm_loss_and_gradient<double>(const LstmModelDouble&, const Eigen::MatrixXd&,
                                               const Eigen::VectorXd&, const Loss&, Eigen::VectorXd&);

}  // namespace gnssguard
