// Read speed of .npy files: the real segment's largest value file (raw_gnss_ublox, 9228 x 10 f8),
// from disk and from memory, and the Fortran-order accelerometer stream (6256 x 3).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "io/npy.hpp"

namespace {

// bench/CMakeLists.txt does not pass GNSSGUARD_SHARED_DATA; fall back to ../shared/data beside the
// repository (or the GNSSGUARD_SHARED_DATA environment variable).
std::filesystem::path shared_data() {
#ifdef GNSSGUARD_SHARED_DATA
  return GNSSGUARD_SHARED_DATA;
#else
  if (const char* env = std::getenv("GNSSGUARD_SHARED_DATA")) return env;
  return std::filesystem::path(__FILE__).parent_path() / "../../shared/data";
#endif
}

const std::filesystem::path kLog =
    shared_data() / "comma2k19/Example_1/b0c9d2329ad1606b|2018-08-02--08-34-47/40/processed_log";

void report_bytes(benchmark::State& state, const std::filesystem::path& path) {
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(std::filesystem::file_size(path)));
}

void BM_ReadNpyLargestValueFile(benchmark::State& state) {
  const auto path = kLog / "GNSS/raw_gnss_ublox/value";
  for (auto _ : state) benchmark::DoNotOptimize(gnssguard::read_npy(path));
  report_bytes(state, path);
}
BENCHMARK(BM_ReadNpyLargestValueFile)->Unit(benchmark::kMicrosecond);

void BM_ParseNpyLargestValueFileInMemory(benchmark::State& state) {
  const auto path = kLog / "GNSS/raw_gnss_ublox/value";
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  for (auto _ : state) benchmark::DoNotOptimize(gnssguard::parse_npy(bytes, "raw_gnss_ublox/value"));
  report_bytes(state, path);
}
BENCHMARK(BM_ParseNpyLargestValueFileInMemory)->Unit(benchmark::kMicrosecond);

void BM_ReadNpyFortranOrderAccelerometer(benchmark::State& state) {
  const auto path = kLog / "IMU/accelerometer/value";
  for (auto _ : state) benchmark::DoNotOptimize(gnssguard::read_npy(path));
  report_bytes(state, path);
}
BENCHMARK(BM_ReadNpyFortranOrderAccelerometer)->Unit(benchmark::kMicrosecond);

void BM_SerializeNpyLargestValueFile(benchmark::State& state) {
  const auto array = gnssguard::read_npy(kLog / "GNSS/raw_gnss_ublox/value");
  for (auto _ : state) benchmark::DoNotOptimize(gnssguard::serialize_npy(array));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(array.values.size() * 8));
}
BENCHMARK(BM_SerializeNpyLargestValueFile)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
