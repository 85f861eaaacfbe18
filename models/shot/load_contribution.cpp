#include "models/shot/load_contribution.h"

#include <array>

#include "models/shot/state_access.h"

namespace shotdyn {

namespace off = node_offset;

void GatherLoadNodes(const Load& load, std::span<const double> y, std::span<NodeKinematics<double>> x) {
  const auto nodes = load.Nodes();
  for (size_t k = 0; k < nodes.size(); ++k) x[k] = GatherNode(y, nodes[k]);
}

void LoadContribution::Declare(Footprint& f) const {
  // Rows [v, ω] per node; columns [p, v, q, ω] per node (the Load's Jacobian layout).
  std::vector<CscPattern::Index> rows, cols;
  for (int n : nodes_) {
    for (auto r : NodeRows(n, off::kVelocity, 3)) rows.push_back(r);
    for (auto r : NodeRows(n, off::kAngularVelocity, 3)) rows.push_back(r);
    for (auto c : NodeRows(n, 0, kNodeStateSize)) cols.push_back(c);
  }
  for (auto r : rows) f.AddRow(r);
  if (!load_->ConstantInState()) f.AddBlock(rows, cols);
}

size_t LoadContribution::Wrenches(const EvalPoint& at, std::span<NodeWrench<double>, kMaxLoadNodes> w) const {
  std::array<NodeKinematics<double>, kMaxLoadNodes> x;
  const size_t k_nodes = nodes_.size();
  for (size_t k = 0; k < k_nodes; ++k) x[k] = GatherNode(at.y, nodes_[k]);
  load_->Evaluate(at.t, std::span<const NodeKinematics<double>>(x.data(), k_nodes), w.first(k_nodes));
  return k_nodes;
}

void LoadContribution::Residual(const EvalPoint& at, std::span<double> r) const {
  std::array<NodeWrench<double>, kMaxLoadNodes> w;
  const size_t k_nodes = Wrenches(at, w);
  for (size_t k = 0; k < k_nodes; ++k)
    for (int c = 0; c < 3; ++c) {
      r[6 * k + static_cast<size_t>(c)] = -w[k].f_G(c);
      r[6 * k + 3 + static_cast<size_t>(c)] = -w[k].m_L(c);
    }
}

void LoadContribution::AddResidual(const EvalPoint& at, std::span<const CscPattern::Index> rows,
                                   std::span<double> r) const {
  std::array<NodeWrench<double>, kMaxLoadNodes> w;
  const size_t k_nodes = Wrenches(at, w);
  // rows: [v, ω] per node, as declared; r − w is r + (−w) exactly, as Residual's −w added.
  for (size_t k = 0; k < k_nodes; ++k)
    for (int c = 0; c < 3; ++c) {
      r[static_cast<size_t>(rows[6 * k + static_cast<size_t>(c)])] -= w[k].f_G(c);
      r[static_cast<size_t>(rows[6 * k + 3 + static_cast<size_t>(c)])] -= w[k].m_L(c);
    }
}

void LoadContribution::Jacobian(const EvalPoint& at, double /*cj*/, std::span<double> jac) const {
  std::array<NodeKinematics<double>, kMaxLoadNodes> x;
  Eigen::Matrix<double, 6 * kMaxLoadNodes, kLoadStateSize * kMaxLoadNodes> storage;
  const size_t k_nodes = nodes_.size();
  const auto rows = static_cast<Eigen::Index>(6 * k_nodes), cols = static_cast<Eigen::Index>(kLoadStateSize * k_nodes);
  for (size_t k = 0; k < k_nodes; ++k) x[k] = GatherNode(at.y, nodes_[k]);
  auto block = storage.topLeftCorner(rows, cols);
  block.setZero();
  load_->Jacobian(at.t, std::span<const NodeKinematics<double>>(x.data(), k_nodes), block);
  size_t k = 0;
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) jac[k++] = -block(i, j);
}

}  // namespace shotdyn
