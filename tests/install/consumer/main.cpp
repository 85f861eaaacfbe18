// Builds a bowed free rod from a case written in code, integrates it with two solvers of
// the installed library and checks they agree: the install test's consumer.
#include <cmath>
#include <cstdio>

#include "lib/io/case_reader.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"

int main() {
  const char* text = R"(
[run]
t_end = 0.002
[[part]]
name = "rod"
elements = 8
[part.material]
E = 2e11
nu = 0.3
rho = 7800.0
[[part.section]]
length = 0.5
outer_diameter = 0.01
[initial]
velocity = [0.0, 0.1, 0.0]
angular_velocity = [0.0, 0.0, 1.0]
)";
  const shotdyn::CaseSpec spec = shotdyn::ReadCaseString(text, "consumer", shotdyn::SolverNames());
  const shotdyn::ShotModel model(spec);
  double tip_y[2] = {0, 0};
  int k = 0;
  for (const char* name : {"ida-klu", "ida-dense"}) {
    std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
    model.InitialState(0.0, y, yp);
    auto solver = shotdyn::CreateSolver(name, spec.solver);
    const std::vector<double> times = {spec.run.t_end_s};
    const auto s = solver->Solve(model, 0.0, y, yp, times, [&](double, std::span<const double> yy, std::span<const double>) {
      tip_y[k] = yy[static_cast<size_t>(8) * shotdyn::kNodeStateSize + 1];
      return true;
    });
    std::printf("%-9s %s, %ld steps, tip y %.9g m\n", name, s.Succeeded() ? "ok" : "FAILED", s.steps, tip_y[k]);
    if (!s.Succeeded()) return 1;
    ++k;
  }
  // Same method and tolerances, different linear algebra: agreement far inside rtol (1e-6 default) × |y|.
  const bool same = std::abs(tip_y[0] - tip_y[1]) <= 1e-6 * std::abs(tip_y[0]) + 1e-12;
  std::printf("%s: the two solvers agree\n", same ? "PASS" : "FAIL");
  return same ? 0 : 1;
}
