// Reading CSV text into a table of cells, and turning cells into numbers with located errors.
#include "ingest/csv/csv_table.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace gnssguard {
namespace {

/// Splits one line into cells, undoing RFC 4180 quoting. A quote left open is a DataError.
std::vector<std::string> split_line(std::string_view line, const std::string& file, std::size_t line_number) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  if (quoted) throw DataError(file, "", fmt::format("row {}: a quoted cell is not closed", line_number));
  return cells;
}

}  // namespace

std::size_t CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw DataError(file, "", fmt::format("row 1: no column \"{}\" in the header", name));
}

std::string CsvTable::place(std::size_t row, std::size_t col) const {
  return fmt::format("row {}, column \"{}\"", line_of_row.at(row), header.at(col));
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  std::string_view cell = rows.at(row).at(col);
  while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
  while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t')) cell.remove_suffix(1);
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  if (cell.empty() || error != std::errc() || end != cell.data() + cell.size() || !std::isfinite(value)) {
    throw DataError(file, "",
                    fmt::format("{}: \"{}\" is not a finite number", place(row, col), rows[row][col]));
  }
  return value;
}

CsvTable parse_csv_table(std::string_view text, const std::string& file) {
  CsvTable table;
  table.file = file;
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF")
    text.remove_prefix(3);  // UTF-8 byte order mark
  std::size_t line_number = 0;
  bool have_header = false;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    std::vector<std::string> cells = split_line(line, file, line_number);
    if (!have_header) {
      if (line_number != 1) throw DataError(file, "", "row 1: the header row is blank");
      table.header = std::move(cells);
      have_header = true;
      continue;
    }
    if (cells.size() != table.header.size()) {
      throw DataError(
          file, "",
          fmt::format("row {}: {} cells, the header has {}", line_number, cells.size(), table.header.size()));
    }
    table.rows.push_back(std::move(cells));
    table.line_of_row.push_back(line_number);
  }
  if (!have_header) throw DataError(file, "", "empty file: no header row");
  return table;
}

CsvTable read_csv_table(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path.string(), "", "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_csv_table(text.str(), path.string());
}

}  // namespace gnssguard
