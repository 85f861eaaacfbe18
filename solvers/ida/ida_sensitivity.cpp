#include "solvers/ida/ida_sensitivity_run.h"

#include <cmath>
#include <string>

#include "solvers/common/sundials_handles.h"

namespace shotdyn::ida_sensitivity {
namespace {

std::span<double> View(N_Vector v, size_t n) { return {N_VGetArrayPointer(v), n}; }

int ToFlag(EvalStatus status) {
  switch (status) {
    case EvalStatus::kOk: return 0;
    case EvalStatus::kRecoverable: return 1;
    case EvalStatus::kFatal: return -1;
  }
  return -1;
}

}  // namespace

Run::Run(void* ida, SUNContext context, const SensitivityRequest& request, double t0, N_Vector y_template,
         IDASensResFn residual, double rtol, N_Vector atol)
    : request_(request), count_(request.system->ParameterCount()),
      n_(static_cast<size_t>(request.system->System().Size())) {
  using sundials::Check;
  (void)context;
  ys_ = N_VCloneVectorArray(count_, y_template);
  yps_ = N_VCloneVectorArray(count_, y_template);
  if (ys_ == nullptr || yps_ == nullptr) throw sundials::SundialsError("N_VCloneVectorArray failed");
  for (int i = 0; i < count_; ++i) request_.system->InitialSensitivity(i, t0, View(ys_[i], n_), View(yps_[i], n_));
  Check(IDASensInit(ida, count_, request_.simultaneous ? IDA_SIMULTANEOUS : IDA_STAGGERED, residual, ys_, yps_),
        "IDASensInit");
  pbar_.resize(static_cast<size_t>(count_));
  for (int i = 0; i < count_; ++i) pbar_[static_cast<size_t>(i)] = request_.system->ParameterScale(i);
  // Tolerances of s_i: the state's, scaled by 1/pbar_i (IDAS' estimated tolerances), times
  // the request's factor.
  Check(IDASetSensParams(ida, nullptr, pbar_.data(), nullptr), "IDASetSensParams");
  if (request_.tolerance_factor == 1.0) {
    Check(IDASensEEtolerances(ida), "IDASensEEtolerances");
  } else {
    if (!(request_.tolerance_factor > 0.0) || !std::isfinite(request_.tolerance_factor))
      throw sundials::SundialsError("the sensitivity tolerance factor must be positive and finite");
    atol_s_ = N_VCloneVectorArray(count_, y_template);
    if (atol_s_ == nullptr) throw sundials::SundialsError("N_VCloneVectorArray failed");
    for (int i = 0; i < count_; ++i)
      N_VScale(request_.tolerance_factor / pbar_[static_cast<size_t>(i)], atol, atol_s_[i]);
    Check(IDASensSVtolerances(ida, request_.tolerance_factor * rtol, atol_s_), "IDASensSVtolerances");
  }
  Check(IDASetSensErrCon(ida, request_.error_control ? SUNTRUE : SUNFALSE), "IDASetSensErrCon");
}

Run::~Run() {
  if (atol_s_ != nullptr) N_VDestroyVectorArray(atol_s_, count_);
  if (ys_ != nullptr) N_VDestroyVectorArray(ys_, count_);
  if (yps_ != nullptr) N_VDestroyVectorArray(yps_, count_);
}

int Run::Residual(sunrealtype t, N_Vector y, N_Vector yp, N_Vector residual, N_Vector* ys, N_Vector* yps,
                  N_Vector* rs) const {
  std::vector<std::span<const double>> s, sp;
  std::vector<std::span<double>> out;
  s.reserve(static_cast<size_t>(count_));
  sp.reserve(static_cast<size_t>(count_));
  out.reserve(static_cast<size_t>(count_));
  for (int i = 0; i < count_; ++i) {
    s.emplace_back(View(ys[i], n_));
    sp.emplace_back(View(yps[i], n_));
    out.emplace_back(View(rs[i], n_));
  }
  // IDAS' resval: F at (t, y, y'), evaluated by IDAS before it calls this (measured bitwise
  // equal to the model's residual there in every call of a rifled-round run, staggered and
  // simultaneous), so AffineSensitivity's ∂F/∂p secant does not evaluate it again.
  return ToFlag(request_.system->SensitivityResidual(t, View(y, n_), View(yp, n_), View(residual, n_), s, sp, out));
}

int Run::Observe(void* ida, double t, bool initial) {
  int flag = 0;
  if (initial) {
    // IDA_ILL_INPUT when IDACalcIC did not run: then the given initial values stand.
    if (IDAGetSensConsistentIC(ida, ys_, yps_) < 0) flag = 0;
  } else {
    sunrealtype t_returned = t;
    flag = IDAGetSens(ida, &t_returned, ys_);
    if (flag < 0) return flag;
    flag = IDAGetSensDky(ida, t, 1, yps_);  // s'_i at t, from the same interpolating polynomial
    if (flag < 0) return flag;
  }
  if (request_.statistics != nullptr) {
    SensitivityStatistics& st = *request_.statistics;
    IDAGetSensNumResEvals(ida, &st.residual_calls);
    IDAGetSensNumNonlinSolvIters(ida, &st.newton_iterations);
    IDAGetSensNumNonlinSolvConvFails(ida, &st.convergence_failures);
    IDAGetSensNumErrTestFails(ida, &st.error_test_failures);
  }
  if (request_.observer) {
    std::vector<std::span<const double>> s, sp;
    for (int i = 0; i < count_; ++i) {
      s.emplace_back(View(ys_[i], n_));
      sp.emplace_back(View(yps_[i], n_));
    }
    request_.observer(t, s, sp);
  }
  return flag;
}

}  // namespace shotdyn::ida_sensitivity
