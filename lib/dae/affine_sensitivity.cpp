#include "lib/dae/affine_sensitivity.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

}  // namespace

AffineSensitivity::AffineSensitivity(const DaeSystem& base, std::vector<AffineParameter> parameters, double t0)
    : base_(base), parameters_(std::move(parameters)) {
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
  for (AffineParameter& p : parameters_) {
    CheckAffine(p, t0);
    p.shifted_twice.reset();
  }
}

AffineSensitivity::~AffineSensitivity() = default;

double AffineSensitivity::ParameterScale(int i) const {
  const AffineParameter& p = Parameter(i);
  return p.value != 0.0 ? std::abs(p.value) : std::abs(p.step);
}

void AffineSensitivity::CheckAffine(const AffineParameter& p, double t0) const {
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
                                    std::to_string(second) + "), so it cannot be differentiated exactly");
  // The residual on the base's initial state, disturbed, in all three systems.
  std::vector<double> ys(y[0]), yps(yp[0]);
  for (size_t j = 0; j < n; ++j) {
    const ComponentKind kind = base_.Kinds()[j];
    ys[j] += Disturbance(kind, j);
    yps[j] += Disturbance(kind, j + n);
  }
  for (int k = 0; k < 3; ++k) {
    r[k].assign(n, 0.0);
    if (systems[k]->Residual(t0, ys, yps, r[k]) != EvalStatus::kOk)
      throw NotAffineError(p.key, "sensitivity parameter " + p.key + ": the residual fails at the check state");
  }
  second = first = size = 0.0;
  for (size_t j = 0; j < n; ++j) {
    second = std::max(second, std::abs(r[2][j] - 2.0 * r[1][j] + r[0][j]));
    first = std::max(first, std::abs(r[1][j] - r[0][j]));
    size = std::max({size, std::abs(r[0][j]), std::abs(r[1][j]), std::abs(r[2][j])});
  }
  // Affine: the second difference is rounding only (a few ulps of the largest residual
  // entry, 64 eps covers the sums inside F); a nonlinear dependence shows at the size
  // of the first difference (for p²: second = 2Δ²/p² · first-scale, here ~ first).
  if (first == 0.0)
    throw NotAffineError(p.key, "sensitivity parameter " + p.key +
                                    ": the residual does not depend on it (nothing to differentiate)");
  if (second > 64.0 * eps * size + 1e-9 * first)
    throw NotAffineError(p.key, "sensitivity parameter " + p.key +
                                    ": the residual is not affine in it (relative second difference " +
                                    std::to_string(second / first) +
                                    "); only parameters that enter the residual linearly can be differentiated");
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
  if (const EvalStatus st = base_.Residual(t, y, yp, r_base_); st != EvalStatus::kOk) return st;
  if (const EvalStatus st = p.shifted->Residual(t, y, yp, out); st != EvalStatus::kOk) return st;
  for (size_t j = 0; j < out.size(); ++j) out[j] = (out[j] - r_base_[j]) / p.step;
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

EvalStatus AffineSensitivity::JacobianAction(double t, std::span<const double> y, std::span<const double> yp,
                                             std::span<const double> s, std::span<const double> sp,
                                             std::span<double> out) const {
  if (const EvalStatus st = EvaluateJacobians(t, y, yp); st != EvalStatus::kOk) return st;
  Multiply(s, sp, out);
  return EvalStatus::kOk;
}

EvalStatus AffineSensitivity::SensitivityResidual(double t, std::span<const double> y, std::span<const double> yp,
                                                  std::span<const std::span<const double>> s,
                                                  std::span<const std::span<const double>> sp,
                                                  std::span<const std::span<double>> out) const {
  // One Jacobian for all parameters; the base residual once, each shifted one once.
  if (const EvalStatus st = EvaluateJacobians(t, y, yp); st != EvalStatus::kOk) return st;
  if (const EvalStatus st = base_.Residual(t, y, yp, r_base_); st != EvalStatus::kOk) return st;
  for (size_t i = 0; i < parameters_.size(); ++i) {
    const AffineParameter& p = parameters_[i];
    if (const EvalStatus st = p.shifted->Residual(t, y, yp, r_shifted_); st != EvalStatus::kOk) return st;
    Multiply(s[i], sp[i], out[i]);
    for (size_t j = 0; j < out[i].size(); ++j) out[i][j] += (r_shifted_[j] - r_base_[j]) / p.step;
  }
  return EvalStatus::kOk;
}

}  // namespace shotdyn
