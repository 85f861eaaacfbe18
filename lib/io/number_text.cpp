#include "lib/io/number_text.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace shotdyn {

std::string FormatDouble(double value) {
  // to_chars would print a sign on a negative NaN ("-nan"); the sign of a NaN carries no meaning here.
  if (std::isnan(value)) return "nan";
  std::array<char, 32> buffer{};  // the longest shortest-form double is 24 characters
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return {buffer.data(), result.ptr};
}

std::string FormatSignificant(double value, int digits) {
  std::array<char, 48> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.*g", digits, value);
  return buffer.data();
}

}  // namespace shotdyn
