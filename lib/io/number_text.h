#pragma once
// Locale-independent number text shared by the case reader's messages and the
// output writers.

#include <string>

namespace shotdyn {

/// The shortest decimal text that reads back to exactly `value` (std::to_chars
/// round-trip form, e.g. "0.1", "-2e+11", "6.02214076e+23"), independent of the
/// C and C++ locales; "nan", "inf" and "-inf" for non-finite values (all of which
/// pandas.read_csv and Python's float() accept).
[[nodiscard]] std::string FormatDouble(double value);

/// `value` with `digits` significant digits (printf's %.Ng in the C locale's form, e.g.
/// "1e-05" at 9), for messages that quote a value as people read it.
[[nodiscard]] std::string FormatSignificant(double value, int digits);

}  // namespace shotdyn
