// Reader and writer of NumPy .npy files (format versions 1.0, 2.0, 3.0), the format of every
// comma2k19 stream. Format reference: numpy/lib/format.py and NEP 1 ("A simple file format for
// NumPy arrays").
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace gnssguard {

/// Element types the reader understands: <f8 <f4 <i8 <i4 |u1 |b1 |S<n> (any byte order).
enum class NpyDtype { kFloat64, kFloat32, kInt64, kInt32, kUInt8, kBool, kBytes };

/// A 1-D or 2-D array read from (or to be written to) a .npy file.
struct NpyArray {
  NpyDtype dtype = NpyDtype::kFloat64;
  std::vector<std::size_t> shape;    ///< 1-D {n} or 2-D {rows, cols}; 0-D and 3-D are errors
  std::vector<double> values;        ///< numeric data as double, row-major (C order) whatever the file
                                     ///< order; int64 beyond 2^53 loses precision; bool is 0 or 1
  std::vector<std::string> strings;  ///< for kBytes (S<n>), row-major, trailing NULs stripped
  std::size_t bytes_length = 0;      ///< n of S<n>

  std::size_t rows() const;  ///< shape[0] (0 for a default-constructed array)
  std::size_t cols() const;  ///< 1 for 1-D, shape[1] for 2-D
  /// Element (row, col) of a numeric array; throws std::out_of_range outside the shape.
  double at(std::size_t row, std::size_t col = 0) const;
};

/// Reads a .npy file. Throws DataError(path, "", reason) on a missing, truncated or malformed file
/// (bad magic, unsupported version or dtype, bad header dict, 0-D/3-D shape, short or long data).
NpyArray read_npy(const std::filesystem::path& path);

/// Parses the bytes of a .npy file; `source_name` is the file name used in error messages.
/// Never reads outside `bytes`; all size arithmetic is overflow-checked.
NpyArray parse_npy(std::span<const std::uint8_t> bytes, const std::string& source_name);

/// Serialises as numpy 1.24 `np.save` does: format 1.0, C order, little endian, header dict
/// "{'descr': ..., 'fortran_order': False, 'shape': (...), }" padded with spaces (numpy's 21-digit
/// growth room, then up to a multiple of 64 bytes) and ending in '\n'. Deterministic.
/// Throws DataError naming no file (write_npy names its path) when values/strings do not match the
/// shape or a value cannot be stored in the dtype (a fraction or out-of-range value in an integer or
/// bool array).
std::vector<std::uint8_t> serialize_npy(const NpyArray& array);

/// Writes `array` to `path` atomically (temporary file, then rename). Throws DataError(path, ...).
void write_npy(const std::filesystem::path& path, const NpyArray& array);

/// A kFloat64 array; throws DataError when the shape is not 1-D/2-D or does not hold values.size().
NpyArray make_npy_float64(std::vector<double> values, std::vector<std::size_t> shape);

/// A kBytes array whose bytes_length is the longest string (at least 1).
NpyArray make_npy_bytes(std::vector<std::string> strings, std::vector<std::size_t> shape);

/// The numpy dtype string the writer uses: "<f8", "<f4", "<i8", "<i4", "|u1", "|b1", "|S<n>".
std::string npy_descr(const NpyArray& array);

/// Python repr of a shape tuple: "(579, 6)", "(4974,)".
std::string npy_shape_string(const std::vector<std::size_t>& shape);

/// The numeric data as a rows x cols Eigen matrix (a 1-D array becomes one column).
Eigen::MatrixXd npy_to_matrix(const NpyArray& array);

/// Column `col` of a numeric array; throws std::out_of_range when col >= cols().
Eigen::VectorXd npy_column(const NpyArray& array, std::size_t col);

}  // namespace gnssguard
