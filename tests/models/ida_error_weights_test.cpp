// IDA's error weights from our one-pass weight function (solvers/ida/ida_error_weights.h)
// against IDA's own (IDASVtolerances), bit for bit, as IDA itself computes and reports them
// (IDAGetErrWeights): on real states of a fired round and on a state with every sign and
// scale; and a non-positive weight fails IDA's set-up the same way with either.
// Here because it needs the shot models for a real state (tests/solvers links only the solvers).

#include "solvers/ida/ida_error_weights.h"

#include <idas/idas.h>
#include <idas/idas_ls.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lib/io/case_reader.h"
#include "models/shot/shot_model.h"
#include "solvers/common/solver_support.h"
#include "solvers/common/sundials_handles.h"
#include "solvers/common/sundials_support.h"
#include "solvers/ida/ida_solver.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

int NoResidual(sunrealtype, N_Vector, N_Vector, N_Vector, void*) { return 0; }

struct Recorded {
  int code = 0;
  std::string function, message;
};

void Record(int code, const char*, const char* function, char* message, void* data) {
  auto& r = *static_cast<Recorded*>(data);
  r.code = code;
  r.function = function != nullptr ? function : "";
  r.message = message != nullptr ? message : "";
}

struct Outcome {
  int flag = 0;
  std::string failed_in;  // the IDA function that reported the failure, and its message
  std::string message;
  std::vector<double> weights;
};

/// IDA's first IDASolve with tout = t0: IDAInitialSetup computes the weights of y, then IDASolve
/// refuses the zero-length interval (the set-up wants a linear solver: matrix-free GMRES, never
/// used). `ours`: our weight function.
Outcome IdaWeights(std::span<const double> y, double rtol, std::span<const double> atol, bool ours) {
  const sundials::Context context = sundials::MakeContext();
  const sundials::Vector yv = sundials::MakeSerialVector(y, context);
  const sundials::Vector ypv = sundials::MakeSerialVector(std::vector<double>(y.size(), 0.0), context);
  const sundials::Vector atolv = sundials::MakeSerialVector(atol, context);
  const sundials::Vector ewt = sundials::MakeSerialVector(std::vector<double>(y.size(), 0.0), context);
  void* ida = IDACreate(context.Get());
  Recorded recorded;
  ErrorWeights weights(rtol, atol);
  EXPECT_EQ(IDASetErrHandlerFn(ida, Record, &recorded), IDA_SUCCESS);
  EXPECT_EQ(IDAInit(ida, NoResidual, 0.0, yv.Get(), ypv.Get()), IDA_SUCCESS);
  EXPECT_EQ(IDASVtolerances(ida, rtol, atolv.Get()), IDA_SUCCESS);
  SUNLinearSolver gmres = SUNLinSol_SPGMR(yv.Get(), SUN_PREC_NONE, 5, context.Get());
  EXPECT_EQ(IDASetLinearSolver(ida, gmres, nullptr), IDA_SUCCESS);
  if (ours) {
    EXPECT_EQ(IDASetUserData(ida, &weights), IDA_SUCCESS);
    EXPECT_EQ(IDAWFtolerances(ida, ErrorWeights::Callback), IDA_SUCCESS);
  }
  Outcome outcome;
  sunrealtype t = 0.0;
  outcome.flag = IDASolve(ida, 0.0, &t, yv.Get(), ypv.Get(), IDA_NORMAL);
  outcome.failed_in = recorded.function;
  outcome.message = recorded.message;
  if (outcome.failed_in == "IDASolve") {  // past the set-up: the weights are IDA's current ones
    EXPECT_EQ(IDAGetErrWeights(ida, ewt.Get()), IDA_SUCCESS);
    const std::span<const double> w = sundials::ConstView(ewt.Get(), y.size());
    outcome.weights.assign(w.begin(), w.end());
  }
  IDAFree(&ida);
  SUNLinSolFree(gmres);
  return outcome;
}

/// Both ways through IDA give the same weights, bit for bit (none may be the unset 0).
void ExpectBitwiseSame(std::span<const double> y, double rtol, std::span<const double> atol, const char* what) {
  const Outcome theirs = IdaWeights(y, rtol, atol, false);
  const Outcome ours = IdaWeights(y, rtol, atol, true);
  ASSERT_EQ(theirs.failed_in, "IDASolve") << what << ": " << theirs.message;  // set-up passed, then tout = t0 was refused
  ASSERT_EQ(ours.failed_in, "IDASolve") << what << ": " << ours.message;
  EXPECT_EQ(theirs.flag, ours.flag) << what;
  ASSERT_EQ(theirs.weights.size(), y.size());
  ASSERT_EQ(ours.weights.size(), y.size());
  size_t differing = 0;
  for (size_t i = 0; i < y.size(); ++i) {
    EXPECT_GT(theirs.weights[i], 0.0) << what << " component " << i;
    if (std::memcmp(&theirs.weights[i], &ours.weights[i], sizeof(double)) != 0) ++differing;
  }
  EXPECT_EQ(differing, 0u) << what << ": components whose weight differs in its bits, of " << y.size();
}

TEST(IdaErrorWeightsTest, EqualIdasOwnBitForBitOnStatesOfAFiredRound) {
  const ShotModel model(ReadCaseFile(std::string(SHOTDYN_SOURCE_DIR) + "/cases/apfsds_120mm.toml", SolverNames(),
                                     {{"part.penetrator.elements", "20"}, {"part.sabot.elements", "6"}}));
  SolverOptions options;
  options.rtol = 1e-6;
  const std::vector<double> atol =
      solver_support::AbsoluteTolerances(model, options, options.atol_multiplier);
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
  model.InitialState(0.0, y, yp);
  ExpectBitwiseSame(y, options.rtol, atol, "initial state");
  // States in bore (pressure rise, bands and interface loaded), from an IDA run.
  std::vector<std::vector<double>> states;
  IdaSolver solver(IdaLinearSolverKind::kKlu, options);
  const SolverSummary s = solver.Solve(model, 0.0, y, yp, std::vector<double>{0.5e-3, 2e-3},
                                       [&](double t, std::span<const double> yy, std::span<const double>) {
                                         if (t > 0.0) states.emplace_back(yy.begin(), yy.end());
                                         return true;
                                       });
  ASSERT_TRUE(s.Succeeded()) << s.message;
  ASSERT_EQ(states.size(), 2u);
  for (const auto& state : states) ExpectBitwiseSame(state, options.rtol, atol, "state in bore");
}

TEST(IdaErrorWeightsTest, EqualIdasOwnBitForBitOverSignsAndScales) {
  // Every sign and 30 decades, with atol from 0 to 1 and rtol not a power of two: any second
  // rounding (a fused multiply-add, a reciprocal times in place of a division) shows in some bits.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0), decade(-15.0, 15.0);
  const size_t n = 4000;
  std::vector<double> y(n), atol(n);
  for (size_t i = 0; i < n; ++i) {
    y[i] = i % 97 == 0 ? 0.0 : mantissa(rng) * std::pow(10.0, decade(rng));
    atol[i] = i % 89 == 0 ? 0.0 : std::abs(mantissa(rng)) * std::pow(10.0, decade(rng) / 3.0 - 5.0);
  }
  y[0] = 1.0;  // atol[0] = 0 with y[0] ≠ 0: a positive weight from rtol alone
  ExpectBitwiseSame(y, 3.3e-7, atol, "random state");
}

TEST(IdaErrorWeightsTest, ANonPositiveWeightFailsIdasSetUpAsIdasOwnDoes) {
  // atol_3 = 0 and y_3 = 0: rtol |y_3| + atol_3 = 0. IDA's own check (N_VMin ≤ 0) refuses it.
  const std::vector<double> y = {1.0, -2.0, 3.0, 0.0, 5.0};
  const std::vector<double> atol = {1e-3, 1e-3, 1e-3, 0.0, 1e-3};
  const Outcome theirs = IdaWeights(y, 1e-6, atol, false);
  const Outcome ours = IdaWeights(y, 1e-6, atol, true);
  EXPECT_EQ(theirs.flag, IDA_ILL_INPUT);
  EXPECT_EQ(theirs.failed_in, "IDAInitialSetup");
  EXPECT_EQ(ours.flag, theirs.flag);
  EXPECT_EQ(ours.failed_in, theirs.failed_in);
  std::vector<double> w(y.size());
  EXPECT_FALSE(ErrorWeights(1e-6, atol).Compute(y, w));
  EXPECT_TRUE(ErrorWeights(1e-6, atol).Compute(std::vector<double>{1.0, -2.0, 3.0, 1e-300, 5.0}, w));
}

}  // namespace
}  // namespace shotdyn
