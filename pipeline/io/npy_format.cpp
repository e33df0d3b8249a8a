// The numeric element types of .npy files and the dtype strings that name them.
#include "io/npy_format.hpp"

#include <fmt/format.h>

#include <limits>
#include <stdexcept>

#include "core/error.hpp"

namespace gnssguard::npy {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFloatMax = std::numeric_limits<float>::max();
constexpr NumericType kNumericTypes[] = {
    {NpyDtype::kFloat64, "f8", 8, '<', -kInf, kInf, false},
    {NpyDtype::kFloat32, "f4", 4, '<', -kFloatMax, kFloatMax, false},
    // -2^63 fits in int64, 2^63 does not: the high bound is the largest double below 2^63.
    {NpyDtype::kInt64, "i8", 8, '<', -9223372036854775808.0, 9223372036854774784.0, true},
    {NpyDtype::kInt32, "i4", 4, '<', -2147483648.0, 2147483647.0, true},
    {NpyDtype::kUInt8, "u1", 1, '|', 0.0, 255.0, true},
    {NpyDtype::kBool, "b1", 1, '|', 0.0, 1.0, true},
};

}  // namespace

const NumericType& numeric_type(NpyDtype dtype) {
  for (const NumericType& type : kNumericTypes) {
    if (type.dtype == dtype) return type;
  }
  throw std::logic_error("numeric_type: kBytes is not numeric");  // every caller handles kBytes first
}

DtypeInfo parse_descr(const std::string& descr, const std::string& source) {
  auto unsupported = [&]() -> DtypeInfo { fail(source, fmt::format("unsupported dtype '{}'", descr)); };
  if (descr.size() < 3) return unsupported();
  const char order = descr[0];
  if (order != '<' && order != '>' && order != '|' && order != '=') return unsupported();
  const std::string code = descr.substr(1);
  const bool big_endian = order == '>';  // '=' and '|' mean native, which is little endian here
  for (const NumericType& type : kNumericTypes) {
    if (code == type.code) return {type.dtype, type.item_size, big_endian && type.item_size > 1};
  }
  if (code[0] != 'S' || code.size() > 19) return unsupported();  // 18 digits cannot overflow
  std::size_t length = 0;
  for (std::size_t i = 1; i < code.size(); ++i) {
    if (code[i] < '0' || code[i] > '9') return unsupported();
    length = length * 10 + static_cast<std::size_t>(code[i] - '0');
  }
  if (length == 0) return unsupported();
  return {NpyDtype::kBytes, length, false};
}

// Number of elements, or nullopt on overflow.
std::optional<std::size_t> element_count(const std::vector<std::size_t>& shape) {
  std::size_t count = 1;
  for (std::size_t dim : shape) {
    if (dim != 0 && count > std::numeric_limits<std::size_t>::max() / dim) return std::nullopt;
    count *= dim;
  }
  return count;
}

[[noreturn]] void fail(const std::string& source, const std::string& reason) {
  throw DataError(source, "", reason);
}

}  // namespace gnssguard::npy
