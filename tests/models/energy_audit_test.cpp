// The energy audit (models/energy): the work states' Jacobian rows are exact, the works
// match independent answers (a constant nodal force's F·Δp, gravity's M g·Δcg, a free
// spinning body's constant kinetic energy), and the balance KE + SE − KE0 − SE0 − Σ W closes
// on the fired rounds (cases/apfsds_120mm.toml on a coarse mesh, cases/rifled_30mm.toml),
// falling as the tolerance is tightened.

#include "models/energy/energy_audit_system.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "lib/io/case_reader.h"
#include "lib/io/input_error.h"
#include "lib/solve/simulate.h"
#include "models/energy/energy_balance.h"
#include "models/output/case_run.h"
#include "models/output/launch_parameters.h"
#include "models/shot/diagnostics.h"
#include "solvers/solver_factory.h"
#include "support/case_builders.h"
#include "support/jacobian_check.h"

namespace shotdyn {
namespace {

CaseSpec ReadCase(const std::string& relative, const std::vector<CaseOverride>& overrides = {}) {
  return ReadCaseFile(std::string(SHOTDYN_SOURCE_DIR) + "/" + relative, SolverNames(), overrides);
}

/// The default round on a coarse mesh (20 + 6 elements instead of 320 + 96), so a firing
/// takes seconds; the balance does not depend on the mesh being converged.
CaseSpec CoarseDefaultRound() {
  return ReadCase("cases/apfsds_120mm.toml", {{"part.penetrator.elements", "20"}, {"part.sabot.elements", "6"}});
}

struct AuditRun {
  EnergyAuditResults results;
  std::vector<double> y0, y_final;
  SolverSummary summary;
};

/// Integrates the audited system of `spec` with its solver (rtol replaced when given) to
/// t_end or, with a bore, to shot exit.
AuditRun Fire(const CaseSpec& spec, std::optional<double> rtol = std::nullopt, double interval_s = 0.0) {
  const ShotModel model(spec);
  const EnergyAuditSystem audit(model);
  EnergyAuditLog log(audit, "");
  const LaunchParameters launch(model);
  const auto n = static_cast<size_t>(model.Size());
  const double dt = interval_s > 0.0 ? interval_s : (spec.output.interval_s > 0 ? spec.output.interval_s : spec.run.t_end_s / 100);
  std::vector<double> times;
  for (double t = dt; t < spec.run.t_end_s + 0.5 * dt; t += dt) times.push_back(std::min(t, spec.run.t_end_s));
  const SolverOptions options = rtol ? WithRtol(spec.solver, *rtol) : spec.solver;
  auto solver = CreateSolver(spec.run.solver, options);
  AuditRun run;
  std::optional<double> t_exit;
  run.summary = Simulate(audit, *solver, times, [&](double t, std::span<const double> y, std::span<const double>) {
    if (run.y0.empty()) run.y0.assign(y.begin(), y.end());
    run.y_final.assign(y.begin(), y.end());
    log.Observe(t, y);
    if (model.GetBore() && !t_exit && launch.Compute(t, y.first(n), {}).base_x_m >= model.GetBore()->MuzzleX_m()) {
      t_exit = t;
      return false;
    }
    return true;
  });
  run.results = log.Finish(t_exit);
  return run;
}

/// Dense ∂F/∂y (cj = 0) of the audit system from its sparse Jacobian.
Eigen::MatrixXd DenseJacobian(const DaeSystem& system, const std::vector<double>& y, const std::vector<double>& yp) {
  const CscPattern& p = system.JacobianPattern();
  std::vector<double> values(static_cast<size_t>(p.NonZeros()));
  EXPECT_EQ(system.Jacobian(0.0, y, yp, 0.0, values), EvalStatus::kOk);
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(system.Size(), system.Size());
  for (CscPattern::Index c = 0; c < p.Cols(); ++c)
    for (auto k = p.ColumnPointers()[static_cast<size_t>(c)]; k < p.ColumnPointers()[static_cast<size_t>(c) + 1]; ++k)
      j(p.RowIndices()[static_cast<size_t>(k)], c) = values[static_cast<size_t>(k)];
  return j;
}

/// The work rows' ∂F/∂y against central differences at a perturbed state (every velocity
/// moving down the bore at `v_x`, a barrel's recoiling at `barrel_v_x`, random small offsets
/// everywhere, multipliers non-zero).
void CheckWorkRows(const CaseSpec& spec, double v_x, double barrel_v_x = 0.0) {
  const ShotModel model(spec);
  const EnergyAuditSystem audit(model);
  ASSERT_GT(audit.Terms().size(), 0u);
  const auto n = static_cast<size_t>(model.Size()), size = static_cast<size_t>(audit.Size());
  std::vector<double> y(size), yp(size);
  audit.InitialState(0.0, y, yp);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int node = 0; node < model.Mesh().StateNodeCount(); ++node)
    for (int c = 0; c < kNodeStateSize; ++c) {
      const double vx = node < model.NodeCount() ? v_x : barrel_v_x;
      double& v = y[static_cast<size_t>(kNodeStateSize * node + c)];
      if (c < 3) v += 2e-5 * u(rng);                          // positions [m]: bands in and out of contact
      else if (c < 6) v += (c == 3 ? vx : 0.0) + 0.5 * u(rng);  // velocities [m/s]
      else if (c < 10) v += 1e-4 * u(rng);                    // quaternion
      else v += 20.0 * u(rng);                                // angular velocities [rad/s]
    }
  for (size_t i = static_cast<size_t>(kNodeStateSize * model.Mesh().StateNodeCount()); i < n; ++i) y[i] = 100.0 * u(rng);
  const Eigen::MatrixXd jac = DenseJacobian(audit, y, yp);
  std::vector<Eigen::Index> rows;
  for (size_t i = 0; i < audit.Terms().size(); ++i)
    if (audit.Terms()[i].kind != EnergyAuditSystem::TermKind::kFriction) rows.push_back(static_cast<Eigen::Index>(n + i));
  Eigen::MatrixXd analytic(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(size));
  for (size_t k = 0; k < rows.size(); ++k) analytic.row(static_cast<Eigen::Index>(k)) = jac.row(rows[k]);
  std::vector<double> r(size), ys(size);
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
    for (size_t i = 0; i < size; ++i) ys[i] = x(static_cast<Eigen::Index>(i));
    (void)audit.Residual(0.0, ys, yp, r);
    out.resize(static_cast<Eigen::Index>(rows.size()));
    for (size_t k = 0; k < rows.size(); ++k) out(static_cast<Eigen::Index>(k)) = r[static_cast<size_t>(rows[k])];
  };
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(size));
  // The powers are smooth (the contact laws are smoothed) products of O(1e5 N) forces and
  // O(1e3 m/s) velocities; central differences at 1e-7 relative steps are good to ~1e-7 of
  // the rows' scale, 1e-5 leaves room for the stiff penalty terms' curvature.
  EXPECT_TRUE(testing::CheckJacobian(f, x, analytic, 1e-5, 1e-7));
  // The diagonal is cj (here 0 + cj = 1 at cj = 1).
  const CscPattern& p = audit.JacobianPattern();
  std::vector<double> values(static_cast<size_t>(p.NonZeros()));
  ASSERT_EQ(audit.Jacobian(0.0, y, yp, 1.0, values), EvalStatus::kOk);
  for (size_t i = 0; i < audit.Terms().size(); ++i) {
    const auto row = static_cast<CscPattern::Index>(n + i);
    EXPECT_EQ(values[static_cast<size_t>(p.At(row, row))], 1.0) << audit.Terms()[i].name;
  }
}

TEST(EnergyAudit, WorkRowsJacobianIsExactOnTheDefaultRound) { CheckWorkRows(CoarseDefaultRound(), 300.0); }

TEST(EnergyAudit, WorkRowsJacobianIsExactOnTheRifledRound) {
  CheckWorkRows(ReadCase("cases/rifled_30mm.toml", {{"part.projectile.elements", "6"}}), 300.0);
}

TEST(EnergyAudit, WorkRowsJacobianIsExactWithPinsDriveAndDamping) {
  // Constraint pins and a spin drive (multipliers), nodal and stiffness-proportional damping.
  CaseSpec c = ReadCase("cases/whirl_rod_driven.toml");
  c.parts[0].damping.nodal_linear_per_s = 3.0;
  c.parts[0].damping.nodal_angular_per_s = 2.0;
  c.parts[0].damping.stiffness_proportional_s = 1e-5;
  const ShotModel model(c);
  const EnergyAuditSystem audit(model);
  ASSERT_EQ(audit.Terms().size(), 2u);  // constraints, damping
  CheckWorkRows(c, 0.0);
  // A penalty pin's damper is damping, its spring strain energy.
  CaseSpec p = testing::RodCase(4);
  p.pins.push_back(testing::Pin(0, PinSpec::Mode::kPoint, PinSpec::Method::kPenalty));
  CheckWorkRows(p, 0.0);
}

TEST(EnergyAudit, ConstantForceWorkIsForceTimesDisplacementAndGravityMgDeltaZ) {
  // A free rod under a constant nodal force at its rear node and gravity: the works are
  // W_F = F·(p(t) − p(0)) of that node and W_g = M g·(cg(t) − cg(0)), exactly for the exact
  // solution. BDF keeps the linear invariants W_F − F·p and W_g − M g·cg of the discrete
  // solution exactly too (W' = F·v and p' = v are integrated alike), so they agree to the
  // Newton iteration's tolerance, far below the integration error.
  CaseSpec c = testing::RodCase(6);
  c.run.t_end_s = 2e-3;
  NodalForceSpec f;
  f.at = testing::NodeAt(0);
  f.fx_n = 5e3;
  f.fy_n = -2e3;
  f.fz_n = 1e3;
  c.forces.push_back(f);
  c.gravity = {0.0, -9.81, 3.0};
  c.solver.rtol = 1e-8;
  const AuditRun run = Fire(c, std::nullopt, 1e-4);
  ASSERT_TRUE(run.summary.Succeeded()) << run.summary.message;
  const ShotModel model(c);
  const EnergyAuditSystem audit(model);
  const auto n = static_cast<size_t>(model.Size());
  // Gravity is one load per node; the force is one load.
  double w_f_audit = 0.0, w_g_audit = 0.0;
  for (size_t i = 0; i < audit.Terms().size(); ++i) {
    ASSERT_EQ(audit.Terms()[i].kind, EnergyAuditSystem::TermKind::kLoad) << audit.Terms()[i].name;
    (audit.Terms()[i].name.find("gravity") != std::string::npos ? w_g_audit : w_f_audit) += run.results.final.work_j[i];
  }
  const Vec3<double> f_G(f.fx_n, f.fy_n, f.fz_n), g(0.0, -9.81, 3.0);
  const double w_f = f_G.dot(NodePosition(run.y_final, 0) - NodePosition(run.y0, 0));
  const double m = model.TotalMass_kg();
  const Vec3<double> dcg = ComputeInvariants(model, std::span(run.y_final).first(n)).cg_G -
                           ComputeInvariants(model, std::span(run.y0).first(n)).cg_G;
  const double w_g = m * g.dot(dcg);
  std::printf("force work: audit %.12g J, F·Δp %.12g J; gravity work: audit %.12g J, M g·Δcg %.12g J\n", w_f_audit,
              w_f, w_g_audit, w_g);
  EXPECT_GT(std::abs(w_f), 1.0);  // the check is not vacuous
  EXPECT_NEAR(w_f_audit, w_f, 1e-7 * std::abs(w_f));
  EXPECT_NEAR(w_g_audit, w_g, 1e-7 * std::abs(w_g) + 1e-12);
  // The balance itself is the integration error of KE and SE through the axial waves the
  // force step starts (measured 1.06e-6 at rtol 1e-8); 1e-5 is an order below the 1e-4.
  EXPECT_LT(run.results.max_residual_rel, 1e-5);
}

TEST(EnergyAudit, EverySolverIntegratesTheWorkStates) {
  // The audited system through the ODE-form solvers (cvode, arkode: rate diagonal 1 on the
  // work rows) and generalised-α: each is a linear method (multistep, Runge–Kutta, α), so
  // each keeps the linear invariant W_F − F·p of a constant force to its nonlinear solver's
  // tolerance (none for the explicit one), as IDA does above.
  CaseSpec c = testing::RodCase(4);
  c.run.t_end_s = 5e-4;
  NodalForceSpec f;
  f.at = testing::NodeAt(0);
  f.fx_n = 5e3;
  f.fy_n = -2e3;
  c.forces.push_back(f);
  c.solver.rtol = 1e-8;
  c.solver.fixed_step_s = 1e-6;  // genalpha only
  for (const char* solver : {"ida-dense", "cvode-klu", "arkode-dopri5", "genalpha"}) {
    c.run.solver = solver;
    const AuditRun run = Fire(c, std::nullopt, 1e-4);
    ASSERT_TRUE(run.summary.Succeeded()) << solver << ": " << run.summary.message;
    const double w_f = Vec3<double>(f.fx_n, f.fy_n, 0.0).dot(NodePosition(run.y_final, 0) - NodePosition(run.y0, 0));
    ASSERT_EQ(run.results.term_names.size(), 1u);
    std::printf("%s: force work audit %.12g J, F·Δp %.12g J, balance residual %.3g of the work\n", solver,
                run.results.final.work_j[0], w_f, run.results.max_residual_rel);
    EXPECT_GT(std::abs(w_f), 0.1) << solver;
    EXPECT_NEAR(run.results.final.work_j[0], w_f, 1e-7 * std::abs(w_f)) << solver;
    // The balance: integration error of KE and SE (rtol 1e-8; genalpha h = 1e-6 s, second order).
    EXPECT_LT(run.results.max_residual_rel, 1e-4) << solver;
  }
}

TEST(EnergyAudit, FreeSpinningRigidBodyKeepsItsKineticEnergy) {
  // A torque-free rigid body spinning at 500 rad/s and coning (ω_y ≠ 0): no load, no
  // damping, so no work term, and KE is constant; the residual is its integration drift.
  CaseSpec c = testing::RodCase(4, 0.2, 0.03);
  c.run.shot_model = RunSpec::ShotModel::kRigid;
  c.run.t_end_s = 0.02;
  c.initial.spin_rate_rad_s = 500.0;
  c.initial.angular_velocity_y_rad_s = 5.0;
  c.solver.rtol = 1e-9;
  const AuditRun run = Fire(c, std::nullopt, 1e-3);
  ASSERT_TRUE(run.summary.Succeeded()) << run.summary.message;
  EXPECT_TRUE(run.results.term_names.empty());
  const double ke0 = run.results.initial.kinetic_j;
  EXPECT_GT(ke0, 1.0);
  std::printf("free spinning body: KE0 %.9g J, max relative balance residual %.3g\n", ke0, run.results.max_residual_rel);
  // rtol 1e-9 on ω: KE = ½ ωᵀIω is good to ~2e-9 per step; 1e-7 over the run's 20 ms.
  EXPECT_LT(run.results.max_residual_rel, 1e-7);
}

void ExpectClosesAndConverges(const CaseSpec& spec, const char* what) {
  // Loose, case, tight tolerances: the residual is integration error, so it must fall.
  const double rtol = spec.solver.rtol;
  std::vector<double> residuals, at_exit;
  for (double r : {100.0 * rtol, 10.0 * rtol, rtol}) {
    const AuditRun run = Fire(spec, r);
    ASSERT_TRUE(run.summary.Succeeded() || run.summary.reason == TerminationReason::kStoppedByObserver)
        << run.summary.message;
    ASSERT_TRUE(run.results.has_exit) << what;
    const EnergyBalance& b = run.results.at_exit;
    double largest = std::max(std::abs(b.kinetic_j - run.results.initial.kinetic_j), std::abs(b.strain_j - run.results.initial.strain_j));
    for (double w : b.work_j) largest = std::max(largest, std::abs(w));
    std::printf("%s rtol %.0e: KE %.6g J, SE %.6g J, Σ W %.6g J, Σ|W| %.6g J, residual at exit %.3g J (%.3g), max %.3g, "
                "max over the largest term %.3g, %ld steps\n",
                what, r, b.kinetic_j, b.strain_j, b.total_work_j, b.work_scale_j, b.residual_j, b.residual_rel,
                run.results.max_residual_rel, run.results.max_residual_j / largest, run.summary.steps);
    for (size_t i = 0; i < b.work_j.size(); ++i) std::printf("    %-34s %.6g J\n", run.results.term_names[i].c_str(), b.work_j[i]);
    residuals.push_back(run.results.max_residual_rel);
    at_exit.push_back(b.residual_rel);
  }
  // The bound: 1e-4 of the total work, at every output, at the case's own tolerance.
  EXPECT_LT(residuals.back(), 1e-4) << what;
  EXPECT_LT(at_exit.back(), 1e-4) << what;
  EXPECT_LT(residuals.back(), residuals.front()) << what << ": the residual does not fall with rtol";
}

TEST(EnergyAudit, BalanceClosesOnTheDefaultRound) { ExpectClosesAndConverges(CoarseDefaultRound(), "apfsds_120mm (20+6 elements)"); }

TEST(EnergyAudit, BalanceClosesOnTheRifledRound) {
  // 24 elements instead of the converged 96, for a test of seconds.
  ExpectClosesAndConverges(ReadCase("cases/rifled_30mm.toml", {{"part.projectile.elements", "24"}}), "rifled_30mm (24 elements)");
}

/// The tank gun (cases/tank_gun_120mm.toml) on coarse meshes: 20 + 6 shot elements (80 + 24
/// in the case) and 20 barrel elements (60), so a firing to shot exit takes seconds.
CaseSpec CoarseTankGun() {
  return ReadCase("cases/tank_gun_120mm.toml",
                  {{"part.penetrator.elements", "20"}, {"part.sabot.elements", "6"}, {"barrel.elements", "20"}});
}

TEST(EnergyAudit, WorkRowsJacobianIsExactWithTheBarrel) {
  // Every barrel term: its weight, the recoil system, the breech pressure, the bearings, the
  // bands on the barrel (both sides), and the barrel's nodal and element damping (set here;
  // the case has none). The shot moves down the bore at 300 m/s, the barrel recoils at 5 m/s.
  CaseSpec c = CoarseTankGun();
  c.barrel.damping.nodal_linear_per_s = 3.0;
  c.barrel.damping.nodal_angular_per_s = 2.0;
  c.barrel.damping.stiffness_proportional_s = 1e-6;
  const ShotModel model(c);
  const EnergyAuditSystem audit(model);
  std::vector<std::string> names;
  for (const auto& t : audit.Terms()) names.push_back(t.name);
  for (const char* expected : {"recoil system", "barrel gravity", "breech pressure", "bearing[0]", "bearing[1]",
                               "band 'driving' on the barrel", "band 'front' on the barrel", "barrel damping",
                               "friction band 'front' on the barrel"})
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  CheckWorkRows(c, 300.0, -5.0);
}

TEST(EnergyAudit, BalanceClosesOnTheTankGun) {
  // Shot and barrel: KE and SE of both, every work of the barrel's loads (issue 14).
  ExpectClosesAndConverges(CoarseTankGun(), "tank_gun_120mm (20+6, barrel 20 elements)");
}

CaseSpec RifledRoundInABarrel() {
  return ReadCaseFile(std::string(SHOTDYN_TEST_DATA_DIR) + "/cases/good/rifled_30mm_barrel.toml", SolverNames());
}

TEST(EnergyAudit, WorkRowsJacobianIsExactWithRiflingOnTheBarrel) {
  const ShotModel model(RifledRoundInABarrel());
  const EnergyAuditSystem audit(model);
  std::vector<std::string> names;
  for (const auto& t : audit.Terms()) names.push_back(t.name);
  EXPECT_NE(std::find(names.begin(), names.end(), "rifling at band 'driving' on the barrel"), names.end());
  EXPECT_EQ(std::find(names.begin(), names.end(), "rifling at band 'driving'"), names.end());  // not on the shot alone
  CheckWorkRows(RifledRoundInABarrel(), 300.0, -3.0);
}

TEST(EnergyAudit, BalanceClosesOnTheRifledRoundInABarrel) {
  // The grooves' torque on the shot and its reaction on the barrel: their power is
  // −(J/τ) s² ≤ 0, a dissipation that must close the balance with the barrel's roll.
  ExpectClosesAndConverges(RifledRoundInABarrel(), "rifled_30mm in a barrel (24 elements, barrel 24)");
}

TEST(EnergyAudit, LoadsPerNodeAreOneTerm) {
  EXPECT_EQ(EnergyAuditSystem::LoadGroupName("gravity at penetrator.node[3]"), "gravity");
  EXPECT_EQ(EnergyAuditSystem::LoadGroupName("interface[0] penetrator.node[7] to sabot.element[0]"), "interface[0]");
  EXPECT_EQ(EnergyAuditSystem::LoadGroupName("band 'front'"), "band 'front'");
  EXPECT_EQ(EnergyAuditSystem::LoadGroupName("rifling at band 'driving'"), "rifling at band 'driving'");
  const ShotModel model(CoarseDefaultRound());
  const EnergyAuditSystem audit(model);
  std::vector<std::string> names;
  for (const auto& t : audit.Terms()) names.push_back(t.name);
  const std::vector<std::string> expected = {"gravity", "pressure on part 'sabot'", "band 'driving'", "band 'front'",
                                             "interface[0]", "damping", "friction band 'driving'", "friction band 'front'"};
  EXPECT_EQ(names, expected);
}

/// The case run by RunCase with its outputs in `dir` (emptied first).
CaseRun RunCaseInFreshDir(const CaseSpec& c, const std::filesystem::path& dir) {
  const ShotModel model(c);
  auto solver = CreateSolver(c.run.solver, c.solver);
  std::filesystem::remove_all(dir);
  CaseRunOptions options;
  options.output_dir = dir;
  return RunCase(c, model, *solver, options);
}

std::string FirstLine(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

TEST(EnergyAudit, CaseRunWritesEnergyCsvAndTheSummary) {
  CaseSpec c = testing::RodCase(4);
  c.run.t_end_s = 2e-4;
  c.output.interval_s = 2e-5;
  NodalForceSpec f;
  f.at = testing::NodeAt(0);
  f.fx_n = 1e3;
  c.forces.push_back(f);
  c.output.energy_audit = true;
  const auto dir = std::filesystem::temp_directory_path() / "shotdyn_energy_audit_case_run";
  const CaseRun run = RunCaseInFreshDir(c, dir);
  ASSERT_TRUE(run.summary.Succeeded()) << run.summary.message;
  const std::string header = FirstLine(dir / "energy.csv");
  EXPECT_EQ(header.rfind("t,kinetic_energy_j,strain_energy_j,work_", 0), 0u) << header;
  EXPECT_NE(header.find("residual_rel"), std::string::npos) << header;
  EXPECT_NE(run.summary_json.find("\"energy_audit\": {"), std::string::npos);
  EXPECT_NE(run.summary_json.find("\"max_residual_rel\""), std::string::npos);
  EXPECT_TRUE(run.results.energy_audit.enabled);
  EXPECT_LT(run.results.energy_audit.max_residual_rel, 1e-4);
  std::filesystem::remove_all(dir);
}

TEST(EnergyAudit, CaseRunWithABarrelWritesItsTerms) {
  // The reader takes output.energy_audit with a [barrel] (it refused it before issue 14's
  // audit), and the run's energy.csv has the barrel's terms and kinetic energy.
  const CaseSpec c = ReadCase("cases/tank_gun_120mm.toml",
                              {{"part.penetrator.elements", "10"}, {"part.sabot.elements", "4"}, {"barrel.elements", "12"},
                               {"run.t_end", "2e-4"}, {"output.snapshot_times", "[1e-4]"}, {"output.energy_audit", "true"}});
  ASSERT_TRUE(c.output.energy_audit);
  const auto dir = std::filesystem::temp_directory_path() / "shotdyn_energy_audit_barrel_case_run";
  const CaseRun run = RunCaseInFreshDir(c, dir);
  ASSERT_TRUE(run.summary.Succeeded()) << run.summary.message;
  const std::string header = FirstLine(dir / "energy.csv");
  for (const char* column : {"work_breech_pressure_j", "work_bearing_0_j", "work_band_driving_on_the_barrel_j",
                             "work_friction_band_driving_on_the_barrel_j", "barrel_kinetic_energy_j"})
    EXPECT_NE(header.find(column), std::string::npos) << column << " not in " << header;
  // 0.2 ms of firing at rtol 1e-6: the balance to the integration error (1e-4, the bound).
  EXPECT_LT(run.results.energy_audit.max_residual_rel, 1e-4);
  std::filesystem::remove_all(dir);
}

TEST(EnergyAudit, CaseKeyIsABoolean) {
  const std::string base = "[run]\nt_end = 1e-3\n[[part]]\nname = \"rod\"\nelements = 2\n[part.material]\nE = 2e11\nnu = 0.3\nrho = 7850\n[[part.section]]\nlength = 1.0\nouter_diameter = 0.01\n[output]\n";
  EXPECT_TRUE(ReadCaseString(base + "energy_audit = true\n", "t.toml", SolverNames()).output.energy_audit);
  EXPECT_FALSE(ReadCaseString(base, "t.toml", SolverNames()).output.energy_audit);
  try {
    (void)ReadCaseString(base + "energy_audit = \"yes\"\n", "t.toml", SolverNames());
    FAIL() << "accepted a string";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("energy_audit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace shotdyn
