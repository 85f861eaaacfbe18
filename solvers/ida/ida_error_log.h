#pragma once
// The opt-in log of what limits IDA's step (SHOTDYN_IDA_ERROR_LOG, issue 17) and the one-step
// IDASolve that writes it. Private to solvers/ida (SUNDIALS types in the signatures).

#include <idas/idas.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lib/dae/dae_system.h"
#include "solvers/common/sundials_handles.h"

namespace shotdyn {

/// Opt-in diagnostic of what limits IDA's step (issue 17): with the environment variable
/// SHOTDYN_IDA_ERROR_LOG=FILE, IDA is stepped one internal step at a time and after every
/// accepted step the SHOTDYN_IDA_ERROR_TOP (default 5) differential components with the
/// largest weighted local error estimate |e_i w_i| are appended to FILE as CSV rows
/// (step, t_s, h_s, order, rank, component, weighted_error, y). IDA's error test accepts a
/// step when the WRMS norm of these, sqrt(mean (e_i w_i)^2), is at most 1, so the top
/// components are what forces the step down. Outputs are then interpolated (IDAGetDky),
/// which IDA_NORMAL does too: the solution is the same, only slower to reach.
class ErrorLog {
 public:
  static std::unique_ptr<ErrorLog> FromEnvironment(const DaeSystem& system) {
    const char* path = std::getenv("SHOTDYN_IDA_ERROR_LOG");
    if (path == nullptr || *path == '\0') return nullptr;
    const char* top = std::getenv("SHOTDYN_IDA_ERROR_TOP");
    auto log = std::make_unique<ErrorLog>(system, path, top != nullptr ? std::max(1, std::atoi(top)) : 5);
    if (!log->out_) throw std::runtime_error(std::string("SHOTDYN_IDA_ERROR_LOG: cannot write ") + path);
    return log;
  }
  ErrorLog(const DaeSystem& system, const char* path, int top) : system_(system), out_(path), top_(top) {
    out_ << "step,t_s,h_s,order,rank,component,weighted_error,y,wrms\n";
  }
  void Record(void* ida, const sundials::Context& context, N_Vector y);

 private:
  const DaeSystem& system_;
  std::ofstream out_;
  int top_;
  sundials::Vector weights_;
  sundials::Vector errors_;
  std::vector<std::pair<double, int>> ranked_;
};

/// IDASolve to t_out one internal step at a time, logging each, then the output by
/// interpolation; returns IDASolve's flag (IDA_SUCCESS / IDA_TSTOP_RETURN or a failure).
[[nodiscard]] int SolveLogged(void* ida, double t_out, sunrealtype& t_returned, N_Vector y, N_Vector yp, long max_steps,
                              ErrorLog& log, const sundials::Context& context);

}  // namespace shotdyn
