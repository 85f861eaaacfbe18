// User-defined load, end to end.
//
// Description: a C++ Load subclass (a linear transverse spring on one node, written
// without derivatives, so the Jacobian is the default finite-difference one) is
// registered under the name "transverse_spring"; the case file selects it with
// [[user_load]] type = "transverse_spring" and passes its parameters. The example
// builds the model, integrates it with two solvers (IDA + KLU and IDA + dense) and
// compares both with the analytic motion y(t) = (v0/ω) sin(ωt), ω = √(k/m).
//
// Sample run:
//   build/examples/user_load_example examples/user_load/spring_mass.toml
// Expected: the mass, ω, and for each solver the largest error against the analytic
// motion (≲ 1e-6 of the amplitude at rtol 1e-8), steps and wall time; PASS, exit 0.
//
// Steps: 1. define the Load; 2. register its factory; 3. read the case (the reader
// keeps [[user_load]] parameters for the factory); 4. build the ShotModel, which calls
// the factory; 5. solve with each solver; 6. compare.

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "lib/solve/simulate.h"
#include "lib/io/case_reader.h"
#include "models/loads/load_registry.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"

namespace {

// 1. F_y = −k (y − y_anchor) on one node, y_anchor its reference position.
class TransverseSpring final : public shotdyn::Load {
 public:
  TransverseSpring(int node, double stiffness_n_m, double anchor_y_m)
      : node_{node}, k_(stiffness_n_m), anchor_y_m_(anchor_y_m) {}
  [[nodiscard]] std::string Name() const override { return "transverse spring"; }
  [[nodiscard]] std::span<const int> Nodes() const override { return node_; }
  void Evaluate(double, std::span<const shotdyn::NodeKinematics<double>> x,
                std::span<shotdyn::NodeWrench<double>> out) const override {
    out[0].f_G = shotdyn::Vec3<double>(0.0, -k_ * (x[0].p_GN_G(1) - anchor_y_m_), 0.0);
    out[0].m_L.setZero();
  }

 private:
  int node_[1];
  double k_, anchor_y_m_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CASE.toml\n", argv[0]);
    return 2;
  }
  // 2. Register before any model is built.
  shotdyn::RegisterLoad("transverse_spring", [](const shotdyn::UserLoadContext& c) {
    const std::string part = c.StringOr("part", c.model.Parts().front().name);
    const auto at = c.model.Attach(part, c.Number("station"));
    std::vector<std::unique_ptr<shotdyn::Load>> loads;
    loads.push_back(std::make_unique<TransverseSpring>(at.node, c.Number("stiffness"), c.model.Node(at.node).p0_GN_G(1)));
    return loads;
  });
  try {
    // 3., 4.
    const shotdyn::CaseSpec spec = shotdyn::ReadCaseFile(argv[1], shotdyn::SolverNames());
    const shotdyn::ShotModel model(spec);
    const double m = model.TotalMass_kg(), k = spec.user_loads.at(0).numbers.at("stiffness");
    const double v0 = spec.initial.velocity_y_m_s, w = std::sqrt(k / m);
    std::printf("mass %.6g kg, k %.6g N/m: omega %.6g rad/s, amplitude %.6g mm\n", m, k, w, 1e3 * v0 / w);
    int failed = 0;
    for (const std::string solver_name : {"ida-klu", "ida-dense"}) {
      // 5.
      const int node = model.Attach(spec.parts.front().name, 0.2).node;
      const double y_ref = model.Node(node).p0_GN_G(1);
      std::vector<double> times;
      for (int i = 1; i <= 400; ++i) times.push_back(spec.run.t_end_s * i / 400.0);
      double max_err = 0.0;
      auto solver = shotdyn::CreateSolver(solver_name, spec.solver);
      const auto summary = shotdyn::Simulate(model, *solver, times,
                                         [&](double t, std::span<const double> y, std::span<const double>) {
                                           const double yy = y[static_cast<size_t>(node) * shotdyn::kNodeStateSize + 1] - y_ref;
                                           max_err = std::max(max_err, std::abs(yy - v0 / w * std::sin(w * t)));
                                           return true;
                                         });
      // 6. BDF2 at rtol 1e-8 over 3 periods: a phase error of order rtol per step, ~1e-5 of the
      // amplitude at worst; 1e-3 of the amplitude leaves room and still catches a wrong ω or sign.
      const bool ok = summary.Succeeded() && max_err < 1e-3 * v0 / w;
      failed += !ok;
      std::printf("%s  %-9s max |y - (v0/w) sin wt| = %.3g m (%.3g of the amplitude), %ld steps, %.3g s wall\n",
                  ok ? "PASS" : "FAIL", solver_name.c_str(), max_err, max_err / (v0 / w), summary.steps,
                  summary.wall_time_s);
    }
    return failed == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "user_load_example: error: %s\n", e.what());
    return 2;
  }
}
