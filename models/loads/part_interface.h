#pragma once
// The interface between two parts of a two-piece shot (sabot and penetrator; paper, end of
// §2): every node of the inner part whose reference x lies in [from_x, to_x] is joined to
// the material point of the outer part at the same reference x, interpolated between the
// two nodes of the outer element it lies in (so the meshes need not match). Each such
// link is one load on K = 3 nodes [inner, outer a, outer b] (docs/theory.md, "Part interfaces").
//
// Deformations of a link, in the outer part's local axes at the point (co-rotational: any
// rigid motion of the two parts together leaves them unchanged):
//   Δ = R_Oᵀ (p_i − p_O) − R0_Oᵀ (p0_i − p0_O)    relative displacement (Δ_x axial, Δ⊥ = (Δ_y, Δ_z))
//   φ = twist about x_O of ρ = q_O* ⊗ q_i ⊗ (q0_i* ⊗ q0_O)   relative rotation from the reference
// with p_O the cubic Hermite point of the outer element at ξ (from the two nodes' positions and
// x_L axes, the beam's own cubic shape) and q_O = nlerp(q_a, q_b; ξ). Energy, for tributary length l:
//   U = k_r l |Δ⊥|ⁿ⁺¹/(n + 1) + ½ k_a l Δ_x² + ½ k_t l φ²
// (transverse force k_r l |Δ⊥|ⁿ along Δ⊥, circular sections). Loads are −∂U/∂(p, q), so
// forces and moments are equal and opposite and consistent with their lines of action
// (linear and angular momentum conserved exactly); dashpots make each spring a
// Kelvin–Voigt element, F = F_s + τ dF_s/dt (c = τ k for the linear springs).

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "lib/io/case_spec.h"
#include "models/loads/autodiff_load.h"

namespace shotdyn {

class ShotMesh;
namespace part_interface {
template <class S>
struct LinkReference;
}  // namespace part_interface

/// Constants of one link, fixed at build time.
struct InterfaceLinkData {
  std::string name;
  std::array<int, 3> nodes{};   ///< global nodes [inner i, outer a, outer b]
  double xi = 0.0;              ///< position of the inner node's reference x in the outer element a–b, 0..1
  Vec3<double> d0_L = Vec3<double>::Zero();  ///< R0_Oᵀ (p0_i − p0_O): reference offset, outer axes
  Quat<double> c_i = Quat<double>(1, 0, 0, 0);  ///< q0_i* ⊗ q0_O: outer reference frame seen from the inner node
  double length_m = 0.0;        ///< tributary length l of the inner node within [from_x, to_x]
  double radial_stiffness = 0.0;     ///< k_r [N/mⁿ per m]
  double exponent = 1.0;             ///< n ≥ 1
  double axial_stiffness = 0.0;      ///< k_a [N/m per m]
  double torsional_stiffness = 0.0;  ///< k_t [N m/rad per m]
  double damping_time_s = 0.0;       ///< τ [s]
};

class PartInterfaceLink final : public AutoDiffLoad<PartInterfaceLink, 3> {
 public:
  explicit PartInterfaceLink(InterfaceLinkData data) : data_(std::move(data)) {}
  [[nodiscard]] std::string Name() const override { return data_.name; }
  [[nodiscard]] std::span<const int> Nodes() const override { return data_.nodes; }
  [[nodiscard]] const InterfaceLinkData& Data() const { return data_; }

  /// [Δ_x, Δ_y, Δ_z, φ] at the state x (3 nodes) [m, m, m, rad].
  [[nodiscard]] Eigen::Vector4d Deformation(std::span<const NodeKinematics<double>> x) const;
  /// Stored energy U [J].
  [[nodiscard]] double PotentialEnergy(std::span<const NodeKinematics<double>> x) const;

  [[nodiscard]] int ChannelCount() const override { return 2; }
  [[nodiscard]] std::string ChannelName(int i) const override;
  /// |Δ⊥| [m] and φ [rad].
  void Channels(double t, std::span<const NodeKinematics<double>> x, std::span<double> out) const override;

  template <class S>
  void Compute(double t, const std::array<NodeKinematics<S>, 3>& x, std::array<NodeWrench<S>, 3>& out) const;

  /// The wrenches' derivative at the state x along a change (dd0_L, dc_i) of the reference
  /// data d0_L, c_i (forward-mode AD through Compute; a sensitivity to the reference geometry,
  /// models/sensitivity/bow_tangent.h).
  void ReferenceDerivative(std::span<const NodeKinematics<double>> x, const Vec3<double>& dd0_L, const Quat<double>& dc_i,
                           std::array<NodeWrench<double>, 3>& out) const;

 private:
  using ReferenceDual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  /// Compute with the reference data d0_L, c_i in S.
  template <class S>
  void ComputeAt(const std::array<NodeKinematics<S>, 3>& x, const part_interface::LinkReference<S>& ref,
                 std::array<NodeWrench<S>, 3>& out) const;

  InterfaceLinkData data_;
};

/// The links of interface `index` of the case (one per inner node in range), for parts that
/// exist, differ and are flexible (case_checks::InterfaceParts, which BuildLoads asks first).
/// Throws std::invalid_argument (naming the key) for an empty range or an inner node outside
/// the outer part.
[[nodiscard]] std::vector<std::unique_ptr<PartInterfaceLink>> BuildPartInterface(const InterfaceSpec& spec, size_t index,
                                                                                 const ShotMesh& model);

}  // namespace shotdyn
