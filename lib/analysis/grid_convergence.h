#pragma once
// Grid convergence of one quantity computed on a sequence of successively refined meshes:
// the observed order, the Richardson-extrapolated value and Roache's grid convergence index
// (GCI), for each consecutive triple of meshes (P. J. Roache, "Quantification of
// uncertainty in computational fluid dynamics", Annu. Rev. Fluid Mech. 29, 1997; with a
// refinement ratio that may differ between the two pairs, I. B. Celik et al., "Procedure
// for estimation and reporting of uncertainty due to discretization in CFD applications",
// J. Fluids Eng. 130, 2008).
//
// Model: f(h) = f_ext + C h^p. With f1 on the finest mesh (h1 < h2 < h3),
// e21 = f2 − f1, e32 = f3 − f2 and r21 = h2 / h1, r32 = h3 / h2:
//
//   e32 / e21 = r21^p (r32^p − 1) / (r21^p − 1)     (= r^p when r21 = r32 = r)
//   f_ext     = f1 + (f1 − f2) / (r21^p − 1)
//   GCI_fine  = Fs · |e21 / scale| / (r21^p − 1),   Fs = 1.25
//
// The relative error in the GCI is measured against a caller-supplied `scale` rather than
// |f1|: a quantity that is near zero on this case (a yaw rate of a round that mostly
// pitches) would otherwise get an enormous GCI from a tiny absolute error. The caller
// says what the scale is (e.g. the largest transverse rate of the round) and reports it.
//
// The order is only defined when the three values converge monotonically: e21 and e32 of
// the same sign and the fine difference the smaller (in the sense of the formula above,
// p > 0). A triple whose differences change sign (oscillatory) or grow on refinement
// (divergent) is reported as such with no order, Richardson value or GCI (NaN). When the
// fine difference is at the noise level (|e21| ≤ noise), the triple is "converged": GCI 0,
// f_ext = f1, no order.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace shotdyn {

enum class ConvergenceKind {
  kMonotone,     ///< monotone convergence: order, Richardson value and GCI defined
  kConverged,    ///< |f2 − f1| at the noise level: nothing left to extrapolate
  kOscillatory,  ///< e21 and e32 of opposite signs
  kDivergent,    ///< same signs but the differences do not shrink at any positive order
};

/// "monotone", "converged", "oscillatory", "divergent".
[[nodiscard]] const char* ToString(ConvergenceKind kind);

struct GridConvergenceOptions {
  double safety_factor = 1.25;  ///< Fs: Roache's value for a study of three or more meshes
  /// The value against which GCI is relative (> 0); 0 = |f1| of each triple.
  double scale = 0.0;
  /// A difference |f2 − f1| at most this [the quantity's unit] is noise (≥ 0): the triple
  /// is then kConverged. 0 = 64 ε · max(|f1|, |f2|, |f3|, scale), round-off only.
  double noise = 0.0;
};

/// One triple of consecutive meshes: values f1 (finest), f2, f3 at sizes h1 < h2 < h3.
struct TripleConvergence {
  size_t finest = 0;  ///< index of f1 in the sequence passed in
  ConvergenceKind kind = ConvergenceKind::kDivergent;
  double r21 = 0.0, r32 = 0.0;   ///< refinement ratios h2 / h1, h3 / h2
  double e21 = 0.0, e32 = 0.0;   ///< f2 − f1, f3 − f2
  double order = 0.0;            ///< observed order p (NaN unless kMonotone)
  double richardson = 0.0;       ///< f_ext (NaN unless kMonotone or kConverged)
  double gci_fine = 0.0;         ///< GCI_fine, relative to `scale` (NaN unless kMonotone; 0 when kConverged)
  double scale = 0.0;            ///< the scale used
};

/// Analyses every consecutive triple of `values`, ordered finest first, at mesh sizes
/// `h` (same length, strictly increasing; any unit, only ratios matter). Throws
/// std::invalid_argument for fewer than 3 values, sizes of another length, sizes not
/// strictly increasing or not positive, a negative scale or noise, or a non-finite value.
[[nodiscard]] std::vector<TripleConvergence> AnalyseGridConvergence(std::span<const double> values,
                                                                    std::span<const double> h,
                                                                    const GridConvergenceOptions& options = {});

/// The same with a constant refinement ratio r > 1 (h_k = r^k).
[[nodiscard]] std::vector<TripleConvergence> AnalyseGridConvergence(std::span<const double> values, double ratio,
                                                                    const GridConvergenceOptions& options = {});

}  // namespace shotdyn
