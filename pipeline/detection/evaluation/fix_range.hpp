// A stretch of one segment's fixes: where a split's residuals lie.
#pragma once

#include <Eigen/Core>

namespace gnssguard {

/// Fixes [begin, end) of one split in one segment; empty when the split has none there.
struct FixRange {
  Eigen::Index begin = -1;
  Eigen::Index end = -1;  ///< one past the last
  bool empty() const { return begin < 0 || end <= begin; }
};

}  // namespace gnssguard
