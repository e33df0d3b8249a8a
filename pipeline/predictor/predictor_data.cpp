// Scaling and windowing label samples for the LSTM.
#include "predictor/predictor_data.hpp"

namespace gnssguard {

Eigen::MatrixXf normalize_features(const Eigen::MatrixXd& raw, const Eigen::VectorXd& min,
                                   const Eigen::VectorXd& max) {
  Eigen::MatrixXf scaled(raw.rows(), raw.cols());
  for (Eigen::Index c = 0; c < raw.cols(); ++c) {
    const double range = max[c] - min[c];
    for (Eigen::Index r = 0; r < raw.rows(); ++r) {
      scaled(r, c) = range > 0.0 ? static_cast<float>((raw(r, c) - min[c]) / range) : 0.0f;
    }
  }
  return scaled;
}

SequenceSet make_split_sequences(const LabelSet& labels, SplitId split, int window,
                                 std::vector<Eigen::Index>* sample_rows) {
  std::vector<Eigen::Index> rows;
  for (Eigen::Index i = 0; i < labels.size(); ++i) {
    if (labels.split[static_cast<std::size_t>(i)] == split) rows.push_back(i);
  }
  // Windows take the preceding samples of the same segment, whatever their split: the model sees
  // the same history at run time.
  const Eigen::MatrixXf scaled =
      normalize_features(labels.features, labels.normalization_min, labels.normalization_max);
  const auto feature_count = static_cast<int>(labels.features.cols());
  std::vector<Eigen::Index> kept;
  for (Eigen::Index row : rows) {
    if (row - window + 1 < 0) continue;
    if (labels.segment[static_cast<std::size_t>(row - window + 1)] !=
        labels.segment[static_cast<std::size_t>(row)])
      continue;
    kept.push_back(row);
  }
  SequenceSet set;
  set.window = window;
  set.features = feature_count;
  set.inputs.resize(static_cast<Eigen::Index>(kept.size()),
                    static_cast<Eigen::Index>(window) * feature_count);
  set.targets.resize(static_cast<Eigen::Index>(kept.size()));
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const Eigen::Index row = kept[k];
    for (int step = 0; step < window; ++step) {
      set.inputs.row(static_cast<Eigen::Index>(k))
          .segment(static_cast<Eigen::Index>(step) * feature_count, feature_count) =
          scaled.row(row - window + 1 + step);
    }
    set.targets[static_cast<Eigen::Index>(k)] = static_cast<float>(labels.target_step_m[row]);
  }
  if (sample_rows) *sample_rows = kept;
  return set;
}

}  // namespace gnssguard
