// ConstantForceContribution (models/shot/constant_force_contribution.h): a constant force on a
// node subtracts f_G from the node's v rows and nothing else, bitwise as the LoadContribution
// of the same ConstantNodalForce does (signed zeros included), with no Jacobian entries; and
// LoadAsContribution keeps the general adapter for a force with a moment, whose m_L depends
// on the node's orientation. Expected values are written out from the definitions (r − f).

#include "models/shot/constant_force_contribution.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <memory>
#include <vector>

#include "models/loads/nodal_force.h"
#include "models/shot/assembler.h"
#include "models/shot/load_contribution.h"

namespace shotdyn {
namespace {

namespace off = node_offset;

// Puts a given value into every row of one node first, so the force is added onto it.
class Preset final : public Contribution {
 public:
  explicit Preset(std::vector<double> values) : values_(std::move(values)) {}
  std::string Name() const override { return "preset"; }
  void Declare(Footprint& f) const override { f.AddNodeRows(0, 0, kNodeStateSize); }
  void Residual(const EvalPoint&, std::span<double> r) const override {
    for (size_t k = 0; k < r.size(); ++k) r[k] = values_[k];
  }
  void Jacobian(const EvalPoint&, double, std::span<double>) const override {}

 private:
  std::vector<double> values_;
};

std::vector<double> ResidualOf(std::unique_ptr<Contribution> force, const std::vector<double>& preset,
                               const std::vector<double>& y, bool expect_entries = false) {
  std::vector<std::unique_ptr<Contribution>> list;
  list.push_back(std::make_unique<Preset>(preset));
  list.push_back(std::move(force));
  const Assembler a(kNodeStateSize, std::move(list));
  const std::vector<double> yp(y.size(), 0.0);
  std::vector<double> r(y.size());
  EXPECT_EQ(a.Residual(0.0, y, yp, r), EvalStatus::kOk);
  // Neither the preset nor a force constant in state has Jacobian entries; a moment has.
  EXPECT_EQ(a.Pattern().NonZeros() > 0, expect_entries);
  return r;
}

std::unique_ptr<ConstantNodalForce> Weight(const Vec3<double>& f_G, const Vec3<double>& m_G = Vec3<double>::Zero()) {
  return std::make_unique<ConstantNodalForce>("weight", 0, f_G, m_G);
}

TEST(ConstantForceContribution, SubtractsTheForceFromTheVelocityRowsOnly) {
  std::vector<double> preset(kNodeStateSize);
  for (int k = 0; k < kNodeStateSize; ++k) preset[static_cast<size_t>(k)] = 0.5 + k;
  std::vector<double> y(kNodeStateSize, 0.0);
  y[off::kOrientation] = 1.0;
  const Vec3<double> f(3.0, -2.0, 0.25);
  auto weight = Weight(f);
  const ConstantNodalForce* viewed = weight.get();
  const std::vector<double> r = ResidualOf(LoadAsContribution(std::move(weight), viewed), preset, y);
  for (int k = 0; k < kNodeStateSize; ++k) {
    const bool v_row = k >= off::kVelocity && k < off::kVelocity + 3;
    const double expected = v_row ? preset[static_cast<size_t>(k)] - f(k - off::kVelocity) : preset[static_cast<size_t>(k)];
    EXPECT_EQ(r[static_cast<size_t>(k)], expected) << "row " << k;
  }
}

TEST(ConstantForceContribution, IsBitwiseTheLoadContributionOfTheSameForce) {
  // Signed zeros and a force component of zero are where r − f and the adapter's r − f − 0
  // could differ if a row were written instead of subtracted from.
  std::vector<double> preset(kNodeStateSize, -0.0);
  preset[off::kVelocity + 1] = 0.0;
  preset[off::kVelocity + 2] = 1e300;
  std::vector<double> y(kNodeStateSize, 0.3);
  const Vec3<double> f(0.0, -0.0, 7.5e-3);
  auto weight = Weight(f);
  const ConstantNodalForce* viewed = weight.get();
  const std::vector<double> fast = ResidualOf(LoadAsContribution(std::move(weight), viewed), preset, y);
  const std::vector<double> general = ResidualOf(std::make_unique<LoadContribution>(Weight(f)), preset, y);
  for (size_t k = 0; k < fast.size(); ++k)
    EXPECT_EQ(std::bit_cast<uint64_t>(fast[k]), std::bit_cast<uint64_t>(general[k])) << "row " << k;
}

TEST(ConstantForceContribution, AForceWithAMomentKeepsTheGeneralAdapter) {
  // The moment fixed in G reaches the node as m_L = R(q)ᵀ M_G; at q = identity, m_L = M_G.
  const std::vector<double> preset(kNodeStateSize, 0.0);
  std::vector<double> y(kNodeStateSize, 0.0);
  y[off::kOrientation] = 1.0;
  const Vec3<double> f(1.0, 2.0, 3.0), m(0.0, 0.0, 4.0);
  auto weight = Weight(f, m);
  const ConstantNodalForce* viewed = weight.get();
  const std::vector<double> r = ResidualOf(LoadAsContribution(std::move(weight), viewed), preset, y, true);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(r[static_cast<size_t>(off::kVelocity + k)], -f(k));
    EXPECT_EQ(r[static_cast<size_t>(off::kAngularVelocity + k)], -m(k));
  }
}

}  // namespace
}  // namespace shotdyn
