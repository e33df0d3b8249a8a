// A matrix whose columns (and optionally rows) have names, as gnssguard's 2-D datasets carry them
// in their `names` attribute. The one place that finds a column by name: a missing column is a
// DataError naming the file and dataset it was read from.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace gnssguard {

class Hdf5Reader;

struct NamedMatrix {
  Eigen::MatrixXd values;
  std::vector<std::string> column_names;
  std::vector<std::string> row_names;  ///< empty, or one per row
  std::string file;                    ///< where it was read from, for errors
  std::string dataset;

  /// Index of the named column, or nullopt.
  std::optional<Eigen::Index> find_column(const std::string& name) const;
  /// Index of the named row, or nullopt.
  std::optional<Eigen::Index> find_row(const std::string& name) const;
  /// The named column's index; DataError "<file>: <dataset>: no column "<name>"" when absent.
  Eigen::Index column_index(const std::string& name) const;
  /// The named column.
  Eigen::VectorXd column(const std::string& name) const { return values.col(column_index(name)); }
  /// The value at (row, column) by name; nullopt when either is absent.
  std::optional<double> find(const std::string& row, const std::string& column) const;
};

/// A 2-D dataset with its `names` attribute (one per column, checked), and the row names from the
/// string dataset `rows_path` when given (one per row, checked).
NamedMatrix read_named_matrix(const Hdf5Reader& reader, const std::string& path,
                              const std::string& rows_path = "");

}  // namespace gnssguard
