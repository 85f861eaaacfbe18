#include "lib/analysis/grid_convergence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace shotdyn {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Orders above this are not resolvable in double precision for any useful ratio
// (r^p − 1 ≈ r^p: a fine difference below 2^-40 of the coarse one at r = 2); such a
// triple is taken as converged.
constexpr double kMaxOrder = 40.0;

// ln(e32 / e21) as a function of the order for the model f = f_ext + C h^p:
// g(p) = p ln r21 + ln(r32^p − 1) − ln(r21^p − 1), increasing in p (its derivative is
// φ(ln r32) − ln r21 / (r21^p − 1) with φ(a) = a / (1 − e^{−pa}) ≥ 1/p ≥ ln r21 / (r21^p − 1)).
double LogRatioAtOrder(double p, double ln_r21, double ln_r32) {
  return p * ln_r21 + std::log(std::expm1(p * ln_r32)) - std::log(std::expm1(p * ln_r21));
}

// The p > 0 with g(p) = ln ρ, by bisection (g is monotone; bisection needs no derivative
// and cannot leave the bracket). NaN when ln ρ ≤ g(0+) (no positive order), +∞ above g(kMaxOrder).
double SolveOrder(double log_ratio, double ln_r21, double ln_r32) {
  if (std::abs(ln_r21 - ln_r32) <= 1e-14 * ln_r21) {  // constant ratio: p = ln ρ / ln r exactly
    const double p = log_ratio / ln_r21;
    if (!(p > 0)) return kNaN;
    return p > kMaxOrder ? std::numeric_limits<double>::infinity() : p;
  }
  const double g0 = std::log(ln_r32 / ln_r21);  // lim p→0+ g(p)
  if (!(log_ratio > g0)) return kNaN;
  if (log_ratio > LogRatioAtOrder(kMaxOrder, ln_r21, ln_r32)) return std::numeric_limits<double>::infinity();
  double lo = 0.0, hi = kMaxOrder;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (LogRatioAtOrder(mid, ln_r21, ln_r32) < log_ratio ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

const char* ToString(ConvergenceKind kind) {
  switch (kind) {
    case ConvergenceKind::kMonotone: return "monotone";
    case ConvergenceKind::kConverged: return "converged";
    case ConvergenceKind::kOscillatory: return "oscillatory";
    case ConvergenceKind::kDivergent: return "divergent";
  }
  return "?";
}

std::vector<TripleConvergence> AnalyseGridConvergence(std::span<const double> values, std::span<const double> h,
                                                      const GridConvergenceOptions& options) {
  if (values.size() < 3) throw std::invalid_argument("grid convergence needs at least 3 meshes, got " +
                                                     std::to_string(values.size()));
  if (h.size() != values.size())
    throw std::invalid_argument("grid convergence: " + std::to_string(h.size()) + " mesh sizes for " +
                                std::to_string(values.size()) + " values");
  for (size_t i = 0; i < h.size(); ++i) {
    if (!(h[i] > 0) || !std::isfinite(h[i])) throw std::invalid_argument("grid convergence: mesh sizes must be positive");
    if (i > 0 && !(h[i] > h[i - 1]))
      throw std::invalid_argument("grid convergence: mesh sizes must increase strictly (finest first)");
    if (!std::isfinite(values[i])) throw std::invalid_argument("grid convergence: a value is not finite");
  }
  if (!(options.scale >= 0) || !(options.noise >= 0) || !(options.safety_factor > 0))
    throw std::invalid_argument("grid convergence: scale and noise must be ≥ 0, the safety factor > 0");

  std::vector<TripleConvergence> out;
  for (size_t k = 0; k + 2 < values.size(); ++k) {
    const double f1 = values[k], f2 = values[k + 1], f3 = values[k + 2];
    TripleConvergence t;
    t.finest = k;
    t.r21 = h[k + 1] / h[k];
    t.r32 = h[k + 2] / h[k + 1];
    t.e21 = f2 - f1;
    t.e32 = f3 - f2;
    t.scale = options.scale > 0 ? options.scale : std::abs(f1);
    t.order = t.richardson = t.gci_fine = kNaN;
    const double noise = options.noise > 0 ? options.noise
                                           : 64 * std::numeric_limits<double>::epsilon() *
                                                 std::max({std::abs(f1), std::abs(f2), std::abs(f3), t.scale});
    if (std::abs(t.e21) <= noise) {
      t.kind = ConvergenceKind::kConverged;
      t.richardson = f1;
      t.gci_fine = 0.0;
    } else if (std::abs(t.e32) <= noise) {
      t.kind = ConvergenceKind::kDivergent;  // the coarse pair agrees, the fine one does not
    } else if ((t.e21 > 0) != (t.e32 > 0)) {
      t.kind = ConvergenceKind::kOscillatory;
    } else {
      const double p = SolveOrder(std::log(t.e32 / t.e21), std::log(t.r21), std::log(t.r32));
      if (std::isnan(p)) {
        t.kind = ConvergenceKind::kDivergent;
      } else if (std::isinf(p)) {
        t.kind = ConvergenceKind::kConverged;  // the fine difference below 2^-40 of the coarse one
        t.richardson = f1;
        t.gci_fine = 0.0;
      } else {
        t.kind = ConvergenceKind::kMonotone;
        t.order = p;
        const double rp1 = std::expm1(p * std::log(t.r21));  // r21^p − 1
        t.richardson = f1 - t.e21 / rp1;
        t.gci_fine = t.scale > 0 ? options.safety_factor * std::abs(t.e21 / t.scale) / rp1 : kNaN;
      }
    }
    out.push_back(t);
  }
  return out;
}

std::vector<TripleConvergence> AnalyseGridConvergence(std::span<const double> values, double ratio,
                                                      const GridConvergenceOptions& options) {
  if (!(ratio > 1) || !std::isfinite(ratio))
    throw std::invalid_argument("grid convergence: the refinement ratio must be > 1");
  std::vector<double> h(values.size());
  for (size_t i = 0; i < h.size(); ++i) h[i] = std::pow(ratio, static_cast<double>(i));
  return AnalyseGridConvergence(values, h, options);
}

}  // namespace shotdyn
