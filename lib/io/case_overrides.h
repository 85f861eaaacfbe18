#pragma once
// Overrides of case-file keys: `key=value` pairs applied to the parsed TOML
// document before it is validated (`shotdyn run --set`, and every run of a sweep),
// so an overridden value is checked exactly as if it had been in the file.
//
// A key is a dotted path into the document. An array of tables is entered by an
// index or by the `name` of one of its tables, either as a segment of its own or
// in brackets; an array of values by an index:
//
//   part[0].material.E          part.penetrator.material.E     part.0.material.E
//   band.front.clearance        band[front].clearance          output.snapshot_times[1]
//   run.solver
//
// A value is TOML (`400e9`, `3`, `"ida-dense"`, `[1e-3, 2e-3]`, `true`); text that
// is not valid TOML is taken as a bare string (`run.solver=ida-dense`). A missing
// table on the way is created (so an optional table can be set), a missing final
// key is added; a key the case reader does not know is then rejected by the reader
// with its usual did-you-mean message. A path that goes through a value, an index
// out of range or an unknown name is an InputError naming the override.

#include <string>
#include <string_view>
#include <vector>

namespace shotdyn {

struct CaseOverride {
  std::string key;    ///< dotted path as written, e.g. "band.front.clearance"
  std::string value;  ///< TOML value text, e.g. "3e-4"

  /// "key=value", as the user wrote it (for messages).
  [[nodiscard]] std::string Text() const { return key + "=" + value; }
};

/// Splits "key=value" at the first '='; surrounding blanks are trimmed. Throws
/// InputError (file "override") when there is no '=' or the key is empty.
[[nodiscard]] CaseOverride ParseOverride(std::string_view text);

/// Parses `toml_text`, applies `overrides` in order and returns the resulting
/// document as TOML text (for the copy of the case written with a run's outputs).
/// Throws InputError naming `source_name` and the override for a bad path.
[[nodiscard]] std::string ApplyOverridesToText(std::string_view toml_text, const std::string& source_name,
                                               const std::vector<CaseOverride>& overrides);

/// The number at `key` (same path syntax) in `toml_text`: used to scale a base value
/// by a factor. Throws InputError when the key is absent or is not a number.
[[nodiscard]] double NumberAtKey(std::string_view toml_text, const std::string& source_name, const std::string& key);

/// True when the value at `key` in `toml_text` is a TOML integer (a factor applied to
/// it is rounded to the nearest integer).
[[nodiscard]] bool IsIntegerAtKey(std::string_view toml_text, const std::string& source_name, const std::string& key);

}  // namespace shotdyn
