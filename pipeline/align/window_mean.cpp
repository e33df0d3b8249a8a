// Window means of a linearly interpolated stream, from its running trapezoid integral.
#include "align/window_mean.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace gnssguard {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The sample interval [t[i], t[i+1]] holding q (t[0] <= q <= t.back(); the last one for q = t.back()).
Eigen::Index interval_of(const Eigen::VectorXd& t, double q) {
  const double* after = std::upper_bound(t.data(), t.data() + t.size(), q);
  return std::min<Eigen::Index>(static_cast<Eigen::Index>(after - t.data()) - 1, t.size() - 2);
}

double slope_of(const Eigen::VectorXd& t, const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Index i) {
  return (v[i + 1] - v[i]) / (t[i + 1] - t[i]);
}

// The integral of the interpolant from t[0] to q, given its running value at every sample: the
// whole trapezoids before q's interval and the part of q's own.
double integral_to(const Eigen::VectorXd& t, const Eigen::Ref<const Eigen::VectorXd>& v,
                   const std::vector<double>& running, double q) {
  const Eigen::Index i = interval_of(t, q);
  const double into_s = q - t[i];
  return running[static_cast<std::size_t>(i)] + into_s * (v[i] + 0.5 * slope_of(t, v, i) * into_s);
}

}  // namespace

Eigen::VectorXd window_means_sorted(const Eigen::VectorXd& t, const Eigen::MatrixXd& values,
                                    Eigen::Index column, const Eigen::VectorXd& t_queries,
                                    double half_width_s) {
  if (t.size() != values.rows() || column < 0 || column >= values.cols()) {
    throw std::logic_error(fmt::format("window_means_sorted: {} times, {}x{} values, column {}", t.size(),
                                       values.rows(), values.cols(), column));
  }
  const Eigen::Index n = t.size();
  const auto v = values.col(column);
  std::vector<double> running(static_cast<std::size_t>(std::max<Eigen::Index>(n, 1)), 0.0);
  for (Eigen::Index i = 1; i < n; ++i)
    running[static_cast<std::size_t>(i)] =
        running[static_cast<std::size_t>(i - 1)] + 0.5 * (v[i - 1] + v[i]) * (t[i] - t[i - 1]);
  Eigen::VectorXd out(t_queries.size());
  double previous_query = -std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < t_queries.size(); ++j) {
    const double q = t_queries[j];
    if (std::isnan(q) || n < 2 || q < t[0] || q > t[n - 1]) {
      out[j] = kNaN;
      continue;
    }
    if (q < previous_query)
      throw std::logic_error(fmt::format("window_means_sorted: query {} ({}) below the one before", j, q));
    previous_query = q;
    const double begin_s = std::max(t[0], q - half_width_s);
    const double end_s = std::min(t[n - 1], q + half_width_s);
    if (end_s > begin_s) {
      out[j] = (integral_to(t, v, running, end_s) - integral_to(t, v, running, begin_s)) / (end_s - begin_s);
    } else {  // no width: the interpolated value
      const Eigen::Index i = interval_of(t, q);
      out[j] = v[i] + slope_of(t, v, i) * (q - t[i]);
    }
  }
  return out;
}

}  // namespace gnssguard
