// The evaluate stage: model.h5 + label.h5 -> evaluate.h5. LSTM predictions and errors on the
// validation and test splits, the baselines on the same samples, candidate threshold terms, a
// histogram, the LSTM retrained over several seeds, and the per-step prediction latency.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "core/provenance.hpp"
#include "label/label.hpp"
#include "schema/evaluate_file.hpp"
#include "schema/model_file.hpp"

namespace gnssguard {

/// [evaluate].
struct EvaluateOptions {
  /// Seeds to retrain the LSTM with (same hyperparameters as model.h5); the spread is reported
  /// because with MAE at learning rate 0.01 the error moves by about 0.01 m between seeds.
  std::vector<std::int64_t> seeds = {1, 2, 3};
  int histogram_bins = 40;
  int latency_steps = 2000;  ///< single-step predictions timed for the latency median

  static EvaluateOptions from_manifest(ManifestSection section);
};

/// Whether model.h5 was trained on this label file: its provenance records the label file's SHA-256.
/// False when model.h5 holds no provenance (then nothing is reused).
bool model_trained_on(const std::filesystem::path& model_file, const std::filesystem::path& label_file);

/// The evaluation as one value. With `trained_on_labels` (model_trained_on), a seed equal to
/// model.h5's training seed reuses model.h5's network instead of training it again: train used the
/// same options on the same data, so the retrain would give the same network bit for bit.
/// `label_file` names the labels in errors.
EvaluateResult compute_evaluation(const TrainedModel& trained, LabelSet labels,
                                  const EvaluateOptions& options, bool trained_on_labels,
                                  const std::string& label_file);

void run_evaluate(const std::filesystem::path& model_file, const std::filesystem::path& label_file,
                  const std::filesystem::path& output, const EvaluateOptions& options,
                  const Provenance& provenance);

}  // namespace gnssguard
