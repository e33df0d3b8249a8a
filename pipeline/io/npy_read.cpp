// Reading .npy files: the prefix, the header and the data in any byte order and C or Fortran order.
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "io/npy.hpp"
#include "io/npy_format.hpp"
#include "io/npy_header.hpp"

namespace gnssguard {
namespace {

using npy::DtypeInfo;
using npy::fail;
using npy::HeaderFields;
using npy::kMagic;
using npy::kMagicLength;

std::uint64_t load_unsigned(const std::uint8_t* bytes, std::size_t size, bool big_endian) {
  std::uint64_t value = 0;
  for (std::size_t i = 0; i < size; ++i) {
    const std::size_t shift = 8 * (big_endian ? size - 1 - i : i);
    value |= static_cast<std::uint64_t>(bytes[i]) << shift;
  }
  return value;
}

double decode_number(const std::uint8_t* bytes, const DtypeInfo& info) {
  const std::uint64_t raw = load_unsigned(bytes, info.item_size, info.big_endian);
  switch (info.dtype) {
    case NpyDtype::kFloat64:
      return std::bit_cast<double>(raw);
    case NpyDtype::kFloat32:
      return static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(raw)));
    case NpyDtype::kInt64:
      return static_cast<double>(std::bit_cast<std::int64_t>(raw));
    case NpyDtype::kInt32:
      return static_cast<double>(std::bit_cast<std::int32_t>(static_cast<std::uint32_t>(raw)));
    case NpyDtype::kUInt8:
      return static_cast<double>(raw);
    case NpyDtype::kBool:
      return raw != 0 ? 1.0 : 0.0;
    case NpyDtype::kBytes:
      break;
  }
  return 0.0;
}

std::string decode_string(const std::uint8_t* bytes, std::size_t length) {
  std::size_t end = length;
  while (end > 0 && bytes[end - 1] == 0) --end;
  return std::string(reinterpret_cast<const char*>(bytes), end);
}

// Destination (row-major) index of the k-th element stored in the file.
std::size_t row_major_index(std::size_t k, std::size_t rows, std::size_t cols, bool fortran_order) {
  if (!fortran_order || cols == 1 || rows == 0) return k;
  return (k % rows) * cols + k / rows;
}

NpyArray decode_data(std::span<const std::uint8_t> data, const HeaderFields& header, const DtypeInfo& info,
                     std::size_t count) {
  NpyArray array;
  array.dtype = info.dtype;
  array.shape = header.shape;
  const std::size_t rows = array.rows();
  const std::size_t cols = array.cols();
  const bool fortran = header.fortran_order && header.shape.size() == 2;
  if (info.dtype == NpyDtype::kBytes) {
    array.bytes_length = info.item_size;
    array.strings.resize(count);
    for (std::size_t k = 0; k < count; ++k) {
      array.strings[row_major_index(k, rows, cols, fortran)] =
          decode_string(data.data() + k * info.item_size, info.item_size);
    }
    return array;
  }
  array.values.resize(count);
  if (info.dtype == NpyDtype::kFloat64 && !info.big_endian && !fortran &&
      std::endian::native == std::endian::little) {
    if (count > 0) std::memcpy(array.values.data(), data.data(), count * 8);  // the common case, as stored
    return array;
  }
  for (std::size_t k = 0; k < count; ++k) {
    array.values[row_major_index(k, rows, cols, fortran)] =
        decode_number(data.data() + k * info.item_size, info);
  }
  return array;
}

}  // namespace

std::size_t NpyArray::rows() const { return shape.empty() ? 0 : shape[0]; }

std::size_t NpyArray::cols() const { return shape.size() == 2 ? shape[1] : 1; }

double NpyArray::at(std::size_t row, std::size_t col) const {
  if (row >= rows() || col >= cols() || row * cols() + col >= values.size()) {
    throw std::out_of_range(fmt::format("NpyArray::at({}, {}) outside shape {} holding {} values", row, col,
                                        npy_shape_string(shape), values.size()));
  }
  return values[row * cols() + col];
}

NpyArray parse_npy(std::span<const std::uint8_t> bytes, const std::string& source_name) {
  if (bytes.empty()) fail(source_name, "empty file (0 bytes)");
  const std::size_t magic_seen = std::min(bytes.size(), kMagicLength);
  if (!std::equal(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(magic_seen), kMagic)) {
    fail(source_name, "not a .npy file (bad magic)");
  }
  if (bytes.size() < kMagicLength + 2) {
    fail(source_name, fmt::format("truncated header: file has only {} bytes", bytes.size()));
  }
  const int major = bytes[6];
  const int minor = bytes[7];
  if ((major != 1 && major != 2 && major != 3) || minor != 0) {
    fail(source_name, fmt::format("unsupported format version {}.{}", major, minor));
  }
  const std::size_t length_size = major == 1 ? 2 : 4;
  const std::size_t prefix = kMagicLength + 2 + length_size;
  if (bytes.size() < prefix) {
    fail(source_name,
         fmt::format("truncated header: expected {} prefix bytes, found {}", prefix, bytes.size()));
  }
  const auto header_length = static_cast<std::size_t>(load_unsigned(bytes.data() + 8, length_size, false));
  const std::size_t after_prefix = bytes.size() - prefix;
  if (header_length > after_prefix) {
    fail(source_name,
         fmt::format("truncated header: expected {} bytes, found {}", header_length, after_prefix));
  }
  const std::string_view header_text(reinterpret_cast<const char*>(bytes.data() + prefix), header_length);
  const HeaderFields header = npy::parse_header_dict(header_text, source_name);
  const DtypeInfo info = npy::parse_descr(header.descr, source_name);
  if (header.shape.empty()) fail(source_name, "0-D arrays are not supported");
  if (header.shape.size() > 2) {
    fail(source_name, fmt::format("{}-D arrays are not supported", header.shape.size()));
  }

  const std::string what = fmt::format("shape {} of {}", npy_shape_string(header.shape), header.descr);
  const auto count = npy::element_count(header.shape);
  if (!count || *count > std::numeric_limits<std::size_t>::max() / info.item_size) {
    fail(source_name, fmt::format("bad header: {} is too large (size overflows)", what));
  }
  const std::size_t needed = *count * info.item_size;
  const std::size_t found = after_prefix - header_length;
  if (found < needed) {
    fail(source_name, fmt::format("truncated data: {} needs {} bytes, found {}", what, needed, found));
  }
  if (found > needed) {
    fail(source_name,
         fmt::format("trailing bytes after the data: {} needs {} bytes, found {}", what, needed, found));
  }
  return decode_data(bytes.subspan(prefix + header_length), header, info, *count);
}

NpyArray read_npy(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(source, "cannot open file");
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) fail(source, fmt::format("cannot read file size: {}", error.message()));
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<std::uintmax_t>(in.gcount()) != size) {
    fail(source, fmt::format("read error: expected {} bytes, read {}", size, in.gcount()));
  }
  return parse_npy(bytes, source);
}

Eigen::MatrixXd npy_to_matrix(const NpyArray& array) {
  if (array.dtype == NpyDtype::kBytes)
    throw std::logic_error("npy_to_matrix: an S<n> array is not numeric");  // read_numeric_npy gives none
  const auto rows = static_cast<Eigen::Index>(array.rows());
  const auto cols = static_cast<Eigen::Index>(array.cols());
  if (static_cast<std::size_t>(rows * cols) != array.values.size()) {
    // parse_npy checks the values against the shape: only a hand-built array gets here.
    throw std::logic_error(fmt::format("npy_to_matrix: shape {} does not hold {} values",
                                       npy_shape_string(array.shape), array.values.size()));
  }
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(array.values.data(), rows, cols);
}

Eigen::VectorXd npy_column(const NpyArray& array, std::size_t col) {
  if (col >= array.cols()) {
    throw std::out_of_range(
        fmt::format("npy_column: column {} outside shape {}", col, npy_shape_string(array.shape)));
  }
  Eigen::VectorXd column(static_cast<Eigen::Index>(array.rows()));
  for (std::size_t r = 0; r < array.rows(); ++r) column[static_cast<Eigen::Index>(r)] = array.at(r, col);
  return column;
}

}  // namespace gnssguard