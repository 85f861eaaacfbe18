#pragma once
// Numeric tables from CSV files (pressure against time, bore profiles, ...): a
// header row of column names, then rows of numbers, read into named columns.
//
//   # base pressure of the 120 mm round      <- comment lines start with '#'
//   t_s, p_pa                                 <- header: names, unique, non-empty
//   0.0, 1e5
//   1e-4, 3.2e8                               <- spaces around cells are allowed
//
// Accepted: '#' comment lines and blank lines anywhere, spaces and tabs around
// cells, LF or CRLF line ends, a UTF-8 byte-order mark, header names in double
// quotes. Every cell must be one finite number in C syntax (std::from_chars,
// independent of the locale; a leading '+' is allowed). Anything else throws
// InputError naming the file, its line, the column and what was expected: an
// empty file, a missing header, a non-numeric, NaN, infinite or out-of-range
// cell, a row with the wrong number of cells, a missing required column, a first
// column that is not strictly increasing, too few or too many rows.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lib/io/input_error.h"

namespace shotdyn {

struct CsvTable {
  std::string source;                        ///< file name used in messages
  std::vector<std::string> header;           ///< column names, in file order
  std::vector<std::vector<double>> columns;  ///< columns[j][row], one per header name
  std::vector<int> row_lines;                ///< 1-based line in `source` of each data row
  int header_line = 0;                       ///< 1-based line of the header row

  [[nodiscard]] std::size_t RowCount() const { return row_lines.size(); }
  [[nodiscard]] std::optional<std::size_t> ColumnIndex(std::string_view name) const;
  /// The column called `name`; throws InputError (naming the file, the header line
  /// and the columns it has) when there is none.
  [[nodiscard]] const std::vector<double>& Column(std::string_view name) const;
};

struct CsvTableRules {
  std::vector<std::string> required_columns;     ///< names that must be in the header
  bool first_column_strictly_increasing = true;  ///< e.g. time or bore station
  int min_rows = 2;                              ///< data rows at least (2: a table to interpolate)
  long max_rows = 10'000'000;                    ///< data rows at most (bounds memory on absurd files)
};

/// Parses CSV text; `source_name` names it in messages and is stored in CsvTable::source.
/// Throws InputError for anything the rules above do not accept.
[[nodiscard]] CsvTable ParseCsvTable(std::string_view text, const std::string& source_name, const CsvTableRules& rules);

/// Reads and parses the CSV file at `path` (used as its name in messages). A missing,
/// unreadable or directory path throws InputError too.
[[nodiscard]] CsvTable ReadCsvTable(const std::string& path, const CsvTableRules& rules);

}  // namespace shotdyn
