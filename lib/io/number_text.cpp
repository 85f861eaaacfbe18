#include "lib/io/number_text.h"

#include <array>
#include <charconv>
#include <cmath>

namespace shotdyn {

std::string FormatDouble(double value) {
  // to_chars would print a sign on a negative NaN ("-nan"); the sign of a NaN carries no meaning here.
  if (std::isnan(value)) return "nan";
  std::array<char, 32> buffer{};  // the longest shortest-form double is 24 characters
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return {buffer.data(), result.ptr};
}

}  // namespace shotdyn
