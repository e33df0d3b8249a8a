// Linear interpolation without extrapolation, single query (binary search) and sorted queries
// (moving cursor).
#include "signal/interpolate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace gnssguard {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_lengths(const char* function, Eigen::Index t_size, Eigen::Index v_size) {
  if (t_size != v_size) {
    // ingest checks every stream's times against its values: only a bug gets here.
    throw std::logic_error(fmt::format("{}: t has {} samples but values have {}", function, t_size, v_size));
  }
}

// Value between samples i and i + 1 (t[i] <= t_query < t[i+1]), exact at t[i].
double between(const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& v,
               Eigen::Index i, double t_query) {
  if (t_query == t[i]) return v[i];
  const double weight = (t_query - t[i]) / (t[i + 1] - t[i]);
  return v[i] + weight * (v[i + 1] - v[i]);
}

Eigen::VectorXd interpolate_sorted_ref(const Eigen::VectorXd& t, const Eigen::Ref<const Eigen::VectorXd>& v,
                                       const Eigen::VectorXd& t_queries) {
  Eigen::VectorXd out(t_queries.size());
  const Eigen::Index n = t.size();
  Eigen::Index cursor = 0;  // t[cursor] <= every later query, once inside the span
  double previous_query = -std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < t_queries.size(); ++j) {
    const double q = t_queries[j];
    if (std::isnan(q)) {
      out[j] = kNaN;
      continue;
    }
    if (q < previous_query) {
      throw std::logic_error(fmt::format(
          "interpolate_linear_sorted: query {} ({}) is below query before it ({})", j, q, previous_query));
    }
    previous_query = q;
    if (n == 0 || q < t[0] || q > t[n - 1]) {
      out[j] = kNaN;
      continue;
    }
    if (q == t[n - 1]) {
      out[j] = v[n - 1];
      continue;
    }
    while (t[cursor + 1] <= q) ++cursor;  // stops before n - 1 because q < t[n - 1]
    out[j] = between(t, v, cursor, q);
  }
  return out;
}

}  // namespace

Eigen::Index first_non_increasing_index(const Eigen::VectorXd& t) {
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (std::isnan(t[i]) || (i > 0 && !(t[i] > t[i - 1]))) return i;
  }
  return -1;
}

double interpolate_linear(const Eigen::VectorXd& t, const Eigen::VectorXd& v, double t_query) {
  check_lengths("interpolate_linear", t.size(), v.size());
  const Eigen::Index n = t.size();
  if (n == 0 || std::isnan(t_query) || t_query < t[0] || t_query > t[n - 1]) return kNaN;
  if (t_query == t[n - 1]) return v[n - 1];
  // First sample strictly after the query; it exists because t_query < t[n - 1].
  const double* after = std::upper_bound(t.data(), t.data() + n, t_query);
  return between(t, v, static_cast<Eigen::Index>(after - t.data()) - 1, t_query);
}

Eigen::VectorXd interpolate_linear_sorted(const Eigen::VectorXd& t, const Eigen::VectorXd& v,
                                          const Eigen::VectorXd& t_queries) {
  check_lengths("interpolate_linear_sorted", t.size(), v.size());
  return interpolate_sorted_ref(t, v, t_queries);
}

Eigen::VectorXd interpolate_column_sorted(const Eigen::VectorXd& t, const Eigen::MatrixXd& values,
                                          Eigen::Index col, const Eigen::VectorXd& t_queries) {
  check_lengths("interpolate_column_sorted", t.size(), values.rows());
  if (col < 0 || col >= values.cols()) {
    throw std::logic_error(
        fmt::format("interpolate_column_sorted: column {} outside 0..{}", col, values.cols() - 1));
  }
  return interpolate_sorted_ref(t, values.col(col), t_queries);
}

Eigen::MatrixXd interpolate_columns_sorted(const Eigen::VectorXd& t, const Eigen::MatrixXd& values,
                                           const Eigen::VectorXd& t_queries) {
  check_lengths("interpolate_columns_sorted", t.size(), values.rows());
  Eigen::MatrixXd out(t_queries.size(), values.cols());
  for (Eigen::Index c = 0; c < values.cols(); ++c)
    out.col(c) = interpolate_sorted_ref(t, values.col(c), t_queries);
  return out;
}

}  // namespace gnssguard
