#include "models/energy/energy_audit_system.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <set>

#include <unsupported/Eigen/AutoDiff>

#include "models/barrel/sliding_bearing.h"
#include "models/beam/beam_element.h"
#include "models/coupling/band_barrel_contact.h"
#include "models/coupling/rifling_barrel_coupling.h"
#include "models/shot/state_access.h"

namespace shotdyn {

namespace {

using Index = CscPattern::Index;
namespace off = node_offset;

Index StateIndex(int node, int offset) { return static_cast<Index>(kNodeStateSize * node + offset); }

Vec3<double> Get3(std::span<const double> y, int node, int offset) {
  const double* p = y.data() + kNodeStateSize * node + offset;
  return {p[0], p[1], p[2]};
}

Quat<double> GetQ(std::span<const double> y, int node) {
  const double* p = y.data() + kNodeStateSize * node + off::kOrientation;
  return {p[0], p[1], p[2], p[3]};
}

/// x_G in the node's local axes, a = R_GLᵀ x_G (the axis of a drive's torque), and ∂a/∂q.
void BoreAxisAndJacobian(const Quat<double>& q, Vec3<double>& a, Eigen::Matrix<double, 3, 4>& da_dq) {
  using Ad = Eigen::AutoDiffScalar<Eigen::Vector4d>;
  Quat<Ad> qa;
  for (int j = 0; j < 4; ++j) qa(j) = Ad(q(j), 4, j);
  const Vec3<Ad> a_ad = QuatToMatrix<Ad>(qa).row(0).transpose();
  for (int i = 0; i < 3; ++i) {
    a(i) = a_ad(i).value();
    da_dq.row(i) = a_ad(i).derivatives().transpose();
  }
}

/// State index of element-state entry j ([p_a, p_b, q_a, q_b]) and of rate entry j.
Index ElementStateColumn(int a, int b, int j) {
  if (j < 3) return StateIndex(a, off::kPosition + j);
  if (j < 6) return StateIndex(b, off::kPosition + j - 3);
  if (j < 10) return StateIndex(a, off::kOrientation + j - 6);
  return StateIndex(b, off::kOrientation + j - 10);
}
Index ElementRateColumn(int a, int b, int j) {
  if (j < 3) return StateIndex(a, off::kVelocity + j);
  if (j < 6) return StateIndex(b, off::kVelocity + j - 3);
  if (j < 9) return StateIndex(a, off::kAngularVelocity + j - 6);
  return StateIndex(b, off::kAngularVelocity + j - 9);
}

/// "band 'front'" → "band_front": lower-case letters and digits, other runs as one '_'.
std::string Slug(const std::string& name) {
  std::string s;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) != 0)
      s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!s.empty() && s.back() != '_')
      s += '_';
  }
  while (!s.empty() && s.back() == '_') s.pop_back();
  return s;
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// The power of a SegmentedWrench's active segment at (t, y) and, with `grad` (the model's
/// size), its gradient scattered onto the segment's nodes' columns.
template <class W>
double SegmentedPower(const W& wrench, double t, std::span<const double> y, std::span<double> grad) {
  const int s = wrench.ActiveSegment(EvalPoint{t, y, {}});
  if (s < 0) return 0.0;
  if (grad.empty()) return wrench.Power(s, t, y);
  std::array<double, static_cast<size_t>(kLoadStateSize * W::kNodes)> local{};
  const double p = wrench.Power(s, t, y, local);
  const auto nodes = wrench.SegmentNodes(s);
  for (size_t k = 0; k < nodes.size(); ++k)
    for (int c = 0; c < kLoadStateSize; ++c)
      grad[static_cast<size_t>(StateIndex(nodes[k], c))] += local[static_cast<size_t>(kLoadStateSize) * k + static_cast<size_t>(c)];
  return p;
}

}  // namespace

std::string EnergyAuditSystem::LoadGroupName(const std::string& load_name) {
  // Words up to the first that names a node or an element, without a trailing "at" / "to".
  std::vector<std::string> words;
  size_t start = 0;
  while (start < load_name.size()) {
    size_t end = load_name.find(' ', start);
    if (end == std::string::npos) end = load_name.size();
    const std::string word = load_name.substr(start, end - start);
    if (word.find(".node[") != std::string::npos || word.find(".element[") != std::string::npos) break;
    words.push_back(word);
    start = end + 1;
  }
  while (!words.empty() && (words.back() == "at" || words.back() == "to" || words.back().empty())) words.pop_back();
  if (words.empty()) return load_name;
  std::string name = words.front();
  for (size_t i = 1; i < words.size(); ++i) name += " " + words[i];
  return name;
}

EnergyAuditSystem::EnergyAuditSystem(const ShotModel& model) : model_(model) {
  inner_size_ = model.Size();
  const int nodes = model.Mesh().StateNodeCount();
  supports_ = model.SupportForces();
  auto add_mesh = [&](const PartMesh& mesh, int first_node, bool barrel) {
    for (int n = 0; n < mesh.NodeCount(); ++n) {
      c_lin_.push_back(mesh.damping.nodal_linear_per_s);
      c_ang_.push_back(mesh.damping.nodal_angular_per_s);
    }
    if (mesh.damping.stiffness_proportional_s > 0.0)
      for (int e = 0; e < mesh.ElementCount(); ++e)
        damped_elements_.push_back({&mesh.elements[static_cast<size_t>(e)], first_node + e, first_node + e + 1, barrel});
  };
  for (size_t p = 0; p < model.Parts().size(); ++p) add_mesh(model.Parts()[p], model.GlobalNode(static_cast<int>(p), 0), false);
  if (model.Barrel() != nullptr) add_mesh(*model.Barrel(), model.BarrelFirstNode(), true);

  // The terms and the model columns each power depends on.
  std::vector<std::set<Index>> columns;
  int max_channels = 0;
  auto add_node_columns = [](std::set<Index>& cols, int n) {
    for (int c = 0; c < kNodeStateSize; ++c) cols.insert(StateIndex(n, c));
  };
  auto add_load = [&](const Load& load, std::string name) {
    auto term = std::find_if(terms_.begin(), terms_.end(), [&](const Term& t) { return t.name == name; });
    if (term == terms_.end()) {
      terms_.push_back({name, "work_" + Slug(name) + "_j", TermKind::kLoad, {}, -1, false, {}});
      columns.emplace_back();
      term = terms_.end() - 1;
    }
    term->loads.push_back(&load);
    for (int n : load.Nodes()) add_node_columns(columns[static_cast<size_t>(term - terms_.begin())], n);
    max_channels = std::max(max_channels, load.ChannelCount());
  };
  std::set<const Load*> listed;
  for (size_t i = 0; i < model.LoadCount(); ++i) {
    add_load(model.LoadAt(i), LoadGroupName(model.LoadAt(i).Name()));
    listed.insert(&model.LoadAt(i));
  }
  // The barrel's loads that are not among the model's (its weight, the breech pressure); a
  // group named like one of the shot's ("gravity") is the barrel's own term.
  const size_t shot_terms = terms_.size();
  for (const Load* load : model.BarrelLoads()) {
    if (listed.count(load) != 0) continue;
    std::string name = LoadGroupName(load->Name());
    if (std::any_of(terms_.begin(), terms_.begin() + static_cast<std::ptrdiff_t>(shot_terms),
                    [&](const Term& t) { return t.name == name; }))
      name = "barrel " + name;
    add_load(*load, name);
  }
  // The bearings: the bearing on the element now under it.
  for (const SlidingBearing* bearing : model.Bearings()) {
    std::set<Index> cols;
    for (int s = 0; s < bearing->SegmentCount(); ++s)
      for (int n : bearing->SegmentLoad(s).Nodes()) add_node_columns(cols, n);
    auto power = [this, bearing](double t, std::span<const double> y, std::span<double> grad) {
      const int s = bearing->ActiveSegment(EvalPoint{t, y, {}});
      return s < 0 ? 0.0 : LoadPower(bearing->SegmentLoad(s), t, y, grad);
    };
    terms_.push_back({bearing->Name(), "work_" + Slug(bearing->Name()) + "_j", TermKind::kSegmented, {}, -1, false, power});
    columns.push_back(std::move(cols));
  }
  // The bands and the rifling on the barrel: the power of the wrench on the shot and of its
  // reaction on the barrel, over the segment's four nodes (SegmentedWrench::Power, exact
  // gradient by AD).
  auto add_segmented = [&](const auto* wrench) {
    std::set<Index> cols;
    for (int s = 0; s < wrench->SegmentCount(); ++s)
      for (int n : wrench->SegmentNodes(s)) add_node_columns(cols, n);
    terms_.push_back({wrench->Name(), "work_" + Slug(wrench->Name()) + "_j", TermKind::kSegmented, {}, -1, false,
                      [wrench](double t, std::span<const double> y, std::span<double> grad) {
                        return SegmentedPower(*wrench, t, y, grad);
                      }});
    columns.push_back(std::move(cols));
  };
  for (const BandBarrelContact* band : model.BarrelBands()) add_segmented(band);
  for (const RiflingBarrelCoupling* rifling : model.BarrelRifling()) add_segmented(rifling);
  std::set<Index> constraint_cols, damping_cols, barrel_damping_cols;
  for (const auto& s : supports_) {
    switch (s.kind) {
      case ShotModel::SupportForce::Kind::kPinMultiplier:
        constraint_cols.insert({static_cast<Index>(s.multiplier), StateIndex(s.node, off::kVelocity + s.component)});
        break;
      case ShotModel::SupportForce::Kind::kDriveMultiplier:
        constraint_cols.insert(static_cast<Index>(s.multiplier));
        for (int c = 0; c < 4; ++c) constraint_cols.insert(StateIndex(s.node, off::kOrientation + c));
        for (int c = 0; c < 3; ++c) constraint_cols.insert(StateIndex(s.node, off::kAngularVelocity + c));
        break;
      case ShotModel::SupportForce::Kind::kPinDamper:
        if (s.damping_n_s_m != 0.0) damping_cols.insert(StateIndex(s.node, off::kVelocity + s.component));
        break;
    }
  }
  for (int n = 0; n < nodes; ++n) {
    std::set<Index>& cols = n < model.NodeCount() ? damping_cols : barrel_damping_cols;
    for (int c = 0; c < 3; ++c) {
      if (c_lin_[static_cast<size_t>(n)] != 0.0) cols.insert(StateIndex(n, off::kVelocity + c));
      if (c_ang_[static_cast<size_t>(n)] != 0.0) cols.insert(StateIndex(n, off::kAngularVelocity + c));
    }
  }
  for (const auto& e : damped_elements_)
    for (int n : {e.node_a, e.node_b}) add_node_columns(e.barrel ? barrel_damping_cols : damping_cols, n);
  if (!constraint_cols.empty()) {
    terms_.push_back({"constraints", "work_constraints_j", TermKind::kConstraints, {}, -1, false, {}});
    columns.push_back(std::move(constraint_cols));
  }
  if (!damping_cols.empty()) {
    terms_.push_back({"damping", "work_damping_j", TermKind::kDamping, {}, -1, false, {}});
    columns.push_back(std::move(damping_cols));
  }
  if (!barrel_damping_cols.empty()) {
    terms_.push_back({"barrel damping", "work_barrel_damping_j", TermKind::kDamping, {}, -1, true, {}});
    columns.push_back(std::move(barrel_damping_cols));
  }
  for (size_t i = 0; i < model.LoadCount(); ++i) {
    const Load& load = model.LoadAt(i);
    for (int c = 0; c < load.ChannelCount(); ++c)
      if (EndsWith(load.ChannelName(c), "friction_power_W")) {
        const std::string name = "friction " + load.Name();
        terms_.push_back({name, "work_" + Slug(name) + "_j", TermKind::kFriction, {&load}, c, false, {}});
        columns.emplace_back();  // diagonal only (header comment)
      }
  }
  for (const BandBarrelContact* band : model.BarrelBands()) {
    const std::string name = "friction " + band->Name();
    auto power = [band](double t, std::span<const double> y, std::span<double> /*grad*/) {
      std::array<double, BandBarrelContact::kChannels> ch{};
      band->Channels(t, y, ch);
      return ch[4];  // friction power against the wall [W]
    };
    terms_.push_back({name, "work_" + Slug(name) + "_j", TermKind::kFriction, {}, -1, false, power});
    columns.emplace_back();
  }

  size_ = inner_size_ + static_cast<int>(terms_.size());
  kinds_ = model.Kinds();
  kinds_.resize(static_cast<size_t>(size_), ComponentKind::kEnergy);

  const CscPattern& inner = model.JacobianPattern();
  PatternBuilder pb(size_);
  const auto col_ptrs = inner.ColumnPointers();
  const auto rows = inner.RowIndices();
  for (Index j = 0; j < inner.Cols(); ++j)
    for (Index k = col_ptrs[static_cast<size_t>(j)]; k < col_ptrs[static_cast<size_t>(j) + 1]; ++k)
      pb.Add(rows[static_cast<size_t>(k)], j);
  for (size_t i = 0; i < terms_.size(); ++i) {
    const Index row = inner_size_ + static_cast<Index>(i);
    pb.Add(row, row);
    for (Index c : columns[i]) pb.Add(row, c);
  }
  pattern_ = pb.Build();
  inner_to_outer_.resize(rows.size());
  for (Index j = 0; j < inner.Cols(); ++j)
    for (Index k = col_ptrs[static_cast<size_t>(j)]; k < col_ptrs[static_cast<size_t>(j) + 1]; ++k)
      inner_to_outer_[static_cast<size_t>(k)] = pattern_.At(rows[static_cast<size_t>(k)], j);
  row_entries_.resize(terms_.size());
  for (size_t i = 0; i < terms_.size(); ++i) {
    const Index row = inner_size_ + static_cast<Index>(i);
    diagonal_.push_back(pattern_.At(row, row));
    for (Index c : columns[i]) row_entries_[i].push_back({static_cast<int>(c), pattern_.At(row, c)});
  }
  inner_values_.resize(rows.size());
  grad_.assign(static_cast<size_t>(inner_size_), 0.0);
  channels_.resize(static_cast<size_t>(max_channels));
}

double EnergyAuditSystem::LoadPower(const Load& load, double t, std::span<const double> y,
                                    std::span<double> grad) const {
  const auto nodes = load.Nodes();
  const size_t k_nodes = nodes.size();
  std::array<NodeKinematics<double>, kMaxLoadNodes> x;
  std::array<NodeWrench<double>, kMaxLoadNodes> w;
  model_.GatherLoadState(load, y, std::span(x.data(), k_nodes));
  load.Evaluate(t, std::span<const NodeKinematics<double>>(x.data(), k_nodes), std::span(w.data(), k_nodes));
  double power = 0.0;
  for (size_t k = 0; k < k_nodes; ++k) power += w[k].f_G.dot(x[k].v_GN_G) + w[k].m_L.dot(x[k].w_GN_L);
  if (grad.empty()) return power;
  // ∂P/∂x = Σ_k v_kᵀ ∂f_k/∂x + ω_kᵀ ∂m_k/∂x, plus f_k on v_k and m_k on ω_k.
  for (size_t k = 0; k < k_nodes; ++k)
    for (int c = 0; c < 3; ++c) {
      grad[static_cast<size_t>(StateIndex(nodes[k], off::kVelocity + c))] += w[k].f_G(c);
      grad[static_cast<size_t>(StateIndex(nodes[k], off::kAngularVelocity + c))] += w[k].m_L(c);
    }
  if (load.ConstantInState()) return power;
  Eigen::Matrix<double, 6 * kMaxLoadNodes, kLoadStateSize * kMaxLoadNodes> storage;
  const auto rows = static_cast<Eigen::Index>(6 * k_nodes), cols = static_cast<Eigen::Index>(kLoadStateSize * k_nodes);
  auto jac = storage.topLeftCorner(rows, cols);
  jac.setZero();
  load.Jacobian(t, std::span<const NodeKinematics<double>>(x.data(), k_nodes), jac);
  Eigen::Matrix<double, 6 * kMaxLoadNodes, 1> rates_storage;
  auto rates = rates_storage.head(rows);
  for (size_t k = 0; k < k_nodes; ++k) {
    rates.segment<3>(static_cast<Eigen::Index>(6 * k)) = x[k].v_GN_G;
    rates.segment<3>(static_cast<Eigen::Index>(6 * k + 3)) = x[k].w_GN_L;
  }
  for (Eigen::Index j = 0; j < cols; ++j) {
    const int node = nodes[static_cast<size_t>(j / kLoadStateSize)];
    grad[static_cast<size_t>(StateIndex(node, static_cast<int>(j % kLoadStateSize)))] += rates.dot(jac.col(j));
  }
  return power;
}

double EnergyAuditSystem::ConstraintPower(std::span<const double> y, std::span<double> grad) const {
  double power = 0.0;
  for (const auto& s : supports_) {
    if (s.kind == ShotModel::SupportForce::Kind::kPinDamper) continue;
    const auto lam_index = static_cast<size_t>(s.multiplier);
    const double lam = y[lam_index];
    if (s.kind == ShotModel::SupportForce::Kind::kPinMultiplier) {
      // The pin's force λ on v_k (the residual's m v' − … − λ).
      const auto v_index = static_cast<size_t>(StateIndex(s.node, off::kVelocity + s.component));
      power += lam * y[v_index];
      if (!grad.empty()) {
        grad[lam_index] += y[v_index];
        grad[v_index] += lam;
      }
    } else {
      // The drive's torque λ about x_G, in L: λ a(q), a = R_GLᵀ x_G; power λ aᵀ ω.
      Vec3<double> a;
      Eigen::Matrix<double, 3, 4> da;
      BoreAxisAndJacobian(GetQ(y, s.node), a, da);
      const Vec3<double> w = Get3(y, s.node, off::kAngularVelocity);
      power += lam * a.dot(w);
      if (!grad.empty()) {
        grad[lam_index] += a.dot(w);
        const Eigen::Matrix<double, 1, 4> dq = lam * w.transpose() * da;
        for (int c = 0; c < 4; ++c) grad[static_cast<size_t>(StateIndex(s.node, off::kOrientation + c))] += dq(c);
        for (int c = 0; c < 3; ++c) grad[static_cast<size_t>(StateIndex(s.node, off::kAngularVelocity + c))] += lam * a(c);
      }
    }
  }
  return power;
}

double EnergyAuditSystem::DampingPower(bool barrel, std::span<const double> y, std::span<double> grad) const {
  double power = 0.0;
  // Nodal: −c_lin m |v|² − c_ang ωᵀ I ω (the residual's c m v and c I ω).
  const int n_begin = barrel ? model_.BarrelFirstNode() : 0;
  const int n_end = barrel ? model_.Mesh().StateNodeCount() : model_.NodeCount();
  for (int n = n_begin; n < n_end; ++n) {
    const double c_lin = c_lin_[static_cast<size_t>(n)], c_ang = c_ang_[static_cast<size_t>(n)];
    if (c_lin == 0.0 && c_ang == 0.0) continue;
    const MeshNode& node = model_.Node(n);
    const Vec3<double> v = Get3(y, n, off::kVelocity), w = Get3(y, n, off::kAngularVelocity);
    const Vec3<double> iw = node.inertia_L_kg_m2.cwiseProduct(w);
    power -= c_lin * node.mass_kg * v.squaredNorm() + c_ang * w.dot(iw);
    if (!grad.empty())
      for (int c = 0; c < 3; ++c) {
        grad[static_cast<size_t>(StateIndex(n, off::kVelocity + c))] -= 2.0 * c_lin * node.mass_kg * v(c);
        grad[static_cast<size_t>(StateIndex(n, off::kAngularVelocity + c))] -= 2.0 * c_ang * iw(c);
      }
  }
  // Penalty pins' dampers (the shot's): −c v_k².
  for (const auto& s : supports_) {
    if (barrel || s.kind != ShotModel::SupportForce::Kind::kPinDamper) continue;
    const auto v_index = static_cast<size_t>(StateIndex(s.node, off::kVelocity + s.component));
    power -= s.damping_n_s_m * y[v_index] * y[v_index];
    if (!grad.empty()) grad[v_index] -= 2.0 * s.damping_n_s_m * y[v_index];
  }
  // Elements' stiffness-proportional damping: the loads' rate-dependent part times the rates,
  // (L(y, ẏ) − L(y, 0))·ẏ, ẏ = [v_a, v_b, ω_a, ω_b].
  ElementLoads loads, loads0;
  ElementLoadJacobian jy, jy0;
  ElementLoadRateJacobian jr, jr0;
  const ElementRates zero = ElementRates::Zero();
  for (const auto& e : damped_elements_) {
    if (e.barrel != barrel) continue;
    const ElementState ys = GatherElementState(y, e.node_a, e.node_b);
    const ElementRates rates = GatherElementRates(y, e.node_a, e.node_b);
    if (grad.empty()) {
      ElementLoadsEval(*e.data, ys, rates, loads);
      ElementLoadsEval(*e.data, ys, zero, loads0);
    } else {
      ElementLoadsAndJacobian(*e.data, ys, rates, loads, jy, jr);
      ElementLoadsAndJacobian(*e.data, ys, zero, loads0, jy0, jr0);
    }
    const ElementLoads damping = loads - loads0;
    power += damping.dot(rates);
    if (grad.empty()) continue;
    const Eigen::Matrix<double, 1, kElementStateSize> d_state = rates.transpose() * (jy - jy0);
    const Eigen::Matrix<double, 1, 12> d_rates = rates.transpose() * jr + damping.transpose();
    for (int j = 0; j < kElementStateSize; ++j)
      grad[static_cast<size_t>(ElementStateColumn(e.node_a, e.node_b, j))] += d_state(j);
    for (int j = 0; j < 12; ++j) grad[static_cast<size_t>(ElementRateColumn(e.node_a, e.node_b, j))] += d_rates(j);
  }
  return power;
}

double EnergyAuditSystem::FrictionPower(const Term& term, double t, std::span<const double> y) const {
  if (term.power) return term.power(t, y, {});
  const Load& load = *term.loads.front();
  const size_t k_nodes = load.Nodes().size();
  std::array<NodeKinematics<double>, kMaxLoadNodes> x;
  model_.GatherLoadState(load, y, std::span(x.data(), k_nodes));
  load.Channels(t, std::span<const NodeKinematics<double>>(x.data(), k_nodes),
                std::span(channels_.data(), static_cast<size_t>(load.ChannelCount())));
  return channels_[static_cast<size_t>(term.channel)];
}

double EnergyAuditSystem::TermPower(size_t i, double t, std::span<const double> y, std::span<double> grad) const {
  const Term& term = terms_[i];
  switch (term.kind) {
    case TermKind::kLoad: {
      double power = 0.0;
      for (const Load* load : term.loads) power += LoadPower(*load, t, y, grad);
      return power;
    }
    case TermKind::kConstraints: return ConstraintPower(y, grad);
    case TermKind::kDamping: return DampingPower(term.barrel, y, grad);
    case TermKind::kFriction: return FrictionPower(term, t, y);
    case TermKind::kSegmented: return term.power(t, y, grad);
  }
  return 0.0;
}

void EnergyAuditSystem::Powers(double t, std::span<const double> y, std::span<double> out) const {
  const auto inner = y.first(static_cast<size_t>(inner_size_));
  for (size_t i = 0; i < terms_.size(); ++i) out[i] = TermPower(i, t, inner, {});
}

EvalStatus EnergyAuditSystem::DoResidual(double t, std::span<const double> y, std::span<const double> yp,
                                         std::span<double> r) const {
  const auto n = static_cast<size_t>(inner_size_);
  const EvalStatus status = model_.Residual(t, y.first(n), yp.first(n), r.first(n));
  if (status != EvalStatus::kOk) return status;
  for (size_t i = 0; i < terms_.size(); ++i) r[n + i] = yp[n + i] - TermPower(i, t, y.first(n), {});
  for (size_t i = n; i < r.size(); ++i)
    if (!std::isfinite(r[i])) return EvalStatus::kRecoverable;
  return EvalStatus::kOk;
}

EvalStatus EnergyAuditSystem::DoJacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                                         std::span<double> values) const {
  const auto n = static_cast<size_t>(inner_size_);
  const EvalStatus status = model_.Jacobian(t, y.first(n), yp.first(n), cj, inner_values_);
  if (status != EvalStatus::kOk) return status;
  std::fill(values.begin(), values.end(), 0.0);
  for (size_t k = 0; k < inner_values_.size(); ++k) values[static_cast<size_t>(inner_to_outer_[k])] = inner_values_[k];
  for (size_t i = 0; i < terms_.size(); ++i) {
    values[static_cast<size_t>(diagonal_[i])] += cj;
    if (terms_[i].kind == TermKind::kFriction) continue;
    std::fill(grad_.begin(), grad_.end(), 0.0);
    (void)TermPower(i, t, y.first(n), grad_);
    for (const auto& [col, nz] : row_entries_[i]) values[static_cast<size_t>(nz)] -= grad_[static_cast<size_t>(col)];
  }
  for (double v : values)
    if (!std::isfinite(v)) return EvalStatus::kRecoverable;
  return EvalStatus::kOk;
}

void EnergyAuditSystem::InitialState(double t0, std::span<double> y0, std::span<double> yp0) const {
  const auto n = static_cast<size_t>(inner_size_);
  model_.InitialState(t0, y0.first(n), yp0.first(n));
  std::fill(y0.begin() + static_cast<std::ptrdiff_t>(n), y0.end(), 0.0);
  Powers(t0, y0, yp0.subspan(n));
}

std::string EnergyAuditSystem::ComponentName(int i) const {
  if (i < inner_size_) return model_.ComponentName(i);
  return "work[" + terms_[static_cast<size_t>(i - inner_size_)].name + "]";
}

bool EnergyAuditSystem::RateDiagonal(std::span<double> d) const {
  const auto n = static_cast<size_t>(inner_size_);
  const bool diagonal = model_.RateDiagonal(d.first(n));
  std::fill(d.begin() + static_cast<std::ptrdiff_t>(n), d.end(), 1.0);  // W' − P = 0
  return diagonal;
}

}  // namespace shotdyn
