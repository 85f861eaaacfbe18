#include "solvers/common/fast_serial_ops.h"

#include <cmath>

#include "solvers/common/sundials_handles.h"

namespace shotdyn::sundials {
namespace {

// sqrt(Σ (x_i w_i)² / n), and with `id` only over the components with id_i > 0 (as
// N_VWrmsNormMask_Serial: n stays the full length). Four partial sums break the chain of
// dependent additions, so the compiler can keep them in flight and vectorise.
template <bool kMasked>
sunrealtype WrmsNorm(N_Vector x, N_Vector w, N_Vector id) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  const sunrealtype* wd = NV_DATA_S(w);
  const sunrealtype* idd = kMasked ? NV_DATA_S(id) : nullptr;
  sunrealtype s[4] = {0.0, 0.0, 0.0, 0.0};
  const auto term = [&](sunindextype i) {
    const sunrealtype p = xd[i] * wd[i];
    if constexpr (kMasked) return idd[i] > 0.0 ? p * p : 0.0;
    return p * p;
  };
  sunindextype i = 0;
  for (; i + 4 <= n; i += 4) {
    s[0] += term(i);
    s[1] += term(i + 1);
    s[2] += term(i + 2);
    s[3] += term(i + 3);
  }
  for (; i < n; ++i) s[0] += term(i);
  return std::sqrt(((s[0] + s[1]) + (s[2] + s[3])) / static_cast<sunrealtype>(n));
}

sunrealtype WrmsNormPlain(N_Vector x, N_Vector w) { return WrmsNorm<false>(x, w, nullptr); }
sunrealtype WrmsNormMasked(N_Vector x, N_Vector w, N_Vector id) { return WrmsNorm<true>(x, w, id); }

}  // namespace

void UseFastSerialOps(N_Vector v) {
  if (N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) throw SundialsError("UseFastSerialOps: not a serial vector");
  if (N_VEnableFusedOps_Serial(v, SUNTRUE) != 0) throw SundialsError("N_VEnableFusedOps_Serial failed");
  v->ops->nvwrmsnorm = WrmsNormPlain;
  v->ops->nvwrmsnormmask = WrmsNormMasked;
}

}  // namespace shotdyn::sundials
