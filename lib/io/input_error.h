#pragma once
// InputError: the one exception for bad user input (a case file that cannot be
// read, is not valid TOML, or describes something non-physical). It carries
// where the problem is (file, dotted key, line) and what was expected, so a
// front end can print one line the user can act on:
//
//   case.toml:12: key 'part[0].material.E': expected a positive number [Pa], got -2e+11

#include <stdexcept>
#include <string>

namespace shotdyn {

class InputError : public std::runtime_error {
 public:
  /// `key` is a dotted path such as `part[0].material.E` or `pin[1].node`, empty when
  /// the problem is with the file as a whole; `line` is 1-based, 0 when unknown.
  InputError(std::string file, std::string key, int line, std::string expectation);

  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] const std::string& key() const noexcept { return key_; }
  [[nodiscard]] int line() const noexcept { return line_; }
  /// The message without the location prefix, e.g. "expected a positive number [Pa], got -2e+11".
  [[nodiscard]] const std::string& expectation() const noexcept { return expectation_; }

 private:
  std::string file_;
  std::string key_;
  int line_;
  std::string expectation_;
};

}  // namespace shotdyn
