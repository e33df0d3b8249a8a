// evaluate.h5 (evaluate): LSTM predictions and errors per split, the baselines' metrics, the error
// histogram, candidate threshold terms, the seed spread and the step latency. EvaluateResult is the
// file's content as one value; layout in docs/hdf5-schema.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/provenance.hpp"
#include "schema/named_matrix.hpp"

namespace gnssguard::evaluate_file {
inline constexpr const char* kPredictions = "/predictions";  ///< /predictions/<split>/...
inline constexpr const char* kMetrics = "/metrics";          ///< /metrics/<split>, /metrics/<split>_methods
inline constexpr const char* kHistogram = "/histogram";      ///< /histogram/<split>/{bin_edges_m,counts}
inline constexpr const char* kThresholdTerms = "/threshold_terms";  ///< /threshold_terms/<split>
inline constexpr const char* kSeedSeed = "/seeds/seed";
inline constexpr const char* kSeedMetrics = "/seeds/metrics";
inline constexpr const char* kSeedSummary = "/seeds/summary";
inline constexpr const char* kSeedSummaryRows = "/seeds/summary_rows";

/// /threshold_terms/<split>.
inline std::string threshold_terms_path(const std::string& split) {
  return std::string(kThresholdTerms) + "/" + split;
}
}  // namespace gnssguard::evaluate_file

namespace gnssguard {

/// One split's evaluation (validation or test).
struct SplitEvaluationRecord {
  std::string name;
  std::vector<std::int64_t> sample_index;  ///< rows of label.h5 /samples
  Eigen::VectorXd target_step_m, predicted_step_m, abs_error_m;
  NamedMatrix metrics;  ///< rows: lstm then the baselines (row_names); columns metric_names()
  Eigen::VectorXd histogram_bin_edges_m, histogram_counts;
  NamedMatrix threshold_terms;  ///< one row; columns max p50 p90 p95 p99 p99_9
};

/// The LSTM retrained per seed, scored on the primary split.
struct SeedSpread {
  std::vector<std::int64_t> seeds;
  NamedMatrix metrics;  ///< one row per seed
  NamedMatrix summary;  ///< rows mean, sd, min, max
  std::string split;    ///< the split they were scored on
};

struct EvaluateResult {
  std::vector<SplitEvaluationRecord> splits;  ///< validation, then test; a split without samples is absent
  std::optional<SeedSpread> seed_spread;      ///< absent without seeds
  double can_speed_scale = 1.0;
  std::string primary_split;
  std::string rmse_formula;
  double step_latency_us_median = 0.0;
};

/// What detect reads from evaluate.h5: the threshold terms of the validation split (DataError naming
/// the file and /threshold_terms/validation when absent: no fallback to test) and the per-step
/// prediction latency.
struct EvaluateThresholdTerms {
  NamedMatrix terms;  ///< one row; columns threshold_term_names()
  double step_latency_us_median = 0.0;

  /// Term `name` (max, p50, …); DataError naming the file and dataset when absent.
  double term_m(const std::string& name) const { return terms.values(0, terms.column_index(name)); }
};

const std::vector<std::string>& threshold_term_names();

void write_evaluate_file(const std::filesystem::path& output, const EvaluateResult& result,
                         const Provenance& provenance);
/// Reads every part back. DataError naming the file and dataset for a missing or mis-sized part.
EvaluateResult read_evaluate_file(const std::filesystem::path& path);
EvaluateThresholdTerms read_evaluate_threshold_terms(const std::filesystem::path& path);

}  // namespace gnssguard
