#include "solvers/ida/ida_error_log.h"

#include <cmath>

#include "solvers/common/solver_support.h"
#include "solvers/common/sundials_support.h"
#include "solvers/ida/ida_failure_cause.h"

namespace shotdyn {

using solver_support::MessageNumber;
using sundials::ConstView;

void ErrorLog::Record(void* ida, const sundials::Context& context, N_Vector y) {
  const auto n = static_cast<sunindextype>(system_.Size());
  if (!weights_) {
    weights_ = sundials::MakeSerialVector(n, context);
    errors_ = sundials::MakeSerialVector(n, context);
  }
  if (IDAGetErrWeights(ida, weights_.Get()) < 0 || IDAGetEstLocalErrors(ida, errors_.Get()) < 0) return;
  const auto w = ConstView(weights_.Get(), static_cast<size_t>(n));
  const auto e = ConstView(errors_.Get(), static_cast<size_t>(n));
  const auto yv = ConstView(y, static_cast<size_t>(n));
  ranked_.clear();
  double sum = 0.0;
  int counted = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    if (system_.IsAlgebraic(static_cast<int>(i))) continue;  // suppressed from the error test
    const double value = std::abs(e[i] * w[i]);
    sum += value * value;
    ++counted;
    ranked_.emplace_back(value, static_cast<int>(i));
  }
  const auto k = std::min<size_t>(static_cast<size_t>(top_), ranked_.size());
  std::partial_sort(ranked_.begin(), ranked_.begin() + static_cast<std::ptrdiff_t>(k), ranked_.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  long steps = 0;
  int order = 0;
  double t = 0.0;
  double h = 0.0;
  IDAGetNumSteps(ida, &steps);
  IDAGetLastOrder(ida, &order);
  IDAGetCurrentTime(ida, &t);
  IDAGetLastStep(ida, &h);
  const double wrms = counted > 0 ? std::sqrt(sum / counted) : 0.0;
  for (size_t r = 0; r < k; ++r) {
    const int i = ranked_[r].second;
    out_ << steps << ',' << MessageNumber(t) << ',' << MessageNumber(h) << ',' << order << ',' << r << ','
         << ComponentLabel(system_, i) << ',' << MessageNumber(ranked_[r].first) << ','
         << MessageNumber(yv[static_cast<size_t>(i)]) << ',' << MessageNumber(wrms) << '\n';
  }
}

int SolveLogged(void* ida, double t_out, sunrealtype& t_returned, N_Vector y, N_Vector yp, long max_steps,
                ErrorLog& log, const sundials::Context& context) {
  long start = 0;
  IDAGetNumSteps(ida, &start);
  int flag = IDA_SUCCESS;
  while (t_returned < t_out) {
    long steps = 0;
    IDAGetNumSteps(ida, &steps);
    if (steps - start >= max_steps) return IDA_TOO_MUCH_WORK;
    flag = IDASolve(ida, t_out, &t_returned, y, yp, IDA_ONE_STEP);
    if (flag < 0) return flag;
    log.Record(ida, context, y);
    if (flag == IDA_TSTOP_RETURN) break;
  }
  if (t_returned > t_out) {
    if (const int dky = IDAGetDky(ida, t_out, 0, y); dky < 0) return dky;
    if (const int dky = IDAGetDky(ida, t_out, 1, yp); dky < 0) return dky;
    t_returned = t_out;
  }
  return flag;
}

}  // namespace shotdyn
