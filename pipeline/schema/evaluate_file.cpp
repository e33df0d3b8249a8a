// evaluate.h5: writing an EvaluateResult in the file's order, and reading it back.
#include "schema/evaluate_file.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"
#include "io/provenance_attributes.hpp"

namespace gnssguard {

using namespace evaluate_file;  // this file is the schema: its paths read unqualified

namespace {

void write_split(Hdf5Writer& writer, const SplitEvaluationRecord& split) {
  const std::string predictions = std::string(kPredictions) + "/" + split.name;
  writer.write(predictions + "/sample_index", split.sample_index, {"1", {}, "row in label.h5 /samples"});
  writer.write(predictions + "/target_step_m", split.target_step_m, {"m", {}, "Haversine step distance"});
  writer.write(predictions + "/predicted_step_m", split.predicted_step_m, {"m", {}, "LSTM prediction"});
  writer.write(predictions + "/abs_error_m", split.abs_error_m, {"m", {}, "|predicted - target|"});
  const std::string metrics = std::string(kMetrics) + "/" + split.name;
  writer.write(metrics, split.metrics.values,
               {"m", split.metrics.column_names, "rows: " + metrics + "_methods"});
  writer.write(metrics + "_methods", split.metrics.row_names, {"1", {}, "row names of " + metrics});
  const std::string histogram = std::string(kHistogram) + "/" + split.name;
  writer.write(histogram + "/bin_edges_m", split.histogram_bin_edges_m, {"m", {}, ""});
  writer.write(histogram + "/counts", split.histogram_counts, {"1", {}, "samples per bin"});
  writer.write(std::string(kThresholdTerms) + "/" + split.name,
               Eigen::VectorXd(split.threshold_terms.values.row(0).transpose()),
               {"m", threshold_term_names(), "candidate prediction-error terms"});
}

void write_seed_spread(Hdf5Writer& writer, const SeedSpread& spread) {
  writer.write(kSeedSeed, spread.seeds, {"1", {}, "training seed"});
  writer.write(
      kSeedMetrics, spread.metrics.values,
      {"m", spread.metrics.column_names, "LSTM retrained per seed, on the " + spread.split + " split"});
  writer.write(kSeedSummary, spread.summary.values,
               {"m", spread.summary.column_names, "rows: /seeds/summary_rows"});
  writer.write(kSeedSummaryRows, spread.summary.row_names, {"1", {}, ""});
}

/// A 1-D dataset with one name per value, as a one-row named matrix.
NamedMatrix read_threshold_terms(const Hdf5Reader& reader, const std::string& path) {
  NamedMatrix terms;
  terms.file = reader.path().string();
  terms.dataset = path;
  terms.values = reader.read_vector(path).transpose();
  terms.column_names = reader.strings_attribute(path, "names");
  if (static_cast<Eigen::Index>(terms.column_names.size()) != terms.values.cols()) {
    throw DataError(terms.file, path,
                    fmt::format("names attribute has {} entries, dataset has {} values",
                                terms.column_names.size(), terms.values.cols()));
  }
  return terms;
}

SplitEvaluationRecord read_split(const Hdf5Reader& reader, const std::string& name) {
  SplitEvaluationRecord split;
  split.name = name;
  const std::string predictions = std::string(kPredictions) + "/" + name;
  split.target_step_m = reader.read_vector(predictions + "/target_step_m");
  const Eigen::Index samples = split.target_step_m.size();
  split.sample_index = reader.read_int64(predictions + "/sample_index", samples);
  split.predicted_step_m = reader.read_vector(predictions + "/predicted_step_m", samples);
  split.abs_error_m = reader.read_vector(predictions + "/abs_error_m", samples);
  const std::string metrics = std::string(kMetrics) + "/" + name;
  split.metrics = read_named_matrix(reader, metrics, metrics + "_methods");
  const std::string histogram = std::string(kHistogram) + "/" + name;
  split.histogram_bin_edges_m = reader.read_vector(histogram + "/bin_edges_m");
  split.histogram_counts = reader.read_vector(histogram + "/counts", split.histogram_bin_edges_m.size() - 1);
  split.threshold_terms = read_threshold_terms(reader, std::string(kThresholdTerms) + "/" + name);
  return split;
}

}  // namespace

const std::vector<std::string>& threshold_term_names() {
  static const std::vector<std::string> names = {"max", "p50", "p90", "p95", "p99", "p99_9"};
  return names;
}

void write_evaluate_file(const std::filesystem::path& output, const EvaluateResult& result,
                         const Provenance& provenance) {
  Hdf5Writer writer(output);
  for (const SplitEvaluationRecord& split : result.splits) write_split(writer, split);
  if (result.seed_spread) write_seed_spread(writer, *result.seed_spread);
  writer.set_attribute("/", "can_speed_scale", result.can_speed_scale);
  writer.set_attribute("/", "primary_split", result.primary_split);
  writer.set_attribute("/", "rmse_formula", result.rmse_formula);
  writer.set_attribute("/", "step_latency_us_median", result.step_latency_us_median);
  write_provenance(writer, provenance);
  writer.commit();
}

EvaluateResult read_evaluate_file(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  EvaluateResult result;
  for (const std::string split : {"validation", "test"}) {
    if (reader.has(std::string(kPredictions) + "/" + split))
      result.splits.push_back(read_split(reader, split));
  }
  result.can_speed_scale = reader.number_attribute("/", "can_speed_scale");
  result.primary_split = reader.string_attribute("/", "primary_split");
  result.rmse_formula = reader.string_attribute("/", "rmse_formula");
  result.step_latency_us_median = reader.number_attribute("/", "step_latency_us_median");
  if (reader.has(kSeedMetrics)) {
    SeedSpread spread;
    spread.metrics = read_named_matrix(reader, kSeedMetrics);
    spread.seeds = reader.read_int64(kSeedSeed, spread.metrics.values.rows());
    spread.summary = read_named_matrix(reader, kSeedSummary, kSeedSummaryRows);
    spread.split = result.primary_split;
    result.seed_spread = std::move(spread);
  }
  return result;
}

EvaluateThresholdTerms read_evaluate_threshold_terms(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  const std::string validation = std::string(kThresholdTerms) + "/validation";
  EvaluateThresholdTerms terms;
  // gamma and every calibrated threshold are judged on the test split: never take them from it.
  if (!reader.has(validation)) {
    throw DataError(path.string(), validation,
                    "no validation threshold terms: detect calibrates on the validation split, never on test "
                    "(give label a validation split)");
  }
  terms.terms = read_threshold_terms(reader, validation);
  terms.step_latency_us_median = reader.number_attribute("/", "step_latency_us_median");
  return terms;
}

}  // namespace gnssguard
