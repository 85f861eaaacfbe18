// BandOffsetDerivative (models/sensitivity/band_offset_derivative.h) against central
// differences of the loads themselves, built from the case with the band's offset at o ± h:
// the band's own wrench, and apart from it the engraved rifling's share at the same point (a
// small part of the total, which a check of the whole residual would not see).
#include "models/sensitivity/band_offset_derivative.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "lib/io/case_input.h"
#include "models/shot/shot_model.h"
#include "models/shot/shot_model_builder.h"
#include "models/shot/state_access.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

std::string RifledText() {
  std::ifstream in(std::string(SHOTDYN_SOURCE_DIR) + "/cases/rifled_30mm.toml");
  std::stringstream s;
  s << in.rdbuf();
  return ApplyOverridesToText(s.str(), "rifled_30mm.toml", {{"part.projectile.elements", "6"}});
}

CaseSpec SpecWithOffset(const std::string& text, int component, double offset_m) {
  const std::string key = "band.driving.offset[" + std::to_string(component) + "]";
  std::ostringstream v;
  v.precision(17);
  v << offset_m;
  return ReadCaseInputString(text, "rifled", SolverNames(), {CaseOverride{key, v.str()}}).spec;
}

/// The driving band's two nodes at the seated start, moved off it by deterministic amounts
/// (a few µm, so the engraved band is compressed unevenly; spin and transverse rates, so the
/// point's velocity w × arm and the rifling's slip see the offset).
std::array<NodeKinematics<double>, 2> Disturbed(const ShotModel& model, const BandContact& band) {
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
  model.InitialState(0.0, y, yp);
  std::array<NodeKinematics<double>, 2> x;
  for (size_t n = 0; n < 2; ++n) {
    x[n] = GatherNode(y, band.Nodes()[n]);
    const double s = n == 0 ? 1.0 : -0.7;
    x[n].p_GN_G += Vec3<double>(1e-4, 3e-6 * s, -2e-6);
    x[n].v_GN_G += Vec3<double>(300.0, 0.02 * s, -0.03);
    x[n].w_GN_L += Vec3<double>(2000.0, 4.0 * s, -3.0);
  }
  return x;
}

struct Wrenches {
  std::array<NodeWrench<double>, 2> band, rifling;
};

Wrenches LoadsAt(const std::string& text, int component, double offset_m,
                 const std::array<NodeKinematics<double>, 2>& x) {
  const ShotModelContents c = BuildShotModel(SpecWithOffset(text, component, offset_m));
  Wrenches w;
  for (const BandContact* b : c.views.bands)
    if (b->Params().name == "driving") b->Compute<double>(1e-3, x, w.band);
  c.views.rifling->Compute<double>(1e-3, x, w.rifling);
  return w;
}

/// max |a − b| and max |b| over the 12 entries.
std::pair<double, double> Compare(const std::array<NodeWrench<double>, 2>& a, const std::array<NodeWrench<double>, 2>& b) {
  double worst = 0.0, scale = 0.0;
  for (size_t n = 0; n < 2; ++n)
    for (int k = 0; k < 3; ++k) {
      worst = std::max({worst, std::abs(a[n].f_G(k) - b[n].f_G(k)), std::abs(a[n].m_L(k) - b[n].m_L(k))});
      scale = std::max({scale, std::abs(b[n].f_G(k)), std::abs(b[n].m_L(k))});
    }
  return {worst, scale};
}

// The band: its law bends on the smoothing ε = 1 µm, so truncation (h/ε)² = 1e-8 at h = 0.1
// nm; rounding eps |W| / h ≈ 2e-16 · 1e5 N / 1e-10 ≈ 2e-1 against |∂W/∂o| ≈ 1e9. The
// rifling: its wrench is at most quadratic in the offset (the slip's v_x is linear in the arm
// through w × arm, the moment arm × f bilinear; the twist rate k(x) bends on the barrel's
// length), so its central difference has no truncation at h_r = 0.1 µm, and rounding eps |W|
// / h_r ≈ 2e-16 · 1e7 N / 1e-7 ≈ 2e-2 against |∂W/∂o| ≈ 1e5 (the disturbed slip makes its
// torque large). Allowed 1e-6 of the largest entry of each; a missing term (the lever's
// w × δarm, δarm × f in the moment, the rifling's share) is off by O(1) of it.
TEST(BandOffsetDerivative, MatchesCentralDifferencesOfTheBandAndTheRifling) {
  const std::string text = RifledText();
  const double o[2] = {2e-5, 0.0};  // the case's offset = [2e-5, 0]
  const double h = 1e-10, h_r = 1e-7;
  for (int component : {0, 1}) {
    const ShotModelContents base = BuildShotModel(SpecWithOffset(text, component, o[component]));
    const ShotModel model(SpecWithOffset(text, component, o[component]));
    const BandContact* band = nullptr;
    for (const BandContact* b : base.views.bands)
      if (b->Params().name == "driving") band = b;
    ASSERT_NE(band, nullptr);
    ASSERT_NE(base.views.rifling, nullptr);
    const auto x = Disturbed(model, *band);
    const Wrenches plus = LoadsAt(text, component, o[component] + h, x);
    const Wrenches minus = LoadsAt(text, component, o[component] - h, x);
    const Wrenches plus_r = LoadsAt(text, component, o[component] + h_r, x);
    const Wrenches minus_r = LoadsAt(text, component, o[component] - h_r, x);
    std::array<NodeWrench<double>, 2> fd_band, fd_rifling, exact_band, exact_both, exact_rifling;
    for (size_t n = 0; n < 2; ++n) {
      fd_band[n].f_G = (plus.band[n].f_G - minus.band[n].f_G) / (2.0 * h);
      fd_band[n].m_L = (plus.band[n].m_L - minus.band[n].m_L) / (2.0 * h);
      fd_rifling[n].f_G = (plus_r.rifling[n].f_G - minus_r.rifling[n].f_G) / (2.0 * h_r);
      fd_rifling[n].m_L = (plus_r.rifling[n].m_L - minus_r.rifling[n].m_L) / (2.0 * h_r);
    }
    BandOffsetDerivative(*band, std::nullopt, component, 1.0).Evaluate(1e-3, x, exact_band);
    BandOffsetDerivative(*band, *base.views.rifling, component, 1.0).Evaluate(1e-3, x, exact_both);
    for (size_t n = 0; n < 2; ++n) {
      exact_rifling[n].f_G = exact_both[n].f_G - exact_band[n].f_G;
      exact_rifling[n].m_L = exact_both[n].m_L - exact_band[n].m_L;
    }
    const auto [worst_b, scale_b] = Compare(exact_band, fd_band);
    const auto [worst_r, scale_r] = Compare(exact_rifling, fd_rifling);
    std::printf("offset[%d]: band |dW/do| %.4e worst %.3e (%.2e); rifling |dW/do| %.4e worst %.3e (%.2e)\n", component,
                scale_b, worst_b, worst_b / scale_b, scale_r, worst_r, worst_r / scale_r);
    ASSERT_GT(scale_b, 0.0);
    ASSERT_GT(scale_r, 0.0) << "the rifling's wrench does not depend on the offset at this state";
    EXPECT_LT(worst_b, 1e-6 * scale_b) << component;
    EXPECT_LT(worst_r, 1e-6 * scale_r) << component;
    // The step scales the output.
    std::array<NodeWrench<double>, 2> scaled;
    BandOffsetDerivative(*band, *base.views.rifling, component, 0.25).Evaluate(1e-3, x, scaled);
    EXPECT_EQ(scaled[1].f_G(1), 0.25 * exact_both[1].f_G(1));
  }
}

}  // namespace
}  // namespace shotdyn
