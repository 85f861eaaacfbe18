#include "lib/dae/affine_sensitivity.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lib/io/number_text.h"

namespace shotdyn {
namespace {

using Index = CscPattern::Index;

/// A deterministic disturbance of a state, of a size typical of each component's unit, so
/// that elastic, contact and damping terms are all away from their (often zero) values at
/// the stress-free initial state.
double Disturbance(ComponentKind kind, size_t i) {
  const double shape = std::sin(1.3 * static_cast<double>(i) + 0.7);
  switch (kind) {
    case ComponentKind::kPosition: return 1e-4 * shape;         // 0.1 mm
    case ComponentKind::kVelocity: return 1e-1 * shape;         // 0.1 m/s
    case ComponentKind::kOrientation: return 1e-3 * shape;      // ~2 mrad
    case ComponentKind::kAngularVelocity: return 1.0 * shape;   // 1 rad/s
    case ComponentKind::kMultiplier: return 1.0 * shape;
    case ComponentKind::kEnergy: return 1.0 * shape;            // 1 J (an energy audit's work state)
  }
  return 0.0;
}

/// The scale below which a component's size does not set the difference step: a thousand
/// times a typical absolute tolerance of its kind (SolverOptions' defaults), so a component
/// that sits at zero (a transverse position of a straight shot) is moved by 1e-6 of a
/// micrometre-sized scale, not by nothing.
double DirectionFloor(ComponentKind kind) {
  switch (kind) {
    case ComponentKind::kPosition: return 1e-6;         // m
    case ComponentKind::kVelocity: return 1e-3;         // m/s
    case ComponentKind::kOrientation: return 1e-6;      // quaternion component
    case ComponentKind::kAngularVelocity: return 1.0;   // rad/s
    case ComponentKind::kMultiplier: return 1.0;
    case ComponentKind::kEnergy: return 1.0;            // J
  }
  return 1.0;
}

// Relative size of the largest component of h s against its scale. The central difference's
// truncation is O(kCentralStep²) relative in that component; its rounding is eps / δ_j in a
// component j that moves by δ_j of its scale, and δ_j can be far below kCentralStep where
// s_j is relatively small, or where a residual term is a small difference of large ones (the
// engraved rifling's torque (J/τ)(ω_x − k v_x), ω_x ≈ 7500 rad/s). Measured on the rifled
// 30 mm round (12 elements, rtol 1e-8, E): at 1e-6 and 1e-4 the noise kept IDAS' staggered
// Newton iteration from converging (5513 and 121 convergence failures, 12 733 and 8580 steps),
// at 1e-3, 3e-3 and 1e-2 it converged as with the exact Jacobian product (14 failures,
// 8646 steps) and the launch derivatives agreed with that product's within 1e-5. The forward
// difference at 1e-4 had 185 failures and was 0.3 % off in the pitch rate's derivative, at
// 1e-5 1014 failures (docs/solvers.md).
constexpr double kCentralStep = 1e-3;
constexpr double kForwardStep = 1e-4;

bool Equal(std::span<const double> a, const std::vector<double>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
}

}  // namespace

bool ParseJacobianActionMethod(std::string_view name, JacobianActionMethod& method) {
  if (name == "central") method = JacobianActionMethod::kCentralDifference;
  else if (name == "forward") method = JacobianActionMethod::kForwardDifference;
  else if (name == "jacobian") method = JacobianActionMethod::kJacobian;
  else return false;
  return true;
}

const char* JacobianActionMethodName(JacobianActionMethod method) {
  switch (method) {
    case JacobianActionMethod::kCentralDifference: return "central";
    case JacobianActionMethod::kForwardDifference: return "forward";
    case JacobianActionMethod::kJacobian: return "jacobian";
  }
  return "central";
}

AffineSensitivity::AffineSensitivity(const DaeSystem& base, std::vector<AffineParameter> parameters, double t0,
                                     JacobianActionMethod method, std::vector<double> check_times)
    : base_(base), parameters_(std::move(parameters)), method_(method) {
  const auto n = static_cast<size_t>(base_.Size());
  for (const AffineParameter& p : parameters_) {
    if (!p.shifted || !p.shifted_twice)
      throw std::invalid_argument("sensitivity parameter " + p.key + ": its shifted systems are missing");
    if (p.step == 0.0 || !std::isfinite(p.step))
      throw std::invalid_argument("sensitivity parameter " + p.key + ": the step must be finite and non-zero");
    for (const DaeSystem* s : {p.shifted.get(), p.shifted_twice.get()}) {
      if (static_cast<size_t>(s->Size()) != n || s->JacobianPattern().NonZeros() != base_.JacobianPattern().NonZeros())
        throw NotAffineError(p.key, "sensitivity parameter " + p.key +
                                        " changes the model's size or sparsity pattern: it cannot be differentiated");
    }
  }
  rate_diagonal_.assign(n, 0.0);
  has_rate_diagonal_ = base_.RateDiagonal(rate_diagonal_);
  const auto nnz = static_cast<size_t>(base_.JacobianPattern().NonZeros());
  jac_y_.assign(nnz, 0.0);
  jac_yp_.assign(nnz, 0.0);
  jac_one_.assign(nnz, 0.0);
  r_base_.assign(n, 0.0);
  r_shifted_.assign(n, 0.0);
  y_plus_.assign(n, 0.0);
  yp_plus_.assign(n, 0.0);
  r_plus_.assign(n, 0.0);
  r_minus_.assign(n, 0.0);
  dfdp_.assign(parameters_.size(), std::vector<double>(n, 0.0));
  for (AffineParameter& p : parameters_) {
    CheckAffine(p, t0, check_times);
    p.shifted_twice.reset();
  }
}

AffineSensitivity::~AffineSensitivity() = default;

double AffineSensitivity::ParameterScale(int i) const {
  const AffineParameter& p = Parameter(i);
  return p.value != 0.0 ? std::abs(p.value) : std::abs(p.step);
}

void AffineSensitivity::CheckAffine(const AffineParameter& p, double t0, const std::vector<double>& check_times) const {
  const auto n = static_cast<size_t>(base_.Size());
  const DaeSystem* systems[3] = {&base_, p.shifted.get(), p.shifted_twice.get()};
  std::vector<double> y[3], yp[3], r[3];
  for (int k = 0; k < 3; ++k) {
    y[k].assign(n, 0.0);
    yp[k].assign(n, 0.0);
    systems[k]->InitialState(t0, y[k], yp[k]);
  }
  // The initial state must be affine in p too: s0 is taken from it as a secant.
  double second = 0.0, first = 0.0, size = 0.0;
  for (size_t j = 0; j < n; ++j) {
    second = std::max(second, std::abs(y[2][j] - 2.0 * y[1][j] + y[0][j]));
    first = std::max(first, std::abs(y[1][j] - y[0][j]));
    size = std::max({size, std::abs(y[0][j]), std::abs(y[1][j]), std::abs(y[2][j])});
  }
  // Rounding of three states of magnitude `size`: a few ulps of it.
  const double eps = std::numeric_limits<double>::epsilon();
  if (second > 64.0 * eps * size + 1e-9 * first)
    throw NotAffineError(p.key, "sensitivity parameter " + p.key +
                                    ": the initial state is not affine in it (second difference " +
                                    FormatSignificant(second, 3) + "), so it cannot be differentiated exactly");
  std::vector<double> times = {t0};
  times.insert(times.end(), check_times.begin(), check_times.end());
  bool depends = false, evaluated = false;
  for (const double amplitude : {1.0, 10.0}) {
    // The residual on the base's initial state, disturbed, in all three systems.
    std::vector<double> ys(y[0]), yps(yp[0]);
    for (size_t j = 0; j < n; ++j) {
      const ComponentKind kind = base_.Kinds()[j];
      ys[j] += amplitude * Disturbance(kind, j);
      yps[j] += amplitude * Disturbance(kind, j + n);
    }
    for (const double t : times) {
      bool ok = true;
      for (int k = 0; k < 3 && ok; ++k) {
        r[k].assign(n, 0.0);
        ok = systems[k]->Residual(t, ys, yps, r[k]) == EvalStatus::kOk;
      }
      if (!ok) continue;  // e.g. too deep a band penetration at the larger disturbance
      evaluated = true;
      second = first = size = 0.0;
      for (size_t j = 0; j < n; ++j) {
        second = std::max(second, std::abs(r[2][j] - 2.0 * r[1][j] + r[0][j]));
        first = std::max(first, std::abs(r[1][j] - r[0][j]));
        size = std::max({size, std::abs(r[0][j]), std::abs(r[1][j]), std::abs(r[2][j])});
      }
      // Affine: the second difference is rounding only (a few ulps of the largest residual
      // entry, 64 eps covers the sums inside F); a nonlinear dependence shows at the size
      // of the first difference (for p²: second = 2Δ²/p² · first-scale, here ~ first).
      if (second > 64.0 * eps * size + 1e-9 * first)
        throw NotAffineError(p.key, "sensitivity parameter " + p.key +
                                        ": the residual is not affine in it (relative second difference " +
                                        FormatSignificant(second / first, 3) +
                                        "); only parameters that enter the residual linearly can be differentiated "
                                        "exactly");
      depends = depends || first > 0.0;
    }
  }
  if (!evaluated)
    throw NotAffineError(p.key, "sensitivity parameter " + p.key + ": the residual fails at every check state");
  if (!depends)
    throw NotAffineError(p.key, "sensitivity parameter " + p.key +
                                    ": the residual does not depend on it (nothing to differentiate)");
}

void AffineSensitivity::InitialSensitivity(int i, double t0, std::span<double> s0, std::span<double> sp0) const {
  const AffineParameter& p = Parameter(i);
  const auto n = static_cast<size_t>(base_.Size());
  std::vector<double> y0(n), yp0(n), y1(n), yp1(n);
  base_.InitialState(t0, y0, yp0);
  p.shifted->InitialState(t0, y1, yp1);
  for (size_t j = 0; j < n; ++j) {
    s0[j] = (y1[j] - y0[j]) / p.step;
    sp0[j] = (yp1[j] - yp0[j]) / p.step;
  }
}

EvalStatus AffineSensitivity::ParameterDerivative(int i, double t, std::span<const double> y,
                                                  std::span<const double> yp, std::span<double> out) const {
  const AffineParameter& p = Parameter(i);
  // r_minus_, not r_base_: that one belongs to the cache of EvaluateParameterDerivatives.
  if (const EvalStatus st = base_.Residual(t, y, yp, r_minus_); st != EvalStatus::kOk) return st;
  if (const EvalStatus st = p.shifted->Residual(t, y, yp, out); st != EvalStatus::kOk) return st;
  for (size_t j = 0; j < out.size(); ++j) out[j] = (out[j] - r_minus_[j]) / p.step;
  return EvalStatus::kOk;
}

EvalStatus AffineSensitivity::EvaluateJacobians(double t, std::span<const double> y,
                                                std::span<const double> yp) const {
  // IDAS' staggered corrector calls the sensitivity residual several times at the same
  // converged (t, y, y'): the Jacobian there is the same, so it is kept (an exact reuse).
  if (jacobian_valid_ && t == jacobian_t_ && std::equal(y.begin(), y.end(), jacobian_y_.begin()) &&
      std::equal(yp.begin(), yp.end(), jacobian_yp_.begin())) {
    ++jacobian_reuses_;
    return EvalStatus::kOk;
  }
  jacobian_valid_ = false;
  ++jacobian_evaluations_;
  if (const EvalStatus st = base_.Jacobian(t, y, yp, 0.0, jac_y_); st != EvalStatus::kOk) return st;
  jacobian_t_ = t;
  jacobian_y_.assign(y.begin(), y.end());
  jacobian_yp_.assign(yp.begin(), yp.end());
  if (!has_rate_diagonal_) {
    // ∂F/∂y' = J(1) − J(0): J is affine in cj by definition.
    if (const EvalStatus st = base_.Jacobian(t, y, yp, 1.0, jac_one_); st != EvalStatus::kOk) return st;
    for (size_t k = 0; k < jac_yp_.size(); ++k) jac_yp_[k] = jac_one_[k] - jac_y_[k];
  }
  jacobian_valid_ = true;
  return EvalStatus::kOk;
}

void AffineSensitivity::Multiply(std::span<const double> s, std::span<const double> sp, std::span<double> out) const {
  const CscPattern& pattern = base_.JacobianPattern();
  const std::span<const Index> cols = pattern.ColumnPointers();
  const std::span<const Index> rows = pattern.RowIndices();
  std::fill(out.begin(), out.end(), 0.0);
  for (size_t c = 0; c + 1 < cols.size(); ++c) {
    const double sc = s[c], spc = sp[c];
    for (Index k = cols[c]; k < cols[c + 1]; ++k) {
      const auto uk = static_cast<size_t>(k);
      out[static_cast<size_t>(rows[uk])] += jac_y_[uk] * sc + (has_rate_diagonal_ ? 0.0 : jac_yp_[uk] * spc);
    }
  }
  if (has_rate_diagonal_)
    for (size_t j = 0; j < out.size(); ++j) out[j] += rate_diagonal_[j] * sp[j];
}

EvalStatus AffineSensitivity::DirectionalDifference(double t, std::span<const double> y,
                                                    std::span<const double> yp, std::span<const double> s,
                                                    std::span<const double> sp, std::span<double> out) const {
  const auto n = y.size();
  const std::vector<ComponentKind>& kinds = base_.Kinds();
  // The step: the largest |s_j| / (|y_j| + floor) (and of s' where y' is perturbed too).
  double ratio = 0.0;
  for (size_t j = 0; j < n; ++j) {
    const double floor = DirectionFloor(kinds[j]);
    ratio = std::max(ratio, std::abs(s[j]) / (std::abs(y[j]) + floor));
    if (!has_rate_diagonal_) ratio = std::max(ratio, std::abs(sp[j]) / (std::abs(yp[j]) + floor));
  }
  if (ratio == 0.0 || !std::isfinite(ratio)) {
    // s = 0 (a parameter that has not acted yet): the product is D s' (or exactly 0).
    for (size_t j = 0; j < n; ++j) out[j] = has_rate_diagonal_ ? rate_diagonal_[j] * sp[j] : 0.0;
    return std::isfinite(ratio) ? EvalStatus::kOk : EvalStatus::kRecoverable;
  }
  const bool central = method_ == JacobianActionMethod::kCentralDifference;
  const double h = (central ? kCentralStep : kForwardStep) / ratio;
  constexpr double kSigns[2] = {1.0, -1.0};
  for (int side = 0; side < (central ? 2 : 1); ++side) {
    const double sign = kSigns[side];
    for (size_t j = 0; j < n; ++j) {
      y_plus_[j] = y[j] + sign * h * s[j];
      yp_plus_[j] = has_rate_diagonal_ ? yp[j] : yp[j] + sign * h * sp[j];
    }
    ++residual_evaluations_;
    if (const EvalStatus st = base_.Residual(t, y_plus_, yp_plus_, sign > 0.0 ? r_plus_ : r_minus_);
        st != EvalStatus::kOk)
      return st;
  }
  // Forward: F(y, y') is the cached base residual (EvaluateParameterDerivatives ran first).
  const std::vector<double>& r_minus = central ? r_minus_ : r_base_;
  const double inverse = 1.0 / (central ? 2.0 * h : h);
  for (size_t j = 0; j < n; ++j)
    out[j] = (r_plus_[j] - r_minus[j]) * inverse + (has_rate_diagonal_ ? rate_diagonal_[j] * sp[j] : 0.0);
  return EvalStatus::kOk;
}

EvalStatus AffineSensitivity::JacobianAction(double t, std::span<const double> y, std::span<const double> yp,
                                             std::span<const double> s, std::span<const double> sp,
                                             std::span<double> out) const {
  if (method_ == JacobianActionMethod::kJacobian) {
    if (const EvalStatus st = EvaluateJacobians(t, y, yp); st != EvalStatus::kOk) return st;
    Multiply(s, sp, out);
    return EvalStatus::kOk;
  }
  if (method_ == JacobianActionMethod::kForwardDifference)
    if (const EvalStatus st = EvaluateParameterDerivatives(t, y, yp); st != EvalStatus::kOk) return st;
  return DirectionalDifference(t, y, yp, s, sp, out);
}

EvalStatus AffineSensitivity::EvaluateParameterDerivatives(double t, std::span<const double> y,
                                                           std::span<const double> yp,
                                                           std::span<const double> residual) const {
  // IDAS' staggered corrector calls the sensitivity residual once per iteration at the same
  // converged (t, y, y'): ∂F/∂p is the same there, so it is kept (an exact reuse).
  if (derivatives_valid_ && t == derivatives_t_ && Equal(y, derivatives_y_) && Equal(yp, derivatives_yp_))
    return EvalStatus::kOk;
  derivatives_valid_ = false;
  if (residual.size() == r_base_.size()) {
    std::copy(residual.begin(), residual.end(), r_base_.begin());
  } else {
    ++residual_evaluations_;
    if (const EvalStatus st = base_.Residual(t, y, yp, r_base_); st != EvalStatus::kOk) return st;
  }
  for (size_t i = 0; i < parameters_.size(); ++i) {
    const AffineParameter& p = parameters_[i];
    ++residual_evaluations_;
    if (const EvalStatus st = p.shifted->Residual(t, y, yp, r_shifted_); st != EvalStatus::kOk) return st;
    for (size_t j = 0; j < r_shifted_.size(); ++j) dfdp_[i][j] = (r_shifted_[j] - r_base_[j]) / p.step;
  }
  derivatives_t_ = t;
  derivatives_y_.assign(y.begin(), y.end());
  derivatives_yp_.assign(yp.begin(), yp.end());
  derivatives_valid_ = true;
  return EvalStatus::kOk;
}

EvalStatus AffineSensitivity::SensitivityResidual(double t, std::span<const double> y, std::span<const double> yp,
                                                  std::span<const double> residual,
                                                  std::span<const std::span<const double>> s,
                                                  std::span<const std::span<const double>> sp,
                                                  std::span<const std::span<double>> out) const {
  if (const EvalStatus st = EvaluateParameterDerivatives(t, y, yp, residual); st != EvalStatus::kOk) return st;
  for (size_t i = 0; i < parameters_.size(); ++i) {
    if (const EvalStatus st = JacobianAction(t, y, yp, s[i], sp[i], out[i]); st != EvalStatus::kOk) return st;
    for (size_t j = 0; j < out[i].size(); ++j) out[i][j] += dfdp_[i][j];
  }
  return EvalStatus::kOk;
}

}  // namespace shotdyn
