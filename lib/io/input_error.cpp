#include "lib/io/input_error.h"

#include <utility>

namespace shotdyn {
namespace {

// FILE[:LINE]: [key 'KEY': ]MESSAGE
std::string Format(const std::string& file, const std::string& key, int line, const std::string& expectation) {
  std::string text = file;
  if (line > 0) text.append(":").append(std::to_string(line));
  text.append(": ");
  if (!key.empty()) text.append("key '").append(key).append("': ");
  text.append(expectation);
  return text;
}

}  // namespace

InputError::InputError(std::string file, std::string key, int line, std::string expectation)
    : std::runtime_error(Format(file, key, line, expectation)),
      file_(std::move(file)),
      key_(std::move(key)),
      line_(line),
      expectation_(std::move(expectation)) {}

}  // namespace shotdyn
