// libFuzzer target for the CSV drive reader's parsers: any input must either parse into a table
// whose rows all have the header's cell count, or raise DataError; every cell must then either read
// as a finite number or a time, or raise DataError naming its row and column.
#include <cmath>
#include <cstdint>
#include <string_view>

#include "core/error.hpp"
#include "ingest/csv/csv_table.hpp"
#include "ingest/csv/csv_time.hpp"
#include "ingest/csv/csv_units.hpp"
#include "ingest/csv/sample_selection.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gnssguard::CsvTable table;
  try {
    table =
        gnssguard::parse_csv_table(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csv");
  } catch (const gnssguard::DataError&) {
    return 0;  // rejecting malformed input is the expected outcome
  }
  if (table.header.empty() || table.rows.size() != table.line_of_row.size()) __builtin_trap();
  for (std::size_t row = 0; row < table.rows.size(); ++row) {
    if (table.rows[row].size() != table.header.size()) __builtin_trap();
    if (row > 0 && table.line_of_row[row] <= table.line_of_row[row - 1]) __builtin_trap();
  }
  for (const std::string& header : table.header) (void)gnssguard::unit_in_header(header);
  if (table.rows.empty()) return 0;
  // The first column as a time stream, as ingest reads one.
  Eigen::VectorXd t(static_cast<Eigen::Index>(table.rows.size()));
  bool numeric = true;
  for (std::size_t row = 0; row < table.rows.size(); ++row) {
    for (std::size_t col = 0; col < table.header.size(); ++col) {
      try {
        const double value = table.number(row, col);
        if (!std::isfinite(value)) __builtin_trap();
        if (col == 0) t[static_cast<Eigen::Index>(row)] = value;
      } catch (const gnssguard::DataError&) {
        if (col == 0) numeric = false;
      }
      for (const auto format : {gnssguard::TimeFormat::wall_clock, gnssguard::TimeFormat::iso8601}) {
        if (const auto seconds = gnssguard::parse_utc_seconds(table.rows[row][col], format); seconds) {
          if (!std::isfinite(*seconds)) __builtin_trap();
        }
      }
    }
  }
  if (!numeric) return 0;
  for (const auto rule : {gnssguard::SampleRule::every_row, gnssguard::SampleRule::rate_hz,
                          gnssguard::SampleRule::grid_s, gnssguard::SampleRule::value_changed}) {
    gnssguard::SampleSelection selection;
    selection.rule = rule;
    const auto kept = gnssguard::select_samples(t, Eigen::MatrixXd::Zero(t.size(), 1), selection);
    for (std::size_t k = 0; k < kept.size(); ++k)
      if (kept[k] >= table.rows.size() || (k > 0 && kept[k] <= kept[k - 1])) __builtin_trap();
  }
  return 0;
}
