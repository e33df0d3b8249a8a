// A CSV file read as text cells under a header row, with errors that name the file, the row and
// the column (rows count from 1 at the header, as a spreadsheet shows them).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace gnssguard {

/// One CSV file: its header names and its data rows as text. Quoted cells ("a,b", "say ""hi""")
/// are unquoted; blank lines are skipped; a row with another cell count than the header is an error.
struct CsvTable {
  std::string file;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  ///< data rows, without the header
  std::vector<std::size_t> line_of_row;        ///< 1-based file line of each data row

  /// Index of the column named `name` (exact match); a missing column is a DataError naming the file,
  /// row 1 and the column.
  std::size_t column(std::string_view name) const;
  /// The cell as a number; anything else (empty, text, NaN, Inf) is a DataError naming file, row, column.
  double number(std::size_t row, std::size_t column) const;
  /// "<file>: row <line>, column "<name>"", the place every error message starts with.
  std::string place(std::size_t row, std::size_t column) const;
};

/// Parses CSV text; `file` names it in errors.
CsvTable parse_csv_table(std::string_view text, const std::string& file);

/// Reads and parses a CSV file; an unreadable or empty file is a DataError.
CsvTable read_csv_table(const std::filesystem::path& path);

}  // namespace gnssguard
