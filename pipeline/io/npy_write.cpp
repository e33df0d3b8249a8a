// Writing .npy files as numpy 1.24 np.save does, and committing them through the durability layer.
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "io/npy.hpp"
#include "io/npy_format.hpp"

namespace gnssguard {
namespace {

using npy::element_count;
using npy::fail;
using npy::kMagic;
using npy::kMagicLength;
using npy::numeric_type;
using npy::NumericType;

constexpr std::size_t kArrayAlign = 64;        // numpy ARRAY_ALIGN
constexpr std::size_t kGrowthAxisDigits = 21;  // numpy GROWTH_AXIS_MAX_DIGITS (numpy >= 1.23)

void store_unsigned_le(std::vector<std::uint8_t>& out, std::uint64_t value, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}

void append_number(std::vector<std::uint8_t>& out, const NumericType& type, double value, std::size_t index) {
  const bool in_range =
      (value >= type.low && value <= type.high) || (!type.integral && !std::isfinite(value));
  if (!in_range || (type.integral && std::trunc(value) != value)) {
    fail("",
         fmt::format("cannot store value {} at index {} as {}{}", value, index, type.write_order, type.code));
  }
  std::uint64_t raw = 0;
  if (type.dtype == NpyDtype::kFloat64) {
    raw = std::bit_cast<std::uint64_t>(value);
  } else if (type.dtype == NpyDtype::kFloat32) {
    raw = std::bit_cast<std::uint32_t>(static_cast<float>(value));
  } else {
    raw = static_cast<std::uint64_t>(static_cast<std::int64_t>(value));  // two's complement, low bytes kept
  }
  store_unsigned_le(out, raw, type.item_size);
}

void validate_for_writing(const NpyArray& array) {
  if (array.shape.empty() || array.shape.size() > 2) {
    fail("", fmt::format("cannot write a {}-D array (only 1-D and 2-D)", array.shape.size()));
  }
  const auto count = element_count(array.shape);
  const bool bytes = array.dtype == NpyDtype::kBytes;
  const std::size_t held = bytes ? array.strings.size() : array.values.size();
  if (!count || *count != held) {
    fail("", fmt::format("shape {} needs {} {}, found {}", npy_shape_string(array.shape),
                         count ? std::to_string(*count) : "too many", bytes ? "strings" : "values", held));
  }
  if (!bytes) return;
  if (array.bytes_length == 0) fail("", "bytes_length of an S<n> array must be at least 1, found 0");
  for (std::size_t i = 0; i < array.strings.size(); ++i) {
    if (array.strings[i].size() > array.bytes_length) {
      fail("", fmt::format("string at index {} has {} bytes, more than bytes_length {}", i,
                           array.strings[i].size(), array.bytes_length));
    }
  }
}

std::string header_text(const NpyArray& array) {
  // numpy sorts the keys and leaves room for the first axis to grow to 21 digits (numpy >= 1.23).
  std::string text = fmt::format("{{'descr': '{}', 'fortran_order': False, 'shape': {}, }}", npy_descr(array),
                                 npy_shape_string(array.shape));
  const std::size_t first_axis_digits = std::to_string(array.shape[0]).size();
  if (first_axis_digits < kGrowthAxisDigits) text.append(kGrowthAxisDigits - first_axis_digits, ' ');
  const std::size_t unpadded = kMagicLength + 2 + 2 + text.size() + 1;  // +1 for the final '\n'
  text.append(kArrayAlign - unpadded % kArrayAlign, ' ');               // numpy pads 64 when aligned
  text += '\n';
  return text;
}

}  // namespace

std::string npy_descr(const NpyArray& array) {
  if (array.dtype == NpyDtype::kBytes) return fmt::format("|S{}", array.bytes_length);
  const NumericType& type = numeric_type(array.dtype);
  return fmt::format("{}{}", type.write_order, type.code);
}

std::string npy_shape_string(const std::vector<std::size_t>& shape) {
  if (shape.size() == 1) return fmt::format("({},)", shape[0]);
  return fmt::format("({})", fmt::join(shape, ", "));
}

std::vector<std::uint8_t> serialize_npy(const NpyArray& array) {
  validate_for_writing(array);
  const std::string header = header_text(array);
  if (header.size() > std::numeric_limits<std::uint16_t>::max()) fail("", "header longer than 65535 bytes");
  std::vector<std::uint8_t> out(std::begin(kMagic), std::end(kMagic));
  out.push_back(1);
  out.push_back(0);
  store_unsigned_le(out, header.size(), 2);
  out.insert(out.end(), header.begin(), header.end());
  if (array.dtype == NpyDtype::kBytes) {
    out.reserve(out.size() + array.strings.size() * array.bytes_length);
    for (const std::string& s : array.strings) {
      out.insert(out.end(), s.begin(), s.end());
      out.insert(out.end(), array.bytes_length - s.size(), 0);
    }
    return out;
  }
  const NumericType& type = numeric_type(array.dtype);
  out.reserve(out.size() + array.values.size() * type.item_size);
  for (std::size_t i = 0; i < array.values.size(); ++i) append_number(out, type, array.values[i], i);
  return out;
}

void write_npy(const std::filesystem::path& path, const NpyArray& array) {
  const std::string source = path.string();
  const std::vector<std::uint8_t> bytes = naming_file(source, [&] { return serialize_npy(array); });
  write_bytes_atomically(path, bytes, "the .npy file");
}

NpyArray make_npy_float64(std::vector<double> values, std::vector<std::size_t> shape) {
  NpyArray array;
  array.values = std::move(values);
  array.shape = std::move(shape);
  validate_for_writing(array);
  return array;
}

NpyArray make_npy_bytes(std::vector<std::string> strings, std::vector<std::size_t> shape) {
  NpyArray array;
  array.dtype = NpyDtype::kBytes;
  array.bytes_length = 1;
  for (const std::string& s : strings) array.bytes_length = std::max(array.bytes_length, s.size());
  array.strings = std::move(strings);
  array.shape = std::move(shape);
  validate_for_writing(array);
  return array;
}

}  // namespace gnssguard
