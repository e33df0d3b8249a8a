// Samples for the LSTM: each row holds `window` consecutive feature vectors, oldest first, and
// the step distance to predict after the newest one (Dasgupta et al. 2021 use window 1).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "model/lstm_model.hpp"

namespace gnssguard {

template <typename Scalar>
struct BasicSequenceSet {
  /// N x (window * features); columns [t*F, (t+1)*F) of a row are time step t, oldest first.
  MatrixX<Scalar> inputs;
  VectorX<Scalar> targets;  ///< N step distances, m
  int window = 1;
  int features = 0;

  Eigen::Index size() const { return inputs.rows(); }
  /// Throws DataError("<name>.inputs" / "<name>.targets") when shapes disagree or a value is not finite.
  void validate(const std::string& name) const;
};
using SequenceSet = BasicSequenceSet<float>;

/// Windows of `window` consecutive rows of `features` (N x F): sample i ends at row i and takes
/// target[i]. Rows whose window would start before row 0 or cross a change of `group` (for
/// example a segment id; empty means one group) are skipped, so no window spans two drives.
/// `kept_rows`, when given, receives the row index each sample ends at.
SequenceSet make_sequence_set(const Eigen::MatrixXf& features, const Eigen::VectorXf& targets, int window,
                              const std::vector<int>& group = {},
                              std::vector<Eigen::Index>* kept_rows = nullptr);

}  // namespace gnssguard
