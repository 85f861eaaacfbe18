// Fuzz target: ParseCsvTable on arbitrary bytes. The first byte chooses the rules
// (monotonic first column or not, minimum rows 0..3, a required column or not), the
// rest is the CSV text. Any input either parses into a consistent table (one column
// per header name, every column as long as the row list, every value finite, the
// first column strictly increasing when asked) or throws InputError.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "lib/io/csv_table.h"

namespace {

void Require(bool condition) {
  if (!condition) std::abort();  // libFuzzer reports it as a crash, with the input
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t selector = data[0];
  shotdyn::CsvTableRules rules;
  rules.first_column_strictly_increasing = (selector & 1) != 0;
  rules.min_rows = (selector >> 1) & 3;
  if ((selector & 8) != 0) rules.required_columns = {"t"};
  rules.max_rows = 100'000;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const shotdyn::CsvTable table = shotdyn::ParseCsvTable(text, "fuzz.csv", rules);
    Require(!table.header.empty());
    Require(table.columns.size() == table.header.size());
    Require(static_cast<long>(table.RowCount()) >= rules.min_rows);
    int previous_line = table.header_line;
    for (int line : table.row_lines) {
      Require(line > previous_line);
      previous_line = line;
    }
    for (const auto& column : table.columns) {
      Require(column.size() == table.RowCount());
      for (double v : column) Require(std::isfinite(v));
    }
    if (rules.first_column_strictly_increasing)
      for (std::size_t i = 1; i < table.RowCount(); ++i) Require(table.columns[0][i] > table.columns[0][i - 1]);
    // Every required column is there (Column throws for a missing one) with one value per row.
    for (const auto& name : rules.required_columns) Require(table.Column(name).size() == table.RowCount());
  } catch (const shotdyn::InputError&) {
    // the expected answer to bad input
  }
  return 0;
}
