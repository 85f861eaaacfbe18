#include "solvers/common/ode_form_run.h"

namespace shotdyn::ode_form_run {
namespace {

/// `system`, once solver_support::ValidateProblem has accepted the inputs.
const DaeSystem& Checked(const DaeSystem& system, double t0, std::span<const double> y0,
                         std::span<const double> output_times) {
  solver_support::ValidateProblem(system, t0, y0, y0, output_times);  // no y'0 in an ODE form
  return system;
}

}  // namespace

using solver_support::MessageNumber;

OdeFormRun::OdeFormRun(const OneStepCalls& calls, const std::string& solver, const SolverOptions& options,
                       const DaeSystem& system, double t0, std::span<const double> y0,
                       std::span<const double> output_times)
    : calls_(calls),
      options_(options),
      system_(system),
      t0_(t0),
      y0_(y0),
      output_times_(output_times),
      limits_(options),
      ode_(Checked(system, t0, y0, output_times), solver),  // throws if refused
      size_(static_cast<size_t>(system.Size())) {
  summary_.solver = solver;
  summary_.t_reached_s = t0;
  data_.ode = &ode_;
  data_.n = size_;
}

void OdeFormRun::CreateVectors() {
  context_ = sundials::MakeContext();
  y_ = sundials::MakeSerialVector(y0_, context_);
  yp_ = sundials::MakeSerialVector(static_cast<sunindextype>(size_), context_);
}

sundials::Vector OdeFormRun::MakeToleranceVector() const {
  return sundials::MakeToleranceVector(system_, options_, 1.0, context_);
}

std::string OdeFormRun::FlagName(int flag) const { return sundials::FlagName(calls_.get_return_flag_name, flag); }

SolverSummary OdeFormRun::Finish(TerminationReason reason, const std::string& what, void* memory) {
  if (memory != nullptr) calls_.collect_statistics(memory, summary_);
  const std::string details = solver_support::IsFailure(reason) ? data_.diagnostics.Text() : std::string();
  solver_support::FinishSummary(summary_, reason, what, details, limits_.ElapsedSeconds());
  return summary_;
}

SolverSummary OdeFormRun::Integrate(void* memory, const OutputObserver& observer) {
  using sundials::ConstView;
  using sundials::View;
  // The observer sees the consistent y' of the ODE form, f(t0, y0).
  if (ode_.Rhs(t0_, ConstView(y_.Get(), size_), View(yp_.Get(), size_)) != EvalStatus::kOk)
    return Finish(TerminationReason::kResidualFailure,
                  "the right-hand side failed at t0 = " + MessageNumber(t0_) + " s", memory);
  if (!observer(t0_, ConstView(y_.Get(), size_), ConstView(yp_.Get(), size_)))
    return Finish(TerminationReason::kStoppedByObserver, solver_support::ObserverStopMessage(t0_), memory);

  for (const double t_out : output_times_) {
    // Never step past an output: models need not be defined beyond the last one.
    if (const int flag = calls_.set_stop_time(memory, t_out); flag != 0)  // 0: CV_SUCCESS, ARK_SUCCESS
      return Finish(TerminationReason::kSetupFailure,
                    std::string(calls_.set_stop_time_name) + " returned " + FlagName(flag), memory);
    for (;;) {
      // One internal step per call, so the step budget, the wall clock and the interrupt
      // are checked once per step.
      if (const auto stop = limits_.Exceeded())
        return Finish(*stop, solver_support::LimitMessage(*stop, options_, summary_.t_reached_s), memory);
      long steps = 0;
      calls_.get_num_steps(memory, &steps);
      if (steps >= options_.max_steps)
        return Finish(TerminationReason::kTooMuchWork,
                      solver_support::StepBudgetMessage(options_, summary_.t_reached_s), memory);
      sunrealtype t_returned = summary_.t_reached_s;
      const int flag = calls_.step(memory, t_out, y_.Get(), &t_returned, calls_.one_step);
      if (flag < 0)
        return Finish(calls_.reason_for(flag),
                      std::string(calls_.step_name) + " returned " + FlagName(flag) + " at t = " +
                          MessageNumber(t_returned) + " s",
                      memory);
      summary_.t_reached_s = t_returned;
      if (flag == calls_.tstop_return || t_returned >= t_out) break;
    }
    summary_.t_reached_s = t_out;
    if (const int flag = calls_.get_dky(memory, t_out, 1, yp_.Get()); flag != 0)
      return Finish(TerminationReason::kSetupFailure,
                    std::string(calls_.get_dky_name) + " returned " + FlagName(flag), memory);
    if (!observer(t_out, ConstView(y_.Get(), size_), ConstView(yp_.Get(), size_)))
      return Finish(TerminationReason::kStoppedByObserver, solver_support::ObserverStopMessage(t_out), memory);
  }
  return Finish(TerminationReason::kSuccess, solver_support::ReachedMessage(summary_.t_reached_s), memory);
}

}  // namespace shotdyn::ode_form_run
