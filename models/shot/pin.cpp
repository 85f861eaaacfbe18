#include "models/shot/pin.h"

#include "models/shot/state_access.h"

namespace shotdyn {

namespace off = node_offset;

void Pin::Declare(Footprint& f) const {
  for (size_t j = 0; j < d_.components.size(); ++j) {
    const int k = d_.components[j];
    const auto p = StateRow(d_.node, off::kPosition, k), v = StateRow(d_.node, off::kVelocity, k);
    if (d_.constraint) {
      const CscPattern::Index lam = d_.lambda0 + static_cast<CscPattern::Index>(j);
      const CscPattern::Index mu = d_.mu0 + static_cast<CscPattern::Index>(j);
      for (auto row : {p, v, lam, mu}) f.AddRow(row);
      f.AddEntry(p, mu);
      f.AddEntry(v, lam);
      f.AddEntry(lam, v);
      f.AddEntry(mu, p);
    } else {
      f.AddRow(v);
      f.AddEntry(v, p);
      f.AddEntry(v, v);
    }
  }
}

void Pin::Residual(const EvalPoint& at, std::span<double> r) const {
  const Vec3<double> p = NodeVec3(at.y, d_.node, off::kPosition), v = NodeVec3(at.y, d_.node, off::kVelocity);
  size_t i = 0;
  for (size_t j = 0; j < d_.components.size(); ++j) {
    const int k = d_.components[j];
    if (d_.constraint) {
      const size_t lam = static_cast<size_t>(d_.lambda0) + j, mu = static_cast<size_t>(d_.mu0) + j;
      r[i++] = at.y[mu];
      r[i++] = -at.y[lam];
      r[i++] = v(k);                  // velocity-level constraint (index 2)
      r[i++] = p(k) - d_.target(k);   // position-level constraint (GGL stabilisation)
    } else {
      r[i++] = d_.stiffness_n_m * (p(k) - d_.target(k)) + d_.damping_n_s_m * v(k);
    }
  }
}

void Pin::Jacobian(const EvalPoint& /*at*/, double /*cj*/, std::span<double> jac) const {
  size_t i = 0;
  for (size_t j = 0; j < d_.components.size(); ++j) {
    if (d_.constraint) {
      jac[i++] = 1.0;
      jac[i++] = -1.0;
      jac[i++] = 1.0;
      jac[i++] = 1.0;
    } else {
      jac[i++] = d_.stiffness_n_m;
      jac[i++] = d_.damping_n_s_m;
    }
  }
}

void Pin::AddStoredEnergy(std::span<const double> y, double& u_j) const {
  if (d_.constraint) return;
  const Vec3<double> p = NodeVec3(y, d_.node, off::kPosition);
  for (int k : d_.components) u_j += 0.5 * d_.stiffness_n_m * (p(k) - d_.target(k)) * (p(k) - d_.target(k));
}

}  // namespace shotdyn
