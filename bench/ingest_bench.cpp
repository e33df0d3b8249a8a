// ingest + align + label time per segment, and peak memory for 1 versus many segments: memory must
// not grow with the number of segments, because ingest writes each segment before reading the next.
// Uses copies of the real segment (GNSSGUARD_SHARED_DATA or ../shared/data next to the source tree).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstdlib>
#include <filesystem>

#include "align/align.hpp"
#include "ingest/ingest_file.hpp"
#include "ingest/segment_reader.hpp"
#include "label/label.hpp"

namespace {
namespace fs = std::filesystem;
using namespace gnssguard;

fs::path real_segment() {
  const char* shared = std::getenv("GNSSGUARD_SHARED_DATA");
  const fs::path root = shared ? fs::path(shared) : fs::path(GNSSGUARD_SOURCE_DIR) / "../shared/data";
  return root / "comma2k19/Example_1/b0c9d2329ad1606b|2018-08-02--08-34-47/40";
}

/// A data root holding `count` copies of the real segment as segments 0..count-1 of one route.
fs::path make_copies(int count) {
  const fs::path root = fs::temp_directory_path() / ("gnssguard-bench-" + std::to_string(count));
  if (fs::exists(root / "route" / std::to_string(count - 1))) return root;
  fs::remove_all(root);
  fs::create_directories(root / "route");
  for (int i = 0; i < count; ++i)
    fs::copy(real_segment(), root / "route" / std::to_string(i), fs::copy_options::recursive);
  return root;
}

long peak_rss_kb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

void IngestAlignLabelPerSegment(benchmark::State& state) {
  const fs::path segment = real_segment();
  for (auto _ : state) {
    AlignedSegmentSummary summary;
    std::vector<AlignedSegment> aligned = {align_segment(read_segment(segment), AlignOptions{}, summary)};
    benchmark::DoNotOptimize(make_labels(aligned, LabelOptions{}, ""));
  }
  state.counters["fixes"] = 579;
}
BENCHMARK(IngestAlignLabelPerSegment)->Unit(benchmark::kMillisecond);

void IngestStageManySegments(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  const fs::path root = make_copies(count);
  const fs::path output = root.string() + "-ingest.h5";
  const Provenance provenance = make_provenance("ingest", "", 1, {});
  for (auto _ : state) run_ingest(root, output, IngestOptions{}, provenance, {});
  state.counters["segments"] = count;
  state.counters["peak_rss_MB"] = static_cast<double>(peak_rss_kb()) / 1024.0;
}
// Run 1 first, then more: peak RSS is a process high-water mark, so flat numbers mean flat memory.
BENCHMARK(IngestStageManySegments)
    ->Arg(1)
    ->Arg(8)
    ->Arg(32)
    ->Arg(96)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

// align reads ingest.h5 one segment at a time and writes align.h5 one segment at a time: flat too.
void AlignStageManySegments(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  const fs::path root = make_copies(count);
  const fs::path ingest_output = root.string() + "-ingest.h5";
  if (!fs::exists(ingest_output))
    run_ingest(root, ingest_output, IngestOptions{}, make_provenance("ingest", "", 1, {}), {});
  const fs::path output = root.string() + "-align.h5";
  const Provenance provenance = make_provenance("align", "", 1, {});
  for (auto _ : state) run_align(ingest_output, output, AlignOptions{}, provenance);
  state.counters["segments"] = count;
  state.counters["peak_rss_MB"] = static_cast<double>(peak_rss_kb()) / 1024.0;
}
BENCHMARK(AlignStageManySegments)
    ->Arg(1)
    ->Arg(8)
    ->Arg(32)
    ->Arg(96)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
