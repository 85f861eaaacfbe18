# shotdyn::solvers — integrators behind the one Solver interface (lib/solve/solver.h).
# The only target that includes SUNDIALS headers; they stay out of its public headers.
add_library(shotdyn_solvers
  solver_factory.cpp
  case_refusal.cpp
  ida/ida_solver.cpp
  ida/ida_failure_cause.cpp
  ida/ida_error_log.cpp
  ida/cj_shifted_jacobian.cpp
  ida/held_jacobian_turn.cpp
  ida/kinematic_schur.cpp
  ida/reduced_klu.cpp
  ida/refreshing_newton.cpp
  ida/ida_sensitivity.cpp
  common/solver_support.cpp
  common/sundials_support.cpp
  common/fast_serial_ops.cpp
  common/ode_form_run.cpp
  cvode/cvode_solver.cpp
  arkode/arkode_solver.cpp
  genalpha/genalpha_solver.cpp
)
add_library(shotdyn::solvers ALIAS shotdyn_solvers)
target_link_libraries(shotdyn_solvers
  PUBLIC shotdyn::core
  PRIVATE SUNDIALS::idas SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::sunlinsolklu SUNDIALS::sunmatrixsparse SUNDIALS::sunmatrixdense
          SUNDIALS::sunlinsoldense SUNDIALS::nvecserial SUNDIALS::KLU shotdyn_warnings)
