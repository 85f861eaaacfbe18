#pragma once
// Internal to the case reader (lib/io/case_reader.cpp and lib/io/case/*.cpp), not installed:
// one TOML table with its dotted path and its allowed keys, whose accessors read a number,
// an integer, a string, an array or a choice and fail with an InputError naming the file, the
// dotted key, the line and what was expected (with a did-you-mean for a misspelt key or
// value); and the helpers every section reader shares (ranges and stations in messages,
// strictly increasing arrays, CSV tables given by path).

#include <toml++/toml.h>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "lib/io/csv_table.h"
#include "lib/io/input_error.h"

namespace shotdyn::case_reading {

namespace fs = std::filesystem;

inline constexpr long long kMaxElements = 100'000;  // per part, and over all parts
// history.csv gets one row per output: more than a million (~1 GB) is a typo, not a plan,
// and t_end / interval output times must fit in memory.
inline constexpr double kMaxOutputs = 1e6;
// Stations are compared with a part length that is a sum of section lengths,
// and 0.7 + 0.1 < 0.8 in binary floating point; a relative slack of 1e-9 (far
// below any meaningful station spacing) keeps such inputs valid.
inline constexpr double kStationTolerance = 1e-9;

using Check = std::function<bool(double)>;
inline const Check kAnyFinite = [](double) { return true; };
inline const Check kPositive = [](double v) { return v > 0.0; };
inline const Check kNonNegative = [](double v) { return v >= 0.0; };

// ---------------------------------------------------------------------------
// Text helpers

int LineOf(const toml::source_region& source);
int LineOf(const toml::node& node);

std::string Quoted(std::string_view text, char quote = '\'');
std::string JoinQuoted(const std::vector<std::string_view>& words, char quote = '\'');

/// What a node holds, for "got ..." in messages.
std::string Describe(const toml::node& node);

/// The candidate closest to `word`, if it is close enough to be a plausible typo:
/// one edit for words of up to 3 characters, two up to 8, three beyond.
std::optional<std::string_view> Closest(std::string_view word, const std::vector<std::string_view>& candidates);

[[noreturn]] void Fail(const std::string& file, std::string key, int line, std::string message);

/// The value of a number node (integers accepted), which must be finite and pass `ok`.
double NumberAt(const std::string& file, const toml::node& node, const std::string& key,
                std::string_view expectation, const Check& ok);

long long IntegerAt(const std::string& file, const toml::node& node, const std::string& key, long long lo,
                    long long hi, std::string_view expectation);

// ---------------------------------------------------------------------------
// Table: one TOML table with its dotted path and its set of allowed keys.

class Table {
 public:
  /// Fails at once on a key not in `allowed`, before any value is read, so a
  /// misspelt key is reported as such rather than as the correct key missing.
  Table(const std::string& file, const toml::table& table, std::string path, std::vector<std::string_view> allowed,
        int line)
      : file_(&file), table_(&table), path_(std::move(path)), line_(line) {
    for (auto&& [key, node] : table) {
      const std::string_view name = key.str();
      if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) continue;
      std::string message = "unknown key";
      if (const auto best = Closest(name, allowed)) {
        message += "; did you mean " + Quoted(*best) + "?";
      } else {
        message += "; expected one of " + JoinQuoted(allowed);
      }
      const int key_line = LineOf(key.source());
      case_reading::Fail(*file_, KeyPath(name), key_line > 0 ? key_line : LineOf(node), std::move(message));
    }
  }

  [[nodiscard]] const std::string& file() const { return *file_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] int line() const { return line_; }

  [[nodiscard]] std::string KeyPath(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  [[nodiscard]] const toml::node* Find(std::string_view key) const { return table_->get(key); }
  [[nodiscard]] bool Has(std::string_view key) const { return Find(key) != nullptr; }

  /// Fails at `key`, on its line when present, else on the table's line.
  [[noreturn]] void Fail(std::string_view key, std::string message) const {
    const toml::node* node = Find(key);
    case_reading::Fail(*file_, KeyPath(key), node != nullptr ? LineOf(*node) : line_, std::move(message));
  }
  [[noreturn]] void FailMissing(std::string_view key, std::string_view expectation) const {
    Fail(key, "missing required key; expected " + std::string(expectation));
  }
  /// Fails at element `index` of the array `key`.
  [[noreturn]] void FailElement(std::string_view key, std::size_t index, std::string message) const {
    const toml::array* array = Find(key)->as_array();
    case_reading::Fail(*file_, KeyPath(key) + "[" + std::to_string(index) + "]", LineOf(*array->get(index)),
                  std::move(message));
  }
  /// Fails if `key` is present: it does not apply given `reason`.
  void Reject(std::string_view key, std::string_view reason) const {
    if (Has(key)) Fail(key, "not used " + std::string(reason));
  }

  [[nodiscard]] std::optional<double> OptionalNumber(std::string_view key, std::string_view expectation,
                                                     const Check& ok) const {
    const toml::node* node = Find(key);
    if (node == nullptr) return std::nullopt;
    return NumberAt(*file_, *node, KeyPath(key), expectation, ok);
  }
  [[nodiscard]] double Number(std::string_view key, std::string_view expectation, const Check& ok) const {
    const auto value = OptionalNumber(key, expectation, ok);
    if (!value) FailMissing(key, expectation);
    return *value;
  }
  [[nodiscard]] double NumberOr(std::string_view key, double fallback, std::string_view expectation,
                                const Check& ok) const {
    return OptionalNumber(key, expectation, ok).value_or(fallback);
  }

  [[nodiscard]] std::optional<long long> OptionalInteger(std::string_view key, long long lo, long long hi,
                                                         std::string_view expectation) const {
    const toml::node* node = Find(key);
    if (node == nullptr) return std::nullopt;
    return IntegerAt(*file_, *node, KeyPath(key), lo, hi, expectation);
  }
  [[nodiscard]] long long Integer(std::string_view key, long long lo, long long hi,
                                  std::string_view expectation) const {
    const auto value = OptionalInteger(key, lo, hi, expectation);
    if (!value) FailMissing(key, expectation);
    return *value;
  }

  [[nodiscard]] std::optional<std::string> OptionalString(std::string_view key, std::string_view expectation) const {
    const toml::node* node = Find(key);
    if (node == nullptr) return std::nullopt;
    const auto* text = node->as_string();
    if (text == nullptr) Fail(key, "expected " + std::string(expectation) + ", got " + Describe(*node));
    return text->get();
  }

  [[nodiscard]] std::optional<bool> OptionalBool(std::string_view key) const {
    const toml::node* node = Find(key);
    if (node == nullptr) return std::nullopt;
    const auto* flag = node->as_boolean();
    if (flag == nullptr) Fail(key, "expected true or false, got " + Describe(*node));
    return flag->get();
  }

  /// An array of finite numbers, each passing `ok`; `count` fixes its length.
  [[nodiscard]] std::optional<std::vector<double>> OptionalNumbers(std::string_view key,
                                                                   std::string_view element_expectation,
                                                                   const Check& ok,
                                                                   std::optional<std::size_t> count = {}) const {
    const toml::node* node = Find(key);
    if (node == nullptr) return std::nullopt;
    const std::string expectation = ArrayExpectation(element_expectation, count);
    const toml::array* array = node->as_array();
    if (array == nullptr) Fail(key, "expected " + expectation + ", got " + Describe(*node));
    if (count && array->size() != *count) {
      Fail(key, "expected " + expectation + ", got " + std::to_string(array->size()) + " values");
    }
    std::vector<double> values;
    values.reserve(array->size());
    for (std::size_t i = 0; i < array->size(); ++i) {
      values.push_back(NumberAt(*file_, *array->get(i), KeyPath(key) + "[" + std::to_string(i) + "]",
                                element_expectation, ok));
    }
    return values;
  }
  [[nodiscard]] std::vector<double> Numbers(std::string_view key, std::string_view element_expectation,
                                            const Check& ok, std::optional<std::size_t> count = {}) const {
    auto values = OptionalNumbers(key, element_expectation, ok, count);
    if (!values) FailMissing(key, ArrayExpectation(element_expectation, count));
    return std::move(*values);
  }

  [[nodiscard]] std::optional<Table> OptionalTable(std::string_view key, std::vector<std::string_view> allowed) const {
    const toml::node* node = Find(key);
    if (node == nullptr) return std::nullopt;
    const toml::table* table = node->as_table();
    if (table == nullptr) Fail(key, "expected a table [" + key_hint(key) + "], got " + Describe(*node));
    return Table(*file_, *table, KeyPath(key), std::move(allowed), LineOf(*table));
  }
  /// The sub-table `key`, or an empty one (so its required keys are reported missing by name).
  [[nodiscard]] Table TableOrEmpty(std::string_view key, std::vector<std::string_view> allowed) const {
    if (auto table = OptionalTable(key, allowed)) return std::move(*table);
    static const toml::table kEmpty;
    return Table(*file_, kEmpty, KeyPath(key), std::move(allowed), line_);
  }
  /// The array of tables `key` ([[key]] in the file); empty when absent.
  [[nodiscard]] std::vector<Table> Tables(std::string_view key, const std::vector<std::string_view>& allowed) const {
    std::vector<Table> tables;
    const toml::node* node = Find(key);
    if (node == nullptr) return tables;
    const toml::array* array = node->as_array();
    if (array != nullptr && array->empty()) return tables;
    if (array == nullptr || !array->is_array_of_tables()) {
      Fail(key, "expected an array of tables [[" + key_hint(key) + "]], got " + Describe(*node));
    }
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::table& table = *array->get(i)->as_table();
      tables.emplace_back(*file_, table, KeyPath(key) + "[" + std::to_string(i) + "]", allowed, LineOf(table));
    }
    return tables;
  }

  /// A string naming one of `values`; `fallback` when absent (required when no fallback).
  template <class Enum>
  [[nodiscard]] Enum Choice(std::string_view key, const std::vector<std::pair<std::string_view, Enum>>& values,
                            std::optional<Enum> fallback) const {
    std::vector<std::string_view> names;
    for (const auto& entry : values) names.push_back(entry.first);
    const std::string expectation = "one of " + JoinQuoted(names, '"');
    const auto text = OptionalString(key, expectation);
    if (!text) {
      if (!fallback) FailMissing(key, expectation);
      return *fallback;
    }
    for (const auto& entry : values) {
      if (entry.first == *text) return entry.second;
    }
    std::string message = "expected " + expectation + ", got " + Quoted(*text, '"');
    if (const auto best = Closest(*text, names)) message += "; did you mean " + Quoted(*best, '"') + "?";
    Fail(key, std::move(message));
  }

 private:
  // "an array of 3 numbers ([fx, fy, fz] in N)"
  [[nodiscard]] static std::string ArrayExpectation(std::string_view element_expectation,
                                                    std::optional<std::size_t> count) {
    return "an array of " + (count ? std::to_string(*count) + " " : std::string()) + "numbers (" +
           std::string(element_expectation) + ")";
  }

  // "part.section" for the key "section" of "part[0]": the table's name as written in a header.
  [[nodiscard]] std::string key_hint(std::string_view key) const {
    std::string hint;
    bool in_index = false;
    for (char c : KeyPath(key)) {
      if (c == '[' || c == ']') {
        in_index = c == '[';
      } else if (!in_index) {
        hint += c;
      }
    }
    return hint;
  }

  const std::string* file_;
  const toml::table* table_;
  std::string path_;
  int line_;
};

// ---------------------------------------------------------------------------
// Shared by the section readers

std::string Range(double lo, double hi, char open, char close);

/// A position in G to 12 significant digits: base_x + length is often 0.30000000000000004,
/// which says nothing more to the reader of a message than 0.3.
std::string Station(double x_m);
std::string StationRange(double lo, double hi, char open, char close);

void RequireStrictlyIncreasing(const Table& t, std::string_view key, const std::vector<double>& values,
                               std::string_view what);

/// The CSV path at `key`, resolved against the case file's folder; nothing when the key is absent.
std::optional<std::string> OptionalCsvPath(const Table& t, std::string_view key, const fs::path& case_dir);

/// Reads the CSV at `path` (given at `key`) with the named columns required. A CSV
/// error is reported at the key, with the CSV's own file, line and column after it:
/// "case.toml:12: key 'pressure.table': pressure.csv:7: column 'p': ...".
CsvTable ReadCsvAt(const Table& t, std::string_view key, const std::string& path,
                   const std::vector<std::string>& columns);

[[noreturn]] void FailCsvCell(const Table& t, std::string_view key, const CsvTable& csv, std::size_t row,
                              std::string_view column, const std::string& message);

void RequireIncreasingColumn(const Table& t, std::string_view key, const CsvTable& csv, std::string_view column);

}  // namespace shotdyn::case_reading
