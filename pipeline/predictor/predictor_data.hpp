// From label.h5 samples to LSTM inputs: min-max scaling with the training split's range (the
// paper normalises every feature to [0, 1]) and windows that never cross a segment.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "label/label.hpp"
#include "model/sequence_set.hpp"

namespace gnssguard {

/// Features scaled to [0, 1] on the training range; a feature constant in training maps to 0.
Eigen::MatrixXf normalize_features(const Eigen::MatrixXd& raw, const Eigen::VectorXd& min,
                                   const Eigen::VectorXd& max);

/// The samples of `split` as LSTM sequences of `window` consecutive samples of one segment.
/// `sample_rows` receives, for each sequence, the label.h5 row it predicts.
SequenceSet make_split_sequences(const LabelSet& labels, SplitId split, int window,
                                 std::vector<Eigen::Index>* sample_rows = nullptr);

}  // namespace gnssguard
