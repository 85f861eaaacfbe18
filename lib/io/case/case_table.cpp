#include "lib/io/case/case_table.h"

#include <cmath>
#include <cstdio>

#include "lib/io/number_text.h"

namespace shotdyn::case_reading {

// ---------------------------------------------------------------------------
// Text helpers

int LineOf(const toml::source_region& source) { return static_cast<int>(source.begin.line); }
int LineOf(const toml::node& node) { return LineOf(node.source()); }

std::string Quoted(std::string_view text, char quote) {
  return std::string(1, quote) + std::string(text) + std::string(1, quote);
}

std::string JoinQuoted(const std::vector<std::string_view>& words, char quote) {
  std::string text;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) text += ", ";
    text += Quoted(words[i], quote);
  }
  return text;
}

std::string Describe(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string: return "a string " + Quoted(node.as_string()->get(), '"');
    case toml::node_type::integer: return std::to_string(node.as_integer()->get());
    case toml::node_type::floating_point: return FormatDouble(node.as_floating_point()->get());
    case toml::node_type::boolean: return node.as_boolean()->get() ? "a boolean (true)" : "a boolean (false)";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time: return "a date/time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

namespace {

/// Optimal-string-alignment distance: Levenshtein plus adjacent transpositions,
/// so "lenght" is one edit from "length".
std::size_t EditDistance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

}  // namespace

std::optional<std::string_view> Closest(std::string_view word, const std::vector<std::string_view>& candidates) {
  const std::size_t limit = word.size() <= 3 ? 1 : word.size() <= 8 ? 2 : 3;
  std::optional<std::string_view> best;
  std::size_t best_distance = limit + 1;
  for (std::string_view candidate : candidates) {
    const std::size_t distance = EditDistance(word, candidate);
    if (distance < best_distance) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

[[noreturn]] void Fail(const std::string& file, std::string key, int line, std::string message) {
  throw InputError(file, std::move(key), line, std::move(message));
}

double NumberAt(const std::string& file, const toml::node& node, const std::string& key,
                std::string_view expectation, const Check& ok) {
  double value = 0.0;
  if (const auto* integer = node.as_integer()) {
    value = static_cast<double>(integer->get());
  } else if (const auto* floating = node.as_floating_point()) {
    value = floating->get();
  } else {
    Fail(file, key, LineOf(node), "expected " + std::string(expectation) + ", got " + Describe(node));
  }
  if (!std::isfinite(value)) {
    Fail(file, key, LineOf(node),
         "expected " + std::string(expectation) + ", got " + Describe(node) + " (NaN and infinity are not allowed)");
  }
  if (!ok(value)) Fail(file, key, LineOf(node), "expected " + std::string(expectation) + ", got " + Describe(node));
  return value;
}

long long IntegerAt(const std::string& file, const toml::node& node, const std::string& key, long long lo,
                    long long hi, std::string_view expectation) {
  const auto* integer = node.as_integer();
  if (integer == nullptr || integer->get() < lo || integer->get() > hi) {
    Fail(file, key, LineOf(node), "expected " + std::string(expectation) + ", got " + Describe(node));
  }
  return integer->get();
}

// ---------------------------------------------------------------------------
// Shared by the section readers

std::string Range(double lo, double hi, char open, char close) {
  return std::string(1, open) + FormatDouble(lo) + ", " + FormatDouble(hi) + std::string(1, close);
}

std::string Station(double x_m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", x_m);
  return text;
}

std::string StationRange(double lo, double hi, char open, char close) {
  return std::string(1, open) + Station(lo) + ", " + Station(hi) + std::string(1, close);
}

void RequireStrictlyIncreasing(const Table& t, std::string_view key, const std::vector<double>& values,
                               std::string_view what) {
  for (std::size_t i = 1; i < values.size(); ++i) {
    if (!(values[i] > values[i - 1])) {
      t.FailElement(key, i, "expected strictly increasing " + std::string(what) + ", got " + FormatDouble(values[i]) +
                                " after " + FormatDouble(values[i - 1]));
    }
  }
}

// ---------------------------------------------------------------------------
// Bore, rifling, loads, bands, interfaces

namespace {

/// `text` (a path written in the case) resolved against the case file's folder.
std::string ResolvePath(const fs::path& case_dir, const std::string& text) {
  fs::path path(text);
  if (path.is_relative() && !case_dir.empty()) path = case_dir / path;
  return path.lexically_normal().string();
}

}  // namespace

std::optional<std::string> OptionalCsvPath(const Table& t, std::string_view key, const fs::path& case_dir) {
  const char* const kExpectation = "a non-empty string (path of a CSV file, relative to the case file's folder)";
  const auto text = t.OptionalString(key, kExpectation);
  if (!text) return std::nullopt;
  if (text->empty()) t.Fail(key, std::string("expected ") + kExpectation + ", got an empty string");
  return ResolvePath(case_dir, *text);
}

CsvTable ReadCsvAt(const Table& t, std::string_view key, const std::string& path,
                   const std::vector<std::string>& columns) {
  CsvTableRules rules;
  rules.required_columns = columns;
  // The independent column is checked by name (RequireIncreasingColumn), whatever its position.
  rules.first_column_strictly_increasing = false;
  try {
    return ReadCsvTable(path, rules);
  } catch (const InputError& error) {
    t.Fail(key, error.what());
  }
}

[[noreturn]] void FailCsvCell(const Table& t, std::string_view key, const CsvTable& csv, std::size_t row,
                              std::string_view column, const std::string& message) {
  t.Fail(key, InputError(csv.source, "", csv.row_lines[row], "column " + Quoted(column) + ": " + message).what());
}

void RequireIncreasingColumn(const Table& t, std::string_view key, const CsvTable& csv, std::string_view column) {
  const std::vector<double>& values = csv.Column(column);
  for (std::size_t i = 1; i < values.size(); ++i) {
    if (!(values[i] > values[i - 1])) {
      FailCsvCell(t, key, csv, i, column,
                  "expected strictly increasing values, got " + FormatDouble(values[i]) + " after " +
                      FormatDouble(values[i - 1]) + " (line " + std::to_string(csv.row_lines[i - 1]) + ")");
    }
  }
}

}  // namespace shotdyn::case_reading
