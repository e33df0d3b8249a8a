// Time and peak memory to generate N synthetic one-minute segments (memory must not grow with N).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <filesystem>

#include "synth/synthetic_tree.hpp"

namespace {

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void BM_GenerateSegments(benchmark::State& state) {
  const auto segments = static_cast<int>(state.range(0));
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "gnssguard_synth_bench";
  for (auto _ : state) {
    gnssguard::synth::SynthOptions options;
    options.output_dir = out;
    options.overwrite = true;
    options.segments = segments;
    options.segments_per_route = 10;
    gnssguard::synth::write_synthetic_tree(options);
  }
  std::filesystem::remove_all(out);
  state.counters["segments_per_s"] =
      benchmark::Counter(static_cast<double>(segments * state.iterations()), benchmark::Counter::kIsRate);
  state.counters["peak_rss_MB"] = peak_rss_mb();
}
BENCHMARK(BM_GenerateSegments)->Arg(1)->Arg(10)->Arg(40)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
