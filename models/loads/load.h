#pragma once
// Load: one force-producing piece of a shot (band contact, base pressure, gravity, a
// sabot–penetrator interface, a user's own load…) acting on a few nodes. The model's
// assembler gathers the states of the load's nodes, asks the load for the forces
// (global axes G) and moments (each node's local axes L) it puts on them and the exact
// derivatives of those with respect to the node states, and scatters both into the
// residual and the Jacobian on the pattern built once (docs/firing.md §1).
//
// A load is immutable once built and never allocates while evaluating. Most loads derive
// from AutoDiffLoad (models/loads/autodiff_load.h), which writes one templated Compute()
// and gets the Jacobian by forward-mode automatic differentiation.

#include <span>
#include <string>

#include <Eigen/Core>

#include "lib/math/rotation.h"

namespace shotdyn {

/// The state of one node as a load sees it (the 13 values of the node's state block).
template <class S>
struct NodeKinematics {
  Vec3<S> p_GN_G;  ///< position in gun axes G [m]
  Vec3<S> v_GN_G;  ///< velocity in G [m/s]
  Quat<S> q_GL;    ///< orientation of the node's principal axes L
  Vec3<S> w_GN_L;  ///< angular velocity in L [rad/s]
};

/// What a load puts on one node.
template <class S>
struct NodeWrench {
  Vec3<S> f_G = Vec3<S>::Zero();  ///< force in G [N]
  Vec3<S> m_L = Vec3<S>::Zero();  ///< moment about the node, in L [N m]
};

/// Number of state values per node a load's Jacobian has columns for (p, v, q, ω).
inline constexpr int kLoadStateSize = 13;
/// Most nodes one load may act on (keeps the assembler's scratch on the stack).
inline constexpr int kMaxLoadNodes = 4;

class Load {
 public:
  virtual ~Load() = default;

  /// What it is, for messages and output columns, e.g. "band 'front'".
  [[nodiscard]] virtual std::string Name() const = 0;

  /// Global node indices the load reads and loads (fixed for the run).
  [[nodiscard]] virtual std::span<const int> Nodes() const = 0;

  /// Forces and moments at time t; x and out have one entry per node of Nodes().
  virtual void Evaluate(double t, std::span<const NodeKinematics<double>> x,
                        std::span<NodeWrench<double>> out) const = 0;

  /// Jacobian of the wrenches w.r.t. the node states: rows [f_G (3), m_L (3)] per node,
  /// columns [p (3), v (3), q (4), ω (3)] per node, i.e. (6K × 13K) for K nodes.
  /// The default takes central finite differences of Evaluate (for loads written
  /// without derivatives); built-in loads give exact ones.
  virtual void Jacobian(double t, std::span<const NodeKinematics<double>> x, Eigen::Ref<Eigen::MatrixXd> jac) const;

  /// Whether the Jacobian is identically zero (a constant force): the assembler
  /// then adds no pattern entries for it.
  [[nodiscard]] virtual bool ConstantInState() const { return false; }

  /// Scalar outputs the load reports for the history (e.g. a band's contact force).
  [[nodiscard]] virtual int ChannelCount() const { return 0; }
  [[nodiscard]] virtual std::string ChannelName(int /*i*/) const { return {}; }
  virtual void Channels(double /*t*/, std::span<const NodeKinematics<double>> /*x*/, std::span<double> /*out*/) const {}
};

}  // namespace shotdyn
