// Building and checking windowed LSTM samples.
#include "model/sequence_set.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"

namespace gnssguard {

template <typename Scalar>
void BasicSequenceSet<Scalar>::validate(const std::string& name) const {
  if (window < 1 || features < 1) {
    throw DataError("", name,
                    fmt::format("window and features must be >= 1, got {} and {}", window, features));
  }
  if (inputs.cols() != static_cast<Eigen::Index>(window) * features) {
    throw DataError("", name + ".inputs",
                    fmt::format("expected {} columns (window {} x {} features), got {}", window * features,
                                window, features, inputs.cols()));
  }
  if (targets.size() != inputs.rows()) {
    throw DataError(
        "", name + ".targets",
        fmt::format("expected {} values (one per input row), got {}", inputs.rows(), targets.size()));
  }
  for (Eigen::Index r = 0; r < inputs.rows(); ++r) {
    if (!inputs.row(r).allFinite())
      throw DataError("", name + ".inputs", fmt::format("row {} is not finite", r));
    if (!std::isfinite(targets[r]))
      throw DataError("", name + ".targets", fmt::format("value {} is not finite", r));
  }
}

template struct BasicSequenceSet<float>;
template struct BasicSequenceSet<double>;

SequenceSet make_sequence_set(const Eigen::MatrixXf& features, const Eigen::VectorXf& targets, int window,
                              const std::vector<int>& group, std::vector<Eigen::Index>* kept_rows) {
  if (window < 1) throw ConfigError("", "model.window", fmt::format("must be >= 1, got {}", window));
  if (targets.size() != features.rows()) {
    throw DataError("", "targets",
                    fmt::format("expected {} values, got {}", features.rows(), targets.size()));
  }
  if (!group.empty() && static_cast<Eigen::Index>(group.size()) != features.rows()) {
    throw DataError("", "group", fmt::format("expected {} values, got {}", features.rows(), group.size()));
  }
  std::vector<Eigen::Index> rows;
  Eigen::Index run = 0;  // consecutive rows in the current group ending at r
  for (Eigen::Index r = 0; r < features.rows(); ++r) {
    run = (r > 0 && (group.empty() || group[r] == group[r - 1])) ? run + 1 : 1;
    if (run >= window) rows.push_back(r);
  }
  SequenceSet set;
  set.window = window;
  set.features = static_cast<int>(features.cols());
  set.inputs.resize(static_cast<Eigen::Index>(rows.size()), window * features.cols());
  set.targets.resize(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto sample = static_cast<Eigen::Index>(k);
    for (int t = 0; t < window; ++t) {
      set.inputs.row(sample).segment(t * features.cols(), features.cols()) =
          features.row(rows[k] - window + 1 + t);
    }
    set.targets[sample] = targets[rows[k]];
  }
  if (kept_rows != nullptr) *kept_rows = rows;
  return set;
}

}  // namespace gnssguard
