#pragma once
// Bad input raised into Python as shotdyn.InputError (a ValueError) carrying the same
// message as the program prints, and the parts of it: file, key, line, expectation.

#include <pybind11/pybind11.h>

#include <string>

namespace shotdyn::python {

/// A bad-input error found outside the case reader (a solver refusing the case, a model
/// that cannot be built from it); translated like shotdyn::InputError.
struct BadInput {
  std::string message;  ///< the whole message, as `shotdyn run` prints it after "error: "
  std::string file;
  std::string key;      ///< dotted case key, empty when the problem is with the case as a whole
  int line = 0;
  std::string expectation;
};

/// Creates shotdyn.InputError in `m` and registers the translation of shotdyn::InputError
/// and BadInput into it.
void RegisterErrors(pybind11::module_& m);

}  // namespace shotdyn::python
