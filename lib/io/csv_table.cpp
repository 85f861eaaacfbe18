#include "lib/io/csv_table.h"

#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "lib/io/number_text.h"

namespace shotdyn {
namespace {

// Cells quoted in messages are cut to this many characters: a binary file or a
// run-away cell must still give a one-line message.
constexpr std::size_t kMaxQuotedCell = 40;

constexpr std::string_view kBlank = " \t\r";

std::string_view Trim(std::string_view s) {
  const auto first = s.find_first_not_of(kBlank);
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(kBlank);
  return s.substr(first, last - first + 1);
}

/// `text` in single quotes, shortened and with non-printable bytes as \xNN.
std::string QuotedCell(std::string_view text) {
  std::string out = "'";
  const std::size_t n = std::min(text.size(), kMaxQuotedCell);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    }
  }
  if (text.size() > n) out += "...";
  return out + "'";
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + QuotedCell(name);
  return text;
}

int ClampLine(long line) { return line > INT_MAX ? INT_MAX : static_cast<int>(line); }

[[noreturn]] void Fail(const std::string& source, long line, std::string message) {
  throw InputError(source, "", ClampLine(line), std::move(message));
}

std::vector<std::string_view> SplitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(Trim(line.substr(start)));
      return cells;
    }
    cells.push_back(Trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

/// The number in `cell` (already trimmed), or nothing when the cell is not exactly
/// one number; `out_of_range` tells a too-large or too-small magnitude apart.
std::optional<double> ParseNumber(std::string_view cell, bool& out_of_range) {
  out_of_range = false;
  std::string_view digits = cell;
  // from_chars takes a leading '-' but not '+'; accept "+1.5" but not "+-1" or "+".
  if (!digits.empty() && digits.front() == '+') {
    digits.remove_prefix(1);
    if (digits.empty() || digits.front() == '-' || digits.front() == '+') return std::nullopt;
  }
  if (digits.empty()) return std::nullopt;
  double value = 0.0;
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range && ptr == end) {
    out_of_range = true;
    return std::nullopt;
  }
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

bool LooksNumeric(std::string_view cell) {
  bool out_of_range = false;
  return ParseNumber(cell, out_of_range).has_value() || out_of_range;
}

/// A header name: trimmed, with one pair of enclosing double quotes removed.
std::string HeaderName(std::string_view cell) {
  if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"') cell = Trim(cell.substr(1, cell.size() - 2));
  return std::string(cell);
}

}  // namespace

std::optional<std::size_t> CsvTable::ColumnIndex(std::string_view name) const {
  for (std::size_t j = 0; j < header.size(); ++j)
    if (header[j] == name) return j;
  return std::nullopt;
}

const std::vector<double>& CsvTable::Column(std::string_view name) const {
  if (const auto j = ColumnIndex(name)) return columns[*j];
  Fail(source, header_line, "no column " + QuotedCell(name) + "; the header has " + JoinNames(header));
}

CsvTable ParseCsvTable(std::string_view text, const std::string& source_name, const CsvTableRules& rules) {
  CsvTable table;
  table.source = source_name;
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte-order mark

  const std::string expected_shape = "a header row of column names, then at least " + std::to_string(rules.min_rows) +
                                     " row" + (rules.min_rows == 1 ? "" : "s") + " of numbers";
  long line_number = 0;
  std::size_t position = 0;
  bool any_content = false;
  while (position < text.size()) {
    const std::size_t newline = text.find('\n', position);
    const std::size_t line_end = newline == std::string_view::npos ? text.size() : newline;
    const std::string_view raw = text.substr(position, line_end - position);
    position = line_end + 1;
    ++line_number;
    const std::string_view line = Trim(raw);
    if (line.empty()) continue;
    any_content = true;
    if (line.front() == '#') continue;

    const std::vector<std::string_view> cells = SplitCells(line);
    if (table.header.empty()) {
      table.header_line = ClampLine(line_number);
      bool all_numeric = true;
      for (std::string_view cell : cells) all_numeric = all_numeric && LooksNumeric(cell);
      if (all_numeric)
        Fail(source_name, line_number,
             "expected a header row of column names before the numbers, got " + QuotedCell(line));
      for (std::size_t j = 0; j < cells.size(); ++j) {
        std::string name = HeaderName(cells[j]);
        if (name.empty())
          Fail(source_name, line_number,
               "header column " + std::to_string(j + 1) + " has no name: expected a non-empty column name");
        for (const std::string& previous : table.header)
          if (previous == name)
            Fail(source_name, line_number, "column " + QuotedCell(name) + " appears twice in the header");
        table.header.push_back(std::move(name));
      }
      table.columns.resize(table.header.size());
      continue;
    }

    if (static_cast<long>(table.RowCount()) >= rules.max_rows)
      Fail(source_name, line_number,
           "more than " + std::to_string(rules.max_rows) + " data rows: expected at most " +
               std::to_string(rules.max_rows));
    if (cells.size() != table.header.size())
      Fail(source_name, line_number,
           "row has " + std::to_string(cells.size()) + " cell" + (cells.size() == 1 ? "" : "s") + ", expected " +
               std::to_string(table.header.size()) + " (one per header column: " + JoinNames(table.header) + ")");
    for (std::size_t j = 0; j < cells.size(); ++j) {
      const std::string column = "column " + QuotedCell(table.header[j]) + ": ";
      bool out_of_range = false;
      const std::optional<double> value = ParseNumber(cells[j], out_of_range);
      if (cells[j].empty()) Fail(source_name, line_number, column + "expected a number, got an empty cell");
      if (out_of_range)
        Fail(source_name, line_number, column + "expected a finite number, got " + QuotedCell(cells[j]) +
                                           " (outside the range of a double)");
      if (!value) Fail(source_name, line_number, column + "expected a number, got " + QuotedCell(cells[j]));
      if (!std::isfinite(*value))
        Fail(source_name, line_number, column + "expected a finite number, got " + QuotedCell(cells[j]) +
                                           " (NaN and infinity are not allowed)");
      if (j == 0 && rules.first_column_strictly_increasing && !table.columns[0].empty() &&
          !(*value > table.columns[0].back()))
        Fail(source_name, line_number,
             column + "expected strictly increasing values, got " + FormatDouble(*value) + " after " +
                 FormatDouble(table.columns[0].back()) + " (line " + std::to_string(table.row_lines.back()) + ")");
      table.columns[j].push_back(*value);
    }
    table.row_lines.push_back(ClampLine(line_number));
  }

  if (!any_content) Fail(source_name, 0, "the file is empty: expected " + expected_shape);
  if (table.header.empty()) Fail(source_name, 0, "the file has only comments: expected " + expected_shape);
  for (const std::string& required : rules.required_columns)
    if (!table.ColumnIndex(required))
      Fail(source_name, table.header_line,
           "no column " + QuotedCell(required) + " (required); the header has " + JoinNames(table.header));
  if (static_cast<long>(table.RowCount()) < rules.min_rows)
    Fail(source_name, 0,
         "has " + std::to_string(table.RowCount()) + " data row" + (table.RowCount() == 1 ? "" : "s") +
             ", expected at least " + std::to_string(rules.min_rows));
  return table;
}

CsvTable ReadCsvTable(const std::string& path, const CsvTableRules& rules) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) Fail(path, 0, "cannot read the CSV file: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, 0, "cannot open the CSV file: " + std::string(std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) Fail(path, 0, "cannot read the CSV file: " + std::string(std::strerror(errno)));
  return ParseCsvTable(text.str(), path, rules);
}

}  // namespace shotdyn
