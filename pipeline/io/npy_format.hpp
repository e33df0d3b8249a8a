// What the .npy reader and writer share: the magic, the numeric element types with their dtype
// codes, a header's parsed dtype, and the element count of a shape (numpy/lib/format.py, NEP 1).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/npy.hpp"

namespace gnssguard::npy {

inline constexpr std::uint8_t kMagic[6] = {0x93, 'N', 'U', 'M', 'P', 'Y'};
inline constexpr std::size_t kMagicLength = 6;

/// A numeric element type: numpy code, bytes, how the writer marks the byte order, and the range
/// (and integrality) a value must have to be written.
struct NumericType {
  NpyDtype dtype;
  const char* code;
  std::size_t item_size;
  char write_order;
  double low;
  double high;
  bool integral;
};

/// The numeric type of `dtype`; std::logic_error (a bug) for kBytes.
const NumericType& numeric_type(NpyDtype dtype);

/// The element type a header's descr names.
struct DtypeInfo {
  NpyDtype dtype = NpyDtype::kFloat64;
  std::size_t item_size = 8;
  bool big_endian = false;
};

/// Parses a descr ("<f8", ">i4", "|S12"); DataError(source) for one the reader does not support.
DtypeInfo parse_descr(const std::string& descr, const std::string& source);

/// Number of elements of `shape`, or nullopt on overflow.
std::optional<std::size_t> element_count(const std::vector<std::size_t>& shape);

/// Throws DataError(source, "", reason).
[[noreturn]] void fail(const std::string& source, const std::string& reason);

}  // namespace gnssguard::npy
