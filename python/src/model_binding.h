#pragma once
// shotdyn.Model: the assembled DAE of a case for solver research — its size, initial
// state, residual F(t, y, y'), iteration matrix dF/dy + cj dF/dy' on the fixed CSC
// pattern, the component kinds (differential or algebraic), and where the model allows
// it the ODE form y' = f(t, y) = −F(t, y, 0)/D with ∂f/∂y (solvers/common/solver_support.h,
// the form cvode-klu and arkode-dopri5 integrate).

#include <pybind11/pybind11.h>

#include <memory>

#include "models/shot/shot_model.h"
#include "python/src/case_binding.h"

namespace shotdyn::python {

/// The model of `spec`; a std::invalid_argument from its checks becomes shotdyn.InputError.
[[nodiscard]] std::unique_ptr<ShotModel> BuildModel(const CaseSpec& spec);

/// A shotdyn.Model (_shotdyn.Model) for the case.
[[nodiscard]] pybind11::object MakeModel(std::shared_ptr<CaseData> c);

void RegisterModel(pybind11::module_& m);

}  // namespace shotdyn::python
