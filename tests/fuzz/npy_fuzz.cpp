// libFuzzer target for the .npy parser: any input must either parse into a consistent array or
// raise DataError; a parsed array must survive serialize -> parse unchanged.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>

#include "core/error.hpp"
#include "io/npy.hpp"

namespace {

bool same_number(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// An int64 that rounded to +-2^63 or beyond in double cannot be written back; that is documented.
bool writable(const gnssguard::NpyArray& array) {
  if (array.dtype != gnssguard::NpyDtype::kInt64) return true;
  for (double v : array.values) {
    if (v >= 9223372036854775808.0) return false;
  }
  return true;
}

void check_invariants(const gnssguard::NpyArray& array) {
  if (array.shape.empty() || array.shape.size() > 2) __builtin_trap();
  const std::size_t count = array.rows() * array.cols();
  const bool bytes = array.dtype == gnssguard::NpyDtype::kBytes;
  if ((bytes ? array.strings.size() : array.values.size()) != count) __builtin_trap();
  if (!writable(array)) return;
  const std::vector<std::uint8_t> written = gnssguard::serialize_npy(array);
  const gnssguard::NpyArray back = gnssguard::parse_npy(written, "round trip");
  if (back.dtype != array.dtype || back.shape != array.shape || back.strings != array.strings ||
      back.bytes_length != array.bytes_length || back.values.size() != array.values.size()) {
    __builtin_trap();
  }
  for (std::size_t i = 0; i < array.values.size(); ++i) {
    if (!same_number(back.values[i], array.values[i])) __builtin_trap();
  }
  if (gnssguard::serialize_npy(back) != written) __builtin_trap();  // the writer is deterministic
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gnssguard::NpyArray array;
  try {
    array = gnssguard::parse_npy(std::span<const std::uint8_t>(data, size), "fuzz input");
  } catch (const gnssguard::DataError&) {
    return 0;  // rejecting malformed input is the expected outcome
  }
  check_invariants(array);
  return 0;
}
