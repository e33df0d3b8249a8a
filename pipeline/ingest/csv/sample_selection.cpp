// The sample selection rules.
#include "ingest/csv/sample_selection.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace gnssguard {
namespace {

/// Distance of `t` from the grid `phase + k step`, in [0, step/2].
double grid_distance(double t, double phase, double step) {
  const double r = std::fmod(t - phase, step);
  const double wrapped = r < 0 ? r + step : r;
  return std::min(wrapped, step - wrapped);
}

/// The grid phase most rows sit on: the residue (t mod step) shared by the most rows, counted in bins
/// of `tolerance`, then averaged over the rows within tolerance of that bin. The rows that are
/// other streams' events fall anywhere, so they do not form a peak.
double grid_phase(const Eigen::VectorXd& t, double step, double tolerance) {
  const long long bins = std::max(1LL, std::llround(step / tolerance));
  std::map<long long, int> counts;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const double r = std::fmod(t[i] - t[0], step);
    ++counts[std::llround((r < 0 ? r + step : r) / tolerance) % bins];
  }
  const auto count_of = [&](long long bin) {
    const auto it = counts.find((bin + bins) % bins);  // bin 0 and bin `bins` are one grid point
    return it == counts.end() ? 0 : it->second;
  };
  long long best = 0;
  int best_count = -1;
  for (const auto& [bin, count] : counts) {
    const int near = count + count_of(bin - 1) + count_of(bin + 1);  // a peak split over two bins
    if (near > best_count) {
      best_count = near;
      best = bin;
    }
  }
  const double centre = t[0] + static_cast<double>(best) * tolerance;
  double sum = 0.0;
  int n = 0;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (grid_distance(t[i], centre, step) <= 2.0 * tolerance) {
      sum += std::remainder(t[i] - centre, step);
      ++n;
    }
  }
  return centre + (n > 0 ? sum / n : 0.0);
}

}  // namespace

const std::vector<std::string>& sample_rule_names() {
  static const std::vector<std::string> kNames = {"every_row", "rate_hz", "grid_s", "value_changed"};
  return kNames;
}

std::vector<std::size_t> select_samples(const Eigen::VectorXd& t_s, const Eigen::MatrixXd& values,
                                        const SampleSelection& selection) {
  std::vector<std::size_t> kept;
  const auto n = static_cast<std::size_t>(t_s.size());
  if (n == 0) return kept;
  switch (selection.rule) {
    case SampleRule::every_row:
      for (std::size_t i = 0; i < n; ++i) kept.push_back(i);
      break;
    case SampleRule::rate_hz: {
      const double period_s = 1.0 / selection.rate_hz;
      kept.push_back(0);
      for (std::size_t i = 1; i < n; ++i)
        if (t_s[i] - t_s[kept.back()] >= period_s - selection.tolerance_s) kept.push_back(i);
      break;
    }
    case SampleRule::grid_s: {
      const double phase = grid_phase(t_s, selection.grid_s, selection.tolerance_s);
      for (std::size_t i = 0; i < n; ++i)
        if (grid_distance(t_s[i], phase, selection.grid_s) <= selection.tolerance_s) kept.push_back(i);
      break;
    }
    case SampleRule::value_changed:
      kept.push_back(0);
      for (std::size_t i = 1; i < n; ++i)
        if (values.row(i) != values.row(i - 1)) kept.push_back(i);
      break;
  }
  return kept;
}

}  // namespace gnssguard
