// Named columns and rows of a matrix, and reading one from HDF5.
#include "schema/named_matrix.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.hpp"
#include "io/hdf5_reader.hpp"

namespace gnssguard {
namespace {

std::optional<Eigen::Index> index_of(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return std::nullopt;
  return static_cast<Eigen::Index>(it - names.begin());
}

}  // namespace

std::optional<Eigen::Index> NamedMatrix::find_column(const std::string& name) const {
  const auto index = index_of(column_names, name);
  return index && *index < values.cols() ? index : std::nullopt;
}

std::optional<Eigen::Index> NamedMatrix::find_row(const std::string& name) const {
  const auto index = index_of(row_names, name);
  return index && *index < values.rows() ? index : std::nullopt;
}

Eigen::Index NamedMatrix::column_index(const std::string& name) const {
  if (const auto index = find_column(name)) return *index;
  throw DataError(file, dataset, fmt::format("no column \"{}\" (attr names)", name));
}

std::optional<double> NamedMatrix::find(const std::string& row, const std::string& column) const {
  const auto row_index = find_row(row);
  const auto column_index = find_column(column);
  if (!row_index || !column_index) return std::nullopt;
  return values(*row_index, *column_index);
}

NamedMatrix read_named_matrix(const Hdf5Reader& reader, const std::string& path,
                              const std::string& rows_path) {
  NamedMatrix matrix;
  matrix.file = reader.path().string();
  matrix.dataset = path;
  matrix.values = reader.read_matrix(path);
  matrix.column_names = reader.strings_attribute(path, "names");
  if (static_cast<Eigen::Index>(matrix.column_names.size()) != matrix.values.cols()) {
    throw DataError(matrix.file, path,
                    fmt::format("names attribute has {} entries, dataset has {} columns",
                                matrix.column_names.size(), matrix.values.cols()));
  }
  if (!rows_path.empty()) {
    matrix.row_names = reader.read_strings(rows_path);
    if (static_cast<Eigen::Index>(matrix.row_names.size()) != matrix.values.rows()) {
      throw DataError(matrix.file, rows_path,
                      fmt::format("{} row names for {} rows", matrix.row_names.size(), matrix.values.rows()));
    }
  }
  return matrix;
}

}  // namespace gnssguard
