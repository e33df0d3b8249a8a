// Min/max decimation of a series for drawing.
#include "report/decimate.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gnssguard::report {

Eigen::VectorX<Eigen::Index> min_max_rows(const Eigen::VectorXd& y, Eigen::Index max_points) {
  const Eigen::Index n = y.size();
  const Eigen::Index buckets = std::max<Eigen::Index>(max_points / 2, 1);
  if (n <= max_points || n <= buckets) return Eigen::VectorX<Eigen::Index>::LinSpaced(n, 0, n - 1);
  std::vector<Eigen::Index> kept;
  kept.reserve(static_cast<std::size_t>(2 * buckets));
  for (Eigen::Index bucket = 0; bucket < buckets; ++bucket) {
    const Eigen::Index first = bucket * n / buckets;
    const Eigen::Index end = (bucket + 1) * n / buckets;
    Eigen::Index lowest = -1;
    Eigen::Index highest = -1;
    for (Eigen::Index i = first; i < end; ++i) {
      if (!std::isfinite(y(i))) continue;
      if (lowest < 0 || y(i) < y(lowest)) lowest = i;
      if (highest < 0 || y(i) > y(highest)) highest = i;
    }
    if (lowest < 0) {
      kept.push_back(first);  // all NaN: one NaN row keeps the gap in the line
    } else if (lowest == highest) {
      kept.push_back(lowest);
    } else {
      kept.push_back(std::min(lowest, highest));
      kept.push_back(std::max(lowest, highest));
    }
  }
  Eigen::VectorX<Eigen::Index> rows(static_cast<Eigen::Index>(kept.size()));
  for (std::size_t k = 0; k < kept.size(); ++k) rows(static_cast<Eigen::Index>(k)) = kept[k];
  return rows;
}

}  // namespace gnssguard::report
