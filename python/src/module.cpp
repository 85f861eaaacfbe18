// shotdyn._shotdyn: the compiled part of the Python package `shotdyn` (python/shotdyn/
// wraps it: case overrides from a dict, results as numpy arrays or pandas DataFrames,
// info and sweeps through the shotdyn program).

#include <pybind11/pybind11.h>

#include "python/src/case_binding.h"
#include "python/src/errors.h"
#include "python/src/model_binding.h"

PYBIND11_MODULE(_shotdyn, m) {
  m.doc() = "shotdyn's compiled core; use the package `shotdyn`.";
  shotdyn::python::RegisterErrors(m);
  shotdyn::python::RegisterModel(m);
  shotdyn::python::RegisterCase(m);
}
