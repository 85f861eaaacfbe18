#include "solvers/ida/ida_failure_cause.h"

#include <idas/idas.h>

#include <cmath>

#include "solvers/common/solver_support.h"
#include "solvers/common/sundials_support.h"

namespace shotdyn {

using solver_support::MessageNumber;
using sundials::ConstView;

std::string ComponentLabel(const DaeSystem& system, std::ptrdiff_t i) {
  const std::string name = system.ComponentName(static_cast<int>(i));
  return name.empty() ? "component " + std::to_string(i) : name;
}

std::string LikelyCause(int flag, void* ida, const DaeSystem& system, const sundials::Context& context) {
  if ((flag == IDA_LSETUP_FAIL || flag == IDA_LSOLVE_FAIL) && system.HasAlgebraic())
    return "the Newton matrix could not be factored; with constraint pins or spin drives this usually means "
           "constraints that cannot all be met (redundant or contradictory ones on the same node)";
  if (flag != IDA_ERR_FAIL && flag != IDA_TOO_MUCH_WORK) return {};  // estimates are stale after a Newton failure
  try {
    const auto n = static_cast<sunindextype>(system.Size());
    const sundials::Vector weights = sundials::MakeSerialVector(n, context);
    const sundials::Vector errors = sundials::MakeSerialVector(n, context);
    if (IDAGetErrWeights(ida, weights.Get()) < 0 || IDAGetEstLocalErrors(ida, errors.Get()) < 0) return {};
    const auto w = ConstView(weights.Get(), static_cast<size_t>(n));
    const auto e = ConstView(errors.Get(), static_cast<size_t>(n));
    std::ptrdiff_t worst = -1;
    double worst_value = 0.0;
    for (size_t i = 0; i < w.size(); ++i) {
      if (system.IsAlgebraic(static_cast<int>(i))) continue;  // kept out of the error test
      const double value = std::abs(e[i] * w[i]);
      if (std::isfinite(value) && value > worst_value) {
        worst_value = value;
        worst = static_cast<std::ptrdiff_t>(i);
      }
    }
    if (worst < 0) return {};
    return "the step size is limited most by " + ComponentLabel(system, worst) +
           " (weighted local error estimate " + MessageNumber(worst_value) + "; 1 = at its tolerance)";
  } catch (...) {
    return {};  // a diagnostic must not turn a reported failure into a crash
  }
}

}  // namespace shotdyn
