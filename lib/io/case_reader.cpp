#include "lib/io/case_reader.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <utility>

#include "lib/io/csv_table.h"
#include "lib/io/number_text.h"
#include "lib/io/toml_overrides.h"

namespace shotdyn {
namespace {

constexpr long long kMaxElements = 100'000;  // per part, and over all parts
// history.csv gets one row per output: more than a million (~1 GB) is a typo, not a plan,
// and t_end / interval output times must fit in memory.
constexpr double kMaxOutputs = 1e6;
// Stations are compared with a part length that is a sum of section lengths,
// and 0.7 + 0.1 < 0.8 in binary floating point; a relative slack of 1e-9 (far
// below any meaningful station spacing) keeps such inputs valid.
constexpr double kStationTolerance = 1e-9;

using Check = std::function<bool(double)>;
const Check kAnyFinite = [](double) { return true; };
const Check kPositive = [](double v) { return v > 0.0; };
const Check kNonNegative = [](double v) { return v >= 0.0; };

// ---------------------------------------------------------------------------
// Text helpers

int LineOf(const toml::source_region& source) { return static_cast<int>(source.begin.line); }
int LineOf(const toml::node& node) { return LineOf(node.source()); }

std::string Quoted(std::string_view text, char quote = '\'') {
  return std::string(1, quote) + std::string(text) + std::string(1, quote);
}

std::string JoinQuoted(const std::vector<std::string_view>& words, char quote = '\'') {
  std::string text;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) text += ", ";
    text += Quoted(words[i], quote);
  }
  return text;
}

/// What a node holds, for "got ..." in messages.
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

/// The candidate closest to `word`, if it is close enough to be a plausible typo:
/// one edit for words of up to 3 characters, two up to 8, three beyond.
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

/// The value of a number node (integers accepted), which must be finite and pass `ok`.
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
      shotdyn::Fail(*file_, KeyPath(name), key_line > 0 ? key_line : LineOf(node), std::move(message));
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
    shotdyn::Fail(*file_, KeyPath(key), node != nullptr ? LineOf(*node) : line_, std::move(message));
  }
  [[noreturn]] void FailMissing(std::string_view key, std::string_view expectation) const {
    Fail(key, "missing required key; expected " + std::string(expectation));
  }
  /// Fails at element `index` of the array `key`.
  [[noreturn]] void FailElement(std::string_view key, std::size_t index, std::string message) const {
    const toml::array* array = Find(key)->as_array();
    shotdyn::Fail(*file_, KeyPath(key) + "[" + std::to_string(index) + "]", LineOf(*array->get(index)),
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
// The case

const std::vector<std::string_view> kNodeRefKeys = {"part", "node", "x"};

std::vector<std::string_view> NodeRefKeysPlus(std::initializer_list<std::string_view> more) {
  std::vector<std::string_view> keys = kNodeRefKeys;
  keys.insert(keys.end(), more.begin(), more.end());
  return keys;
}

std::vector<std::string_view> PartNames(const std::vector<PartSpec>& parts) {
  std::vector<std::string_view> names;
  for (const PartSpec& part : parts) names.emplace_back(part.name);
  return names;
}

std::string Range(double lo, double hi, char open, char close) {
  return std::string(1, open) + FormatDouble(lo) + ", " + FormatDouble(hi) + std::string(1, close);
}

/// A position in G to 12 significant digits: base_x + length is often 0.30000000000000004,
/// which says nothing more to the reader of a message than 0.3.
std::string Station(double x_m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", x_m);
  return text;
}

std::string StationRange(double lo, double hi, char open, char close) {
  return std::string(1, open) + Station(lo) + ", " + Station(hi) + std::string(1, close);
}

/// The part called `name`, given at `key`; fails with a did-you-mean when there is none.
const PartSpec& PartCalled(const Table& t, std::string_view key, const std::string& name,
                           const std::vector<PartSpec>& parts) {
  const auto found = std::find_if(parts.begin(), parts.end(), [&](const PartSpec& p) { return p.name == name; });
  if (found != parts.end()) return *found;
  const std::vector<std::string_view> names = PartNames(parts);
  std::string message = "no part named " + Quoted(name, '"');
  if (const auto best = Closest(name, names)) message += "; did you mean " + Quoted(*best, '"') + "?";
  message += " (parts: " + JoinQuoted(names, '"') + ")";
  t.Fail(key, std::move(message));
}

/// The part named at `key`, the first part when the key is absent.
const PartSpec& PartOrFirst(const Table& t, std::string_view key, const std::vector<PartSpec>& parts) {
  const auto name = t.OptionalString(key, "the name of a part");
  return name ? PartCalled(t, key, *name, parts) : parts.front();
}

/// The part named at `key`, which is required.
const PartSpec& RequiredPart(const Table& t, std::string_view key, const std::vector<PartSpec>& parts) {
  const std::string expectation = "the name of one of the parts " + JoinQuoted(PartNames(parts), '"');
  const auto name = t.OptionalString(key, expectation);
  if (!name) t.FailMissing(key, expectation);
  return PartCalled(t, key, *name, parts);
}

NodeRef ReadNodeRef(const Table& t, const std::vector<PartSpec>& parts) {
  const std::vector<std::string_view> names = PartNames(parts);
  const PartSpec* part = nullptr;
  if (const auto name = t.OptionalString("part", "the name of a part")) {
    part = &PartCalled(t, "part", *name, parts);
  } else if (parts.size() == 1) {
    part = &parts.front();
  } else {
    t.FailMissing("part", "the name of one of the parts " + JoinQuoted(names, '"') +
                              " (required when the case has several parts)");
  }

  NodeRef ref;
  ref.part = part->name;
  const double length_m = PartLength(*part);
  const std::string of_part = " of part " + Quoted(part->name, '"');
  const std::string node_expectation = "a node index in 0.." + std::to_string(part->elements) + of_part;
  const std::string x_expectation = "a station in " + Range(0.0, length_m, '[', ']') + " m along part " +
                                    Quoted(part->name, '"');
  const bool has_node = t.Has("node");
  const bool has_x = t.Has("x");
  if (has_node && has_x) t.Fail("x", "give either 'node' or 'x', not both");
  if (!has_node && !has_x) t.FailMissing("node", "'node' (" + node_expectation + ") or 'x' (" + x_expectation + ")");
  if (has_node) {
    ref.node = static_cast<int>(t.Integer("node", 0, part->elements, node_expectation));
  } else {
    const double slack = kStationTolerance * length_m;
    const double x_m =
        t.Number("x", x_expectation, [&](double v) { return v >= -slack && v <= length_m + slack; });
    ref.x_m = x_m;  // resolved to a node by the model, which meshes a node there
  }
  return ref;
}

MaterialSpec ReadMaterial(const Table& t) {
  MaterialSpec m;
  m.youngs_modulus_pa = t.Number("E", "a positive number [Pa]", kPositive);
  m.density_kg_m3 = t.Number("rho", "a positive number [kg/m^3]", kPositive);
  const bool has_nu = t.Has("nu");
  const bool has_g = t.Has("G");
  if (has_nu && has_g) t.Fail("G", "give either 'nu' (Poisson's ratio) or 'G' (shear modulus [Pa]), not both");
  if (!has_nu && !has_g) {
    t.FailMissing("nu", "either 'nu' (Poisson's ratio, in (-1, 0.5)) or 'G' (shear modulus, a positive number [Pa])");
  }
  if (has_nu) {
    const double nu = t.Number("nu", "a number in (-1, 0.5) (Poisson's ratio)",
                               [](double v) { return v > -1.0 && v < 0.5; });
    m.shear_modulus_pa = m.youngs_modulus_pa / (2.0 * (1.0 + nu));
  } else {
    m.shear_modulus_pa = t.Number("G", "a positive number [Pa]", kPositive);
  }
  return m;
}

SectionSpec ReadSection(const Table& t) {
  SectionSpec s;
  s.length_m = t.Number("length", "a positive number [m]", kPositive);
  s.outer_diameter_m = t.Number("outer_diameter", "a positive number [m]", kPositive);
  s.inner_diameter_m = t.NumberOr("inner_diameter", 0.0,
                                  "a number in " + Range(0.0, s.outer_diameter_m, '[', ')') +
                                      " [m] (0 up to, not including, outer_diameter)",
                                  [&](double v) { return v >= 0.0 && v < s.outer_diameter_m; });
  return s;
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

BowSpec ReadBow(const Table& t, const PartSpec& part) {
  BowSpec bow;
  bow.shape = t.Choice<BowSpec::Shape>(
      "shape",
      {{"none", BowSpec::Shape::kNone}, {"half-sine", BowSpec::Shape::kHalfSine}, {"table", BowSpec::Shape::kTable}},
      std::nullopt);
  const char* const kHalfSineOnly = "unless shape = \"half-sine\"";
  const char* const kTableOnly = "unless shape = \"table\"";
  switch (bow.shape) {
    case BowSpec::Shape::kNone:
      for (auto key : {"amplitude_y", "amplitude_z"}) t.Reject(key, kHalfSineOnly);
      for (auto key : {"x", "y", "z"}) t.Reject(key, kTableOnly);
      break;
    case BowSpec::Shape::kHalfSine:
      for (auto key : {"x", "y", "z"}) t.Reject(key, kTableOnly);
      bow.amplitude_y_m = t.NumberOr("amplitude_y", 0.0, "a finite number [m]", kAnyFinite);
      bow.amplitude_z_m = t.NumberOr("amplitude_z", 0.0, "a finite number [m]", kAnyFinite);
      break;
    case BowSpec::Shape::kTable: {
      for (auto key : {"amplitude_y", "amplitude_z"}) t.Reject(key, kHalfSineOnly);
      bow.table_x_m = t.Numbers("x", "stations [m]", kAnyFinite);
      const std::size_t n = bow.table_x_m.size();
      if (n < 2) t.Fail("x", "expected at least 2 stations, got " + std::to_string(n));
      for (const auto& [key, column] : {std::pair{"y", &bow.table_y_m}, std::pair{"z", &bow.table_z_m}}) {
        *column = t.OptionalNumbers(key, "offsets [m]", kAnyFinite).value_or(std::vector<double>(n, 0.0));
        if (column->size() != n) {
          t.Fail(key, "expected " + std::to_string(n) + " offsets (one per station in 'x'), got " +
                          std::to_string(column->size()));
        }
      }
      RequireStrictlyIncreasing(t, "x", bow.table_x_m, "stations");
      const double length_m = PartLength(part);
      const double slack = kStationTolerance * length_m;
      const std::string cover = "expected the stations to cover " + Range(0.0, length_m, '[', ']') +
                                " m (the length of part " + Quoted(part.name, '"') + "), ";
      if (bow.table_x_m.front() > slack) t.FailElement("x", 0, cover + "got a first station " + FormatDouble(bow.table_x_m.front()));
      if (bow.table_x_m.back() < length_m - slack) {
        t.FailElement("x", n - 1, cover + "got a last station " + FormatDouble(bow.table_x_m.back()));
      }
      break;
    }
  }
  return bow;
}

PartSpec ReadPart(const Table& t) {
  PartSpec p;
  const auto name = t.OptionalString("name", "a non-empty string (the part's name)");
  if (!name) t.FailMissing("name", "a non-empty string (the part's name)");
  if (name->empty()) t.Fail("name", "expected a non-empty string (the part's name), got an empty string");
  p.name = *name;
  p.model = t.Choice<PartSpec::Model>(
      "model", {{"flexible", PartSpec::Model::kFlexible}, {"rigid", PartSpec::Model::kRigid}},
      PartSpec::Model::kFlexible);
  p.elements = static_cast<int>(t.Integer("elements", 1, kMaxElements,
                                          "an integer in 1.." + std::to_string(kMaxElements) + " (number of elements)"));
  p.base_x_m = t.NumberOr("base_x", 0.0, "a finite number [m]", kAnyFinite);
  p.material = ReadMaterial(t.TableOrEmpty("material", {"E", "nu", "G", "rho"}));
  for (const Table& section : t.Tables("section", {"length", "outer_diameter", "inner_diameter"})) {
    p.sections.push_back(ReadSection(section));
  }
  if (p.sections.empty()) t.FailMissing("section", "at least one [[part.section]] table");
  // Every section change falls on a node, so each section needs at least one element.
  if (p.elements < static_cast<int>(p.sections.size()))
    t.Fail("elements", "expected at least one element per section (" + std::to_string(p.sections.size()) +
                           " sections), got " + std::to_string(p.elements));
  if (const auto bow = t.OptionalTable("bow", {"shape", "amplitude_y", "amplitude_z", "x", "y", "z"})) {
    p.bow = ReadBow(*bow, p);
  }
  if (const auto damping = t.OptionalTable("damping", {"nodal_linear", "nodal_angular", "stiffness_proportional"})) {
    p.damping.nodal_linear_per_s = damping->NumberOr("nodal_linear", 0.0, "a non-negative number [1/s]", kNonNegative);
    p.damping.nodal_angular_per_s = damping->NumberOr("nodal_angular", 0.0, "a non-negative number [1/s]", kNonNegative);
    p.damping.stiffness_proportional_s =
        damping->NumberOr("stiffness_proportional", 0.0, "a non-negative number [s]", kNonNegative);
  }
  return p;
}

SolverOptions ReadSolverOptions(const Table& t) {
  SolverOptions o;
  o.rtol = t.NumberOr("rtol", o.rtol, "a number in (0, 1)", [](double v) { return v > 0.0 && v < 1.0; });
  o.atol_position_m = t.NumberOr("atol_position", o.atol_position_m, "a positive number [m]", kPositive);
  o.atol_velocity_m_s = t.NumberOr("atol_velocity", o.atol_velocity_m_s, "a positive number [m/s]", kPositive);
  o.atol_orientation =
      t.NumberOr("atol_orientation", o.atol_orientation, "a positive number (quaternion components)", kPositive);
  o.atol_angular_velocity_rad_s =
      t.NumberOr("atol_angular_velocity", o.atol_angular_velocity_rad_s, "a positive number [rad/s]", kPositive);
  o.max_order = static_cast<int>(t.OptionalInteger("max_order", 1, 5, "an integer in 1..5").value_or(o.max_order));
  o.max_steps = static_cast<long>(
      t.OptionalInteger("max_steps", 1, std::numeric_limits<long>::max(), "a positive integer").value_or(o.max_steps));
  o.initial_step_s =
      t.NumberOr("initial_step", o.initial_step_s, "a non-negative number [s] (0 = the solver's choice)", kNonNegative);
  o.max_step_s = t.NumberOr("max_step", o.max_step_s, "a non-negative number [s] (0 = unlimited)", kNonNegative);
  o.rho_infinity = t.NumberOr("rho_infinity", o.rho_infinity, "a number in [0, 1] (generalised-alpha spectral radius)",
                              [](double v) { return v >= 0.0 && v <= 1.0; });
  o.fixed_step_s =
      t.NumberOr("fixed_step", o.fixed_step_s, "a non-negative number [s] (generalised-alpha step; 0 = none)", kNonNegative);
  return o;
}

PinSpec ReadPin(const Table& t, const std::vector<PartSpec>& parts) {
  PinSpec pin;
  pin.at = ReadNodeRef(t, parts);
  pin.mode = t.Choice<PinSpec::Mode>("mode", {{"point", PinSpec::Mode::kPoint}, {"axis", PinSpec::Mode::kAxis}},
                                     PinSpec::Mode::kPoint);
  pin.method = t.Choice<PinSpec::Method>(
      "method", {{"constraint", PinSpec::Method::kConstraint}, {"penalty", PinSpec::Method::kPenalty}},
      PinSpec::Method::kConstraint);
  if (pin.method == PinSpec::Method::kConstraint) {
    for (auto key : {"stiffness", "damping"}) {
      t.Reject(key, "with method = \"constraint\" (the default); it applies only to method = \"penalty\"");
    }
  } else {
    pin.stiffness_n_m = t.NumberOr(
        "stiffness", 0.0, "a non-negative number [N/m] (0 = chosen from the part's bending stiffness)", kNonNegative);
    pin.damping_n_s_m = t.NumberOr("damping", 0.0, "a non-negative number [N s/m]", kNonNegative);
  }
  return pin;
}

SpinDriveSpec ReadSpinDrive(const Table& t, const std::vector<PartSpec>& parts) {
  SpinDriveSpec drive;
  drive.at = ReadNodeRef(t, parts);
  if (t.Has("table_t") || t.Has("table_spin_rate")) {
    for (auto key : {"spin_rate", "spin_acceleration"}) t.Reject(key, "together with table_t / table_spin_rate");
    drive.table_t_s = t.Numbers("table_t", "times [s]", kAnyFinite);
    drive.table_rate_rad_s = t.Numbers("table_spin_rate", "spin rates [rad/s]", kAnyFinite);
    if (drive.table_t_s.empty()) t.Fail("table_t", "expected at least 1 point, got an empty array");
    if (drive.table_rate_rad_s.size() != drive.table_t_s.size()) {
      t.Fail("table_spin_rate", "expected " + std::to_string(drive.table_t_s.size()) +
                                    " spin rates (one per time in 'table_t'), got " +
                                    std::to_string(drive.table_rate_rad_s.size()));
    }
    RequireStrictlyIncreasing(t, "table_t", drive.table_t_s, "times");
  } else {
    drive.spin_rate_rad_s = t.Number("spin_rate", "a finite number [rad/s] (or table_t and table_spin_rate)", kAnyFinite);
    drive.spin_accel_rad_s2 = t.NumberOr("spin_acceleration", 0.0, "a finite number [rad/s^2]", kAnyFinite);
  }
  return drive;
}

NodalForceSpec ReadNodalForce(const Table& t, const std::vector<PartSpec>& parts) {
  NodalForceSpec force;
  force.at = ReadNodeRef(t, parts);
  const std::vector<double> f = t.Numbers("force", "[fx, fy, fz] in N", kAnyFinite, 3);
  force.fx_n = f[0];
  force.fy_n = f[1];
  force.fz_n = f[2];
  if (const auto m = t.OptionalNumbers("moment", "[mx, my, mz] in N m (space-fixed, in G)", kAnyFinite, 3)) {
    force.mx_n_m = (*m)[0];
    force.my_n_m = (*m)[1];
    force.mz_n_m = (*m)[2];
  }
  return force;
}

InitialSpec ReadInitial(const Table& t) {
  InitialSpec initial;
  initial.spin_rate_rad_s = t.NumberOr("spin_rate", 0.0, "a finite number [rad/s]", kAnyFinite);
  if (const auto v = t.OptionalNumbers("velocity", "[vx, vy, vz] in m/s", kAnyFinite, 3)) {
    initial.velocity_x_m_s = (*v)[0];
    initial.velocity_y_m_s = (*v)[1];
    initial.velocity_z_m_s = (*v)[2];
  }
  if (const auto w = t.OptionalNumbers("angular_velocity", "[wx, wy, wz] in rad/s", kAnyFinite, 3)) {
    initial.angular_velocity_x_rad_s = (*w)[0];
    initial.angular_velocity_y_rad_s = (*w)[1];
    initial.angular_velocity_z_rad_s = (*w)[2];
  }
  initial.seated = t.OptionalBool("seated").value_or(initial.seated);
  return initial;
}

OutputSpec ReadOutput(const Table& t, const std::vector<PartSpec>& parts, double t_end_s) {
  OutputSpec output;
  output.interval_s = t.NumberOr("interval", t_end_s / 1000.0,
                                 "a number in " + Range(0.0, t_end_s, '(', ']') + " [s] (0 < interval <= t_end)",
                                 [&](double v) { return v > 0.0 && v <= t_end_s; });
  if (output.interval_s < t_end_s / kMaxOutputs)
    t.Fail("interval", "expected at most " + FormatDouble(kMaxOutputs) + " outputs, i.e. an interval >= t_end / " +
                           FormatDouble(kMaxOutputs) + " = " + FormatDouble(t_end_s / kMaxOutputs) + " s, got " +
                           FormatDouble(output.interval_s));
  if (auto times = t.OptionalNumbers("snapshot_times", "times in " + Range(0.0, t_end_s, '[', ']') + " s (0 to t_end)",
                                     [&](double v) { return v >= 0.0 && v <= t_end_s; })) {
    std::sort(times->begin(), times->end());
    times->erase(std::unique(times->begin(), times->end()), times->end());
    output.snapshot_times_s = std::move(*times);
  }
  output.paraview = t.OptionalBool("paraview").value_or(false);
  output.energy_audit = t.OptionalBool("energy_audit").value_or(false);
  if (output.paraview && output.snapshot_times_s.empty())
    t.Fail("paraview", "ParaView frames are written at the snapshot times: expected output.snapshot_times to list "
                       "at least one time when paraview = true");

  const toml::node* nodes = t.Find("nodes");
  if (nodes == nullptr) {
    for (const PartSpec& part : parts) {
      std::vector<int> indices = {0, part.elements / 2, part.elements};
      indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
      for (int index : indices) output.history_nodes.push_back(NodeRef{part.name, index, std::nullopt});
    }
    return output;
  }
  const std::string item_expectation = "a node index of part " + Quoted(parts.front().name, '"') +
                                       " or an inline table { part = \"...\", node = N } or { part = \"...\", x = X }";
  const toml::array* array = nodes->as_array();
  if (array == nullptr) t.Fail("nodes", "expected an array, each item " + item_expectation + "; got " + Describe(*nodes));
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& item = *array->get(i);
    const std::string key = t.KeyPath("nodes") + "[" + std::to_string(i) + "]";
    if (item.is_integer()) {
      const PartSpec& first = parts.front();
      const int index = static_cast<int>(IntegerAt(t.file(), item, key, 0, first.elements,
                                                   "a node index in 0.." + std::to_string(first.elements) +
                                                       " of part " + Quoted(first.name, '"') +
                                                       " (integer items refer to the first part)"));
      output.history_nodes.push_back(NodeRef{first.name, index, std::nullopt});
    } else if (const toml::table* table = item.as_table()) {
      output.history_nodes.push_back(ReadNodeRef(Table(t.file(), *table, key, kNodeRefKeys, LineOf(*table)), parts));
    } else {
      Fail(t.file(), key, LineOf(item), "expected " + item_expectation + ", got " + Describe(item));
    }
  }
  return output;
}

// ---------------------------------------------------------------------------
// Bore, rifling, loads, bands, interfaces

namespace fs = std::filesystem;

/// `text` (a path written in the case) resolved against the case file's folder.
std::string ResolvePath(const fs::path& case_dir, const std::string& text) {
  fs::path path(text);
  if (path.is_relative() && !case_dir.empty()) path = case_dir / path;
  return path.lexically_normal().string();
}

/// The CSV path at `key`, resolved; nothing when the key is absent.
std::optional<std::string> OptionalCsvPath(const Table& t, std::string_view key, const fs::path& case_dir) {
  const char* const kExpectation = "a non-empty string (path of a CSV file, relative to the case file's folder)";
  const auto text = t.OptionalString(key, kExpectation);
  if (!text) return std::nullopt;
  if (text->empty()) t.Fail(key, std::string("expected ") + kExpectation + ", got an empty string");
  return ResolvePath(case_dir, *text);
}

/// Reads the CSV at `path` (given at `key`) with the named columns required. A CSV
/// error is reported at the key, with the CSV's own file, line and column after it:
/// "case.toml:12: key 'pressure.table': pressure.csv:7: column 'p': ...".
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

BoreSpec ReadBore(const Table& t, const fs::path& case_dir) {
  BoreSpec bore;
  bore.present = true;
  bore.radius_m = t.Number("radius", "a positive number [m] (half the calibre)", kPositive);
  bore.origin_x_m = t.NumberOr("origin_x", 0.0, "a finite number [m]", kAnyFinite);
  const double origin_x_m = bore.origin_x_m;
  bore.muzzle_x_m = t.Number("muzzle_x", "a number [m] greater than origin_x = " + FormatDouble(origin_x_m),
                             [&](double v) { return v > origin_x_m; });
  if (auto path = OptionalCsvPath(t, "profile", case_dir)) {
    bore.profile_file = std::move(*path);
    const CsvTable csv = ReadCsvAt(t, "profile", bore.profile_file, {"x", "y", "z"});
    RequireIncreasingColumn(t, "profile", csv, "x");
    bore.profile_x_m = csv.Column("x");
    bore.profile_y_m = csv.Column("y");
    bore.profile_z_m = csv.Column("z");
  }
  if (const auto motion = t.OptionalTable("motion", {"table", "pivot_x"})) {
    auto path = OptionalCsvPath(*motion, "table", case_dir);
    if (!path) motion->FailMissing("table", "a CSV file with columns t, y, z, pitch, yaw");
    bore.motion_file = std::move(*path);
    const CsvTable csv = ReadCsvAt(*motion, "table", bore.motion_file, {"t", "y", "z", "pitch", "yaw"});
    RequireIncreasingColumn(*motion, "table", csv, "t");
    bore.motion_t_s = csv.Column("t");
    bore.motion_y_m = csv.Column("y");
    bore.motion_z_m = csv.Column("z");
    bore.motion_pitch_rad = csv.Column("pitch");
    bore.motion_yaw_rad = csv.Column("yaw");
    bore.motion_pivot_x_m = motion->NumberOr("pivot_x", bore.origin_x_m, "a finite number [m]", kAnyFinite);
  }
  return bore;
}

RiflingSpec ReadRifling(const Table& t, const std::vector<BandSpec>& bands) {
  RiflingSpec rifling;
  rifling.type = t.Choice<RiflingSpec::Type>("type",
                                             {{"smooth", RiflingSpec::Type::kSmooth},
                                              {"engraved", RiflingSpec::Type::kEngraved},
                                              {"slipping", RiflingSpec::Type::kSlipping}},
                                             RiflingSpec::Type::kSmooth);
  if (rifling.type == RiflingSpec::Type::kSmooth) {
    for (auto key : {"twist", "twist_start", "band", "coupling_time"}) {
      t.Reject(key, "with type = \"smooth\" (the default); it applies only to a rifled bore");
    }
    return rifling;
  }
  rifling.twist_calibres = t.Number("twist", "a positive number [calibres per turn]", kPositive);
  rifling.twist_start_calibres = t.NumberOr(
      "twist_start", 0.0, "a non-negative number [calibres per turn] (0 = constant twist)", kNonNegative);
  std::vector<std::string_view> names;
  for (const BandSpec& band : bands) names.emplace_back(band.name);
  if (bands.empty()) {
    t.Fail(t.Has("band") ? "band" : "type",
           "a rifled bore needs a [[band]] to engage the rifling; the case has no [[band]] tables");
  }
  if (const auto name = t.OptionalString("band", "the name of a band")) {
    if (std::find(names.begin(), names.end(), *name) == names.end()) {
      std::string message = "no band named " + Quoted(*name, '"');
      if (const auto best = Closest(*name, names)) message += "; did you mean " + Quoted(*best, '"') + "?";
      message += " (bands: " + JoinQuoted(names, '"') + ")";
      t.Fail("band", std::move(message));
    }
    rifling.band = *name;
  } else if (bands.size() == 1) {
    rifling.band = bands.front().name;
  } else {
    t.FailMissing("band", "the name of the band that engages the rifling, one of " + JoinQuoted(names, '"') +
                              " (required when the case has several bands)");
  }
  if (rifling.type == RiflingSpec::Type::kEngraved) {
    rifling.coupling_time_s = t.NumberOr("coupling_time", rifling.coupling_time_s, "a positive number [s]", kPositive);
  } else {
    t.Reject("coupling_time", "unless type = \"engraved\"");
  }
  return rifling;
}

PressureSpec ReadPressure(const Table& t, const std::vector<PartSpec>& parts, const BoreSpec& bore,
                          const fs::path& case_dir) {
  PressureSpec pressure;
  pressure.curve = t.Choice<PressureSpec::Curve>(
      "curve", {{"built-in", PressureSpec::Curve::kBuiltIn}, {"table", PressureSpec::Curve::kTable}}, std::nullopt);
  pressure.part = PartOrFirst(t, "part", parts).name;
  if (bore.present) {
    pressure.area_m2 = t.NumberOr("area", std::numbers::pi * bore.radius_m * bore.radius_m,
                                  "a positive number [m^2]", kPositive);
  } else {
    pressure.area_m2 = t.Number("area", "a positive number [m^2] (required without a [bore]; with one the default is pi r_bore^2)",
                                kPositive);
  }
  const char* const kBuiltInOnly = "unless curve = \"built-in\"";
  const char* const kTableOnly = "unless curve = \"table\"";
  if (pressure.curve == PressureSpec::Curve::kBuiltIn) {
    for (auto key : {"table", "against"}) t.Reject(key, kTableOnly);
    pressure.peak_pa = t.Number("peak", "a positive number [Pa]", kPositive);
    pressure.time_to_peak_s = t.Number("time_to_peak", "a positive number [s]", kPositive);
    const double peak_pa = pressure.peak_pa;
    pressure.shot_start_pa = t.NumberOr("shot_start", 0.0,
                                        "a number in " + Range(0.0, peak_pa, '[', ']') + " [Pa] (0 up to peak)",
                                        [&](double v) { return v >= 0.0 && v <= peak_pa; });
    pressure.exponent = t.NumberOr("exponent", pressure.exponent, "a number >= 1", [](double v) { return v >= 1.0; });
    return pressure;
  }
  for (auto key : {"peak", "time_to_peak", "shot_start", "exponent"}) t.Reject(key, kBuiltInOnly);
  pressure.against = t.Choice<PressureSpec::Against>(
      "against", {{"time", PressureSpec::Against::kTime}, {"travel", PressureSpec::Against::kTravel}},
      PressureSpec::Against::kTime);
  const std::string first = pressure.against == PressureSpec::Against::kTime ? "t" : "travel";
  auto path = OptionalCsvPath(t, "table", case_dir);
  if (!path) t.FailMissing("table", "a CSV file with columns " + first + ", p");
  pressure.table_file = std::move(*path);
  const CsvTable csv = ReadCsvAt(t, "table", pressure.table_file, {first, "p"});
  RequireIncreasingColumn(t, "table", csv, first);
  const std::vector<double>& p = csv.Column("p");
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] < 0.0) FailCsvCell(t, "table", csv, i, "p", "expected a non-negative pressure [Pa], got " + FormatDouble(p[i]));
  }
  pressure.table_x = csv.Column(first);
  pressure.table_p_pa = p;
  return pressure;
}

DistributedForceSpec ReadDistributedForce(const Table& t, const std::vector<PartSpec>& parts) {
  DistributedForceSpec force;
  force.part = PartOrFirst(t, "part", parts).name;
  force.force_per_length_n_m = t.Number("force_per_length", "a finite number [N/m]", kAnyFinite);
  if (t.Has("table_t") || t.Has("table_scale")) {
    force.table_t_s = t.Numbers("table_t", "times [s]", kAnyFinite);
    force.table_scale = t.Numbers("table_scale", "scale factors", kAnyFinite);
    if (force.table_t_s.empty()) t.Fail("table_t", "expected at least 1 point, got an empty array");
    if (force.table_scale.size() != force.table_t_s.size()) {
      t.Fail("table_scale", "expected " + std::to_string(force.table_t_s.size()) +
                                " scale factors (one per time in 'table_t'), got " +
                                std::to_string(force.table_scale.size()));
    }
    RequireStrictlyIncreasing(t, "table_t", force.table_t_s, "times");
  }
  return force;
}

BandSpec ReadBand(const Table& t, const std::vector<PartSpec>& parts, const BoreSpec& bore) {
  BandSpec band;
  const auto name = t.OptionalString("name", "a non-empty string (the band's name)");
  if (!name) t.FailMissing("name", "a non-empty string (the band's name)");
  if (name->empty()) t.Fail("name", "expected a non-empty string (the band's name), got an empty string");
  band.name = *name;
  const PartSpec& part = PartOrFirst(t, "part", parts);
  band.part = part.name;
  const double length_m = PartLength(part);
  const double slack = kStationTolerance * length_m;
  band.station_m = t.Number("x", "a station in " + Range(0.0, length_m, '[', ']') + " m along part " + Quoted(part.name, '"'),
                            [&](double v) { return v >= -slack && v <= length_m + slack; });
  band.width_m = t.Number("width", "a positive number [m]", kPositive);

  const double r = bore.radius_m;
  const bool has_clearance = t.Has("clearance");
  const bool has_radius = t.Has("radius");
  if (has_clearance && has_radius) t.Fail("radius", "give either 'clearance' or 'radius', not both");
  if (has_clearance) {
    band.clearance_m = t.Number("clearance",
                                "a number in " + Range(-r, r, '(', ')') + " [m] (|clearance| below the bore radius " +
                                    FormatDouble(r) + " m; < 0 is an interference fit)",
                                [&](double v) { return std::abs(v) < r; });
    band.band_radius_m = r - band.clearance_m;
  } else if (has_radius) {
    band.band_radius_m = t.Number("radius",
                                  "a number in " + Range(0.0, 2.0 * r, '(', ')') +
                                      " [m] (the band radius; clearance = bore radius " + FormatDouble(r) +
                                      " m - radius, |clearance| below the bore radius)",
                                  [&](double v) { return v > 0.0 && v < 2.0 * r; });
    band.clearance_m = r - band.band_radius_m;
  } else {
    t.FailMissing("clearance", "either 'clearance' (radial clearance [m], in " + Range(-r, r, '(', ')') +
                                   ") or 'radius' (band radius [m], in " + Range(0.0, 2.0 * r, '(', ')') + ")");
  }
  band.stiffness = t.Number("stiffness", "a positive number [N/m^n] (k in F = k (e - c)^n)", kPositive);
  band.exponent = t.NumberOr("exponent", band.exponent, "a number >= 1", [](double v) { return v >= 1.0; });
  band.damping_n_s_m = t.NumberOr("damping", 0.0, "a non-negative number [N s/m]", kNonNegative);
  band.tilt_stiffness_n_m_rad = t.NumberOr("tilt_stiffness", 0.0, "a non-negative number [N m/rad]", kNonNegative);
  band.friction = t.NumberOr("friction", 0.0, "a non-negative number (friction coefficient)", kNonNegative);
  band.friction_circumferential = t.NumberOr("friction_circumferential", band.friction,
                                             "a non-negative number (friction coefficient)", kNonNegative);
  band.seat_force_n = t.NumberOr("seat_force", 0.0, "a non-negative number [N]", kNonNegative);
  if (const auto tilt = t.OptionalNumbers("tilt", "[about y_L, about z_L] in rad", kAnyFinite, 2)) {
    band.tilt_y_rad = (*tilt)[0];
    band.tilt_z_rad = (*tilt)[1];
  }
  if (const auto offset = t.OptionalNumbers("offset", "[y, z] in m", kAnyFinite, 2)) {
    band.offset_y_m = (*offset)[0];
    band.offset_z_m = (*offset)[1];
  }
  band.smoothing_m = t.NumberOr("smoothing", band.smoothing_m, "a positive number [m]", kPositive);
  band.slip_velocity_m_s = t.NumberOr("slip_velocity", band.slip_velocity_m_s, "a positive number [m/s]", kPositive);
  return band;
}

void RequireUniqueBandNames(const std::vector<Table>& tables, const std::vector<BandSpec>& bands) {
  for (std::size_t i = 0; i < bands.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (bands[i].name == bands[j].name) {
        tables[i].Fail("name", "duplicate band name " + Quoted(bands[i].name, '"') + " (also the name of band[" +
                                   std::to_string(j) + "]); band names must be unique");
      }
    }
  }
}

InterfaceSpec ReadInterface(const Table& t, const std::vector<PartSpec>& parts, RunSpec::ShotModel shot_model) {
  InterfaceSpec coupling;
  const PartSpec& outer = RequiredPart(t, "outer", parts);
  const PartSpec& inner = RequiredPart(t, "inner", parts);
  coupling.outer = outer.name;
  coupling.inner = inner.name;
  if (outer.name == inner.name) {
    t.Fail("inner", "expected a part other than the outer part " + Quoted(outer.name, '"') +
                        ", got the same part (an interface joins two different parts)");
  }
  // The links interpolate along the outer part's beam elements and attach to the inner part's
  // nodes, neither of which a rigid part has. A fused rigid shot ignores its interfaces.
  const auto require_flexible = [&](std::string_view key, const PartSpec& part) {
    if (shot_model == RunSpec::ShotModel::kFlexible && part.model == PartSpec::Model::kRigid)
      t.Fail(key, "expected a flexible part, got " + Quoted(part.name, '"') +
                      ", which has part.model = \"rigid\": an interface cannot join a rigid part (its links"
                      " interpolate along the outer part's beam elements and attach to the inner part's nodes);"
                      " for a stiff part raise its material.E, or fuse the whole shot with run.shot_model = \"rigid\"");
  };
  require_flexible("outer", outer);
  require_flexible("inner", inner);
  const double outer_end_m = outer.base_x_m + PartLength(outer);
  const double inner_end_m = inner.base_x_m + PartLength(inner);
  const double from_m = std::max(outer.base_x_m, inner.base_x_m);
  const double to_m = std::min(outer_end_m, inner_end_m);
  if (!(to_m > from_m)) {
    t.Fail("inner", "parts " + Quoted(outer.name, '"') + " (x_G in " + StationRange(outer.base_x_m, outer_end_m, '[', ']') +
                        " m) and " + Quoted(inner.name, '"') + " (x_G in " + StationRange(inner.base_x_m, inner_end_m, '[', ']') +
                        " m) do not overlap: an interface joins two parts over their common length");
  }
  const double slack = kStationTolerance * std::max({std::abs(from_m), std::abs(to_m), to_m - from_m});
  const std::string within = " m in G, within both parts (their overlap " + StationRange(from_m, to_m, '[', ']') + " m)";
  coupling.from_x_m = t.NumberOr("from_x", from_m, "a number in " + StationRange(from_m, to_m, '[', ')') + within,
                                  [&](double v) { return v >= from_m - slack && v < to_m; });
  const double start_m = coupling.from_x_m;
  coupling.to_x_m = t.NumberOr("to_x", to_m,
                                "a number in " + StationRange(start_m, to_m, '(', ']') + within + ", greater than from_x",
                                [&](double v) { return v > start_m && v <= to_m + slack; });
  coupling.radial_stiffness =
      t.Number("radial_stiffness", "a positive number [N/m per m] (k' in F = k' l |Δ|^n)", kPositive);
  coupling.exponent = t.NumberOr("exponent", coupling.exponent, "a number >= 1", [](double v) { return v >= 1.0; });
  coupling.axial_stiffness = t.NumberOr("axial_stiffness", 0.0, "a non-negative number [N/m per m]", kNonNegative);
  coupling.torsional_stiffness =
      t.NumberOr("torsional_stiffness", 0.0, "a non-negative number [N m/rad per m]", kNonNegative);
  coupling.damping_time_s = t.NumberOr("damping_time", 0.0, "a non-negative number [s]", kNonNegative);
  return coupling;
}

void RequireUniquePartNames(const std::vector<Table>& tables, const std::vector<PartSpec>& parts) {
  for (std::size_t i = 0; i < parts.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (parts[i].name == parts[j].name) {
        tables[i].Fail("name", "duplicate part name " + Quoted(parts[i].name, '"') + " (also the name of part[" +
                                   std::to_string(j) + "]); part names must be unique");
      }
    }
  }
}

void RequireTotalElements(const std::vector<Table>& tables, const std::vector<PartSpec>& parts) {
  long long total = 0;
  for (const PartSpec& part : parts) total += part.elements;
  if (total > kMaxElements)
    tables.back().Fail("elements", "expected at most " + std::to_string(kMaxElements) +
                                       " elements over all parts, got " + std::to_string(total));
}

CaseSpec ReadCase(const toml::table& document, const std::string& file, const fs::path& case_dir,
                  const std::vector<std::string>& solver_names) {
  const Table root(file, document, "",
                   {"title", "description", "run", "solver", "part", "pin", "spin_drive", "nodal_force", "initial",
                    "output", "bore", "pressure", "distributed_force", "band", "interface", "gravity",
                    "user_load"},
                   0);
  CaseSpec spec;
  spec.source = file;
  spec.title = root.OptionalString("title", "a string").value_or("");
  spec.description = root.OptionalString("description", "a string").value_or("");

  const Table run = root.TableOrEmpty(
      "run", {"t_end", "solver", "spin_reference", "stop_at_shot_exit", "after_exit", "shot_model", "wall_clock_limit"});
  spec.run.shot_model = run.Choice<RunSpec::ShotModel>(
      "shot_model", {{"flexible", RunSpec::ShotModel::kFlexible}, {"rigid", RunSpec::ShotModel::kRigid}},
      RunSpec::ShotModel::kFlexible);
  spec.run.t_end_s = run.Number("t_end", "a positive number [s] (the end time)", kPositive);
  spec.run.stop_at_shot_exit = run.OptionalBool("stop_at_shot_exit").value_or(spec.run.stop_at_shot_exit);
  if (spec.run.stop_at_shot_exit) {
    spec.run.after_exit_s = run.NumberOr("after_exit", 0.0, "a non-negative number [s]", kNonNegative);
  } else {
    run.Reject("after_exit", "with stop_at_shot_exit = false");
  }
  std::vector<std::string_view> solvers(solver_names.begin(), solver_names.end());
  const std::string solver_expectation =
      solvers.empty() ? std::string("a solver name (none are registered)") : "one of " + JoinQuoted(solvers, '"');
  if (const auto solver = run.OptionalString("solver", solver_expectation)) {
    if (std::find(solvers.begin(), solvers.end(), *solver) == solvers.end()) {
      std::string message = "expected " + solver_expectation + ", got " + Quoted(*solver, '"');
      if (const auto best = Closest(*solver, solvers)) message += "; did you mean " + Quoted(*best, '"') + "?";
      run.Fail("solver", std::move(message));
    }
    spec.run.solver = *solver;
  } else if (std::find(solvers.begin(), solvers.end(), spec.run.solver) == solvers.end()) {
    run.FailMissing("solver", solver_expectation + " (the default " + Quoted(spec.run.solver, '"') +
                                  " is not available)");
  }

  spec.solver = ReadSolverOptions(root.TableOrEmpty(
      "solver", {"rtol", "atol_position", "atol_velocity", "atol_orientation", "atol_angular_velocity", "max_order",
                 "max_steps", "initial_step", "max_step", "rho_infinity", "fixed_step"}));
  // A budget for the run, kept with the solver options every solver receives.
  spec.solver.max_wall_time_s = run.NumberOr("wall_clock_limit", 0.0,
                                             "a number in (0, 1e9] [s] (the wall-clock budget of the run)",
                                             [](double v) { return v > 0.0 && v <= 1e9; });

  const std::vector<Table> part_tables =
      root.Tables("part", {"name", "model", "elements", "base_x", "material", "section", "bow", "damping"});
  if (part_tables.empty()) {
    if (root.Has("part")) root.Fail("part", "expected at least one [[part]] table, got an empty array");
    root.FailMissing("part", "at least one [[part]] table");
  }
  for (const Table& table : part_tables) spec.parts.push_back(ReadPart(table));
  RequireUniquePartNames(part_tables, spec.parts);
  RequireTotalElements(part_tables, spec.parts);

  const auto bore = root.OptionalTable("bore", {"radius", "origin_x", "muzzle_x", "profile", "motion", "rifling"});
  if (bore) spec.bore = ReadBore(*bore, case_dir);
  const std::vector<Table> band_tables =
      root.Tables("band", {"name", "part", "x", "width", "clearance", "radius", "stiffness", "exponent", "damping",
                           "tilt_stiffness", "friction", "friction_circumferential", "seat_force", "tilt", "offset",
                           "smoothing", "slip_velocity"});
  if (!band_tables.empty() && !spec.bore.present) {
    Fail(file, band_tables.front().path(), band_tables.front().line(),
         "a band needs a [bore] to bear on; add a [bore] table (radius, muzzle_x)");
  }
  for (const Table& t : band_tables) spec.bands.push_back(ReadBand(t, spec.parts, spec.bore));
  RequireUniqueBandNames(band_tables, spec.bands);
  if (bore) {
    if (const auto rifling = bore->OptionalTable("rifling", {"type", "twist", "twist_start", "band", "coupling_time"})) {
      spec.rifling = ReadRifling(*rifling, spec.bands);
    }
  }
  if (const auto pressure = root.OptionalTable(
          "pressure", {"curve", "part", "area", "peak", "time_to_peak", "shot_start", "exponent", "table", "against"})) {
    spec.pressure = ReadPressure(*pressure, spec.parts, spec.bore, case_dir);
  }
  for (const Table& t : root.Tables("distributed_force", {"part", "force_per_length", "table_t", "table_scale"})) {
    spec.distributed_forces.push_back(ReadDistributedForce(t, spec.parts));
  }
  for (const Table& t : root.Tables("interface", {"outer", "inner", "from_x", "to_x", "radial_stiffness", "exponent",
                                                  "axial_stiffness", "torsional_stiffness", "damping_time"})) {
    spec.interfaces.push_back(ReadInterface(t, spec.parts, spec.run.shot_model));
  }
  for (const Table& t : root.Tables("user_load", {"type", "parameters"})) {
    UserLoadSpec u;
    u.type = t.OptionalString("type", "the name a user load was registered under (RegisterLoad)").value_or("");
    if (u.type.empty()) t.FailMissing("type", "the name a user load was registered under (RegisterLoad)");
    if (const toml::node* params = t.Find("parameters")) {
      const toml::table* table = params->as_table();
      if (table == nullptr) t.Fail("parameters", "expected a table of named values, got " + Describe(*params));
      for (auto&& [k, v] : *table) {
        const std::string name(k.str());
        const std::string key = t.KeyPath("parameters") + "." + name;
        if (v.is_number()) {
          u.numbers[name] = NumberAt(file, v, key, "a finite number", kAnyFinite);
        } else if (const auto* text = v.as_string()) {
          u.strings[name] = text->get();
        } else if (const auto* array = v.as_array()) {
          std::vector<double> values;
          for (size_t i = 0; i < array->size(); ++i)
            values.push_back(NumberAt(file, *array->get(i), key + "[" + std::to_string(i) + "]", "a finite number", kAnyFinite));
          u.arrays[name] = std::move(values);
        } else {
          Fail(file, key, LineOf(v), "expected a number, a string or an array of numbers, got " + Describe(v));
        }
      }
    }
    spec.user_loads.push_back(std::move(u));
  }
  if (const auto gravity = root.OptionalTable("gravity", {"acceleration"})) {
    const std::vector<double> g = gravity->Numbers("acceleration", "[gx, gy, gz] in m/s^2", kAnyFinite, 3);
    spec.gravity.gx = g[0];
    spec.gravity.gy = g[1];
    spec.gravity.gz = g[2];
  }

  for (const Table& t : root.Tables("pin", NodeRefKeysPlus({"mode", "method", "stiffness", "damping"}))) {
    spec.pins.push_back(ReadPin(t, spec.parts));
  }
  for (const Table& t :
       root.Tables("spin_drive", NodeRefKeysPlus({"spin_rate", "spin_acceleration", "table_t", "table_spin_rate"}))) {
    spec.drives.push_back(ReadSpinDrive(t, spec.parts));
  }
  for (const Table& t : root.Tables("nodal_force", NodeRefKeysPlus({"force", "moment"}))) {
    spec.forces.push_back(ReadNodalForce(t, spec.parts));
  }

  if (const auto reference = run.OptionalTable("spin_reference", kNodeRefKeys)) {
    const NodeRef ref = ReadNodeRef(*reference, spec.parts);
    spec.run.spin_reference_part = ref.part;
    spec.run.spin_reference_node = ref.node;
    spec.run.spin_reference_x_m = ref.x_m;
  } else {
    spec.run.spin_reference_part = spec.parts.front().name;  // the model takes a drive's node there, else node 0
  }

  spec.initial = ReadInitial(root.TableOrEmpty("initial", {"spin_rate", "velocity", "angular_velocity", "seated"}));
  spec.output = ReadOutput(root.TableOrEmpty("output", {"interval", "snapshot_times", "nodes", "paraview", "energy_audit"}), spec.parts,
                           spec.run.t_end_s);
  return spec;
}

CaseSpec ReadCaseText(std::string_view toml_text, const std::string& source_name, const fs::path& case_dir,
                      const std::vector<std::string>& solver_names, const std::vector<CaseOverride>& overrides) {
  toml::table document;
  try {
    document = toml::parse(toml_text, std::string_view(source_name));
  } catch (const toml::parse_error& error) {
    throw InputError(source_name, "", LineOf(error.source()), "invalid TOML: " + std::string(error.description()));
  }
  if (overrides.empty()) return ReadCase(document, source_name, case_dir, solver_names);
  const auto applied = detail::ApplyOverrides(document, source_name, overrides);
  try {
    return ReadCase(document, source_name, case_dir, solver_names);
  } catch (const InputError& error) {
    detail::RethrowNamingOverride(error, applied);
  }
}

}  // namespace

CaseSpec ReadCaseString(std::string_view toml_text, const std::string& source_name,
                        const std::vector<std::string>& solver_names, const std::vector<CaseOverride>& overrides) {
  return ReadCaseText(toml_text, source_name, fs::path(), solver_names, overrides);
}

CaseSpec ReadCaseFile(const std::string& path, const std::vector<std::string>& solver_names,
                      const std::vector<CaseOverride>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "", 0, "cannot read the case file: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", 0, "cannot open the case file: " + std::string(std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, "", 0, "cannot read the case file: " + std::string(std::strerror(errno)));
  return ReadCaseText(text.str(), path, fs::path(path).parent_path(), solver_names, overrides);
}

}  // namespace shotdyn
