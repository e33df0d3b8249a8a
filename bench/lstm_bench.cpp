// LSTM predictor timings: single-step inference latency (window 1 and 10, 50 units), batch
// prediction of a validation-sized set, and training of the paper's configuration (4500 train,
// 1487 validation, 3 features, 50 units, batch 50, 100 epochs; Dasgupta et al. 2021).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/random_numbers.hpp"
#include "model/lstm_predictor.hpp"
#include "model/trainer.hpp"

namespace gnssguard {
namespace {

LstmConfig paper_config(int window) {
  LstmConfig config;
  config.input_features = 3;
  config.hidden_units = {50};
  config.window = window;
  return config;
}

// Synthetic samples of the paper's size: features in [0, 1], target a smooth step-like function.
SequenceSet synthetic_set(Eigen::Index count, int window, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  SequenceSet set;
  set.window = window;
  set.features = 3;
  set.inputs.resize(count, 3 * window);
  set.targets.resize(count);
  for (Eigen::Index r = 0; r < count; ++r) {
    for (Eigen::Index k = 0; k < set.inputs.cols(); ++k)
      set.inputs(r, k) = static_cast<float>(uniform_01(engine));
    const Eigen::Index last = 3 * (window - 1);
    set.targets[r] = 2.0f * set.inputs(r, last) + 0.1f * std::sin(3.0f * set.inputs(r, last + 1));
  }
  return set;
}

void BM_SingleStepInference(benchmark::State& state) {
  const int window = static_cast<int>(state.range(0));
  LstmStepPredictor predictor(initialise_lstm<float>(paper_config(window), 1));
  const SequenceSet samples = synthetic_set(64, window, 2);
  std::vector<float> sample(static_cast<std::size_t>(3 * window));
  Eigen::Index row = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < sample.size(); ++k)
      sample[k] = samples.inputs(row, static_cast<Eigen::Index>(k));
    benchmark::DoNotOptimize(predictor.predict(sample));
    row = (row + 1) % samples.size();
  }
}
BENCHMARK(BM_SingleStepInference)
    ->Arg(1)
    ->Arg(10)
    ->Unit(benchmark::kNanosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_BatchPredictValidationSet(benchmark::State& state) {
  const LstmModel model = initialise_lstm<float>(paper_config(1), 1);
  const SequenceSet samples = synthetic_set(1487, 1, 3);
  for (auto _ : state) benchmark::DoNotOptimize(predict(model, samples.inputs));
  state.SetItemsProcessed(state.iterations() * samples.size());
}
BENCHMARK(BM_BatchPredictValidationSet)->Unit(benchmark::kMicrosecond);

void BM_TrainPaperConfiguration(benchmark::State& state) {
  const SequenceSet train = synthetic_set(4500, 1, 4);
  const SequenceSet validation = synthetic_set(1487, 1, 5);
  TrainOptions options;  // the paper's: Adam 0.01, batch 50, 100 epochs, MAE
  options.seed = 6;
  double validation_mae = 0.0;
  for (auto _ : state) {
    const TrainResult result = train_lstm(train, validation, paper_config(1), options);
    validation_mae = result.validation_loss[static_cast<std::size_t>(result.best_epoch - 1)];
  }
  state.counters["best_validation_mae"] = validation_mae;
}
BENCHMARK(BM_TrainPaperConfiguration)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);

}  // namespace
}  // namespace gnssguard

BENCHMARK_MAIN();
