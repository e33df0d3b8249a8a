// One vector from several, end to end: scores of many drives or splits pooled for one threshold.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace gnssguard {

inline Eigen::VectorXd concatenate(const std::vector<Eigen::VectorXd>& parts) {
  Eigen::Index total = 0;
  for (const auto& part : parts) total += part.size();
  Eigen::VectorXd all(total);
  Eigen::Index at = 0;
  for (const auto& part : parts) {
    all.segment(at, part.size()) = part;
    at += part.size();
  }
  return all;
}

}  // namespace gnssguard
