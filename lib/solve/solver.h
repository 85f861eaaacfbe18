#pragma once
// The integrator interface. Every solver (implementations in solvers/) takes the
// same SolverOptions and returns the same SolverSummary, so comparisons are fair.

#include <atomic>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "lib/dae/dae_system.h"

namespace shotdyn {

/// How ida-klu solves its Newton systems J x = b (SolverOptions::newton_linear_solver).
enum class NewtonLinearSolver {
  kKlu,         ///< "klu": KLU on the whole J (13 unknowns per node)
  kKluReduced,  ///< "klu-reduced": the kinematic unknowns (positions, orientations) eliminated
                ///< by a block Schur complement, KLU on the rest (6 per node); exact
};

/// "klu" / "klu-reduced".
[[nodiscard]] const char* ToString(NewtonLinearSolver kind);

struct SolverOptions {
  double rtol = 1e-6;                  ///< relative tolerance (dimensionless)
  double atol_position_m = 1e-9;       ///< absolute tolerance on positions [m]
  double atol_velocity_m_s = 1e-6;     ///< on velocities [m/s]
  double atol_orientation = 1e-9;      ///< on quaternion components [-] (≈ half the angle in rad)
  /// On angular velocities [rad/s]. The stress-free initial state of a spinning bowed
  /// rod excites the nodes' rotary-inertia modes (~1e5 rad/s at 10 elements) at ~5e-4 rad/s;
  /// a tolerance below that forces IDA to resolve them (measured: 1e4 steps per 0.05 s at 1e-5).
  double atol_angular_velocity_rad_s = 1e-3;
  /// On energies [J]: the work states the energy audit appends (models/energy). 1e-3 J is
  /// the work of a 1e5 N force over the position tolerance 1e-8 m of the fired cases.
  double atol_energy_j = 1e-3;
  /// On the algebraic multipliers (constraint pins, spin drives) in the implicit solvers'
  /// Newton tests (IDA, and IDACalcIC; genalpha). Multipliers have no common unit and are
  /// algebraic: IDASetSuppressAlg leaves them out of IDA's local error test, but the Newton
  /// tests weight them by 1/(rtol |λ| + atol). The default 1e6 keeps those tests driven by
  /// the differential components. Not scaled by WithRtol. A tight one (with a small
  /// newton_tolerance) converges the multipliers too: on the driven whirl rod at a step held
  /// at 0.5 ms that kept IDA at BDF order 2 (docs/solvers.md, "Driven whirl rod").
  double atol_multiplier = 1e6;
  /// Maximum BDF order (1..5). BDF3–5 are not A-stable near the imaginary axis, where the
  /// undamped high beam modes sit: on the 1 s whirl case order 5 took 3.7e5–1.4e6 steps,
  /// order 2 (A-stable) 1.7e4–2.0e4 (docs/theory.md, "Integrator settings").
  int max_order = 2;
  long max_steps = 5'000'000;          ///< total internal steps allowed for the run
  double initial_step_s = 0.0;         ///< first step [s]; 0 = solver's choice
  double max_step_s = 0.0;             ///< largest step [s]; 0 = unlimited
  bool compute_initial_conditions = true;  ///< run the solver's IC computation for algebraic components
  /// Wall-clock budget for the run [s]; 0 = none. A solver checks it at least once per
  /// internal step and stops with TerminationReason::kWallClockLimit.
  double max_wall_time_s = 0.0;
  /// When set, a solver polls it at least once per internal step and stops with
  /// TerminationReason::kInterrupted once it reads true (set from a signal handler).
  const std::atomic<bool>* interrupt = nullptr;
  /// Generalised-α only: spectral radius at infinite frequency ρ∞ in [0, 1]. 1 keeps every
  /// mode undamped (trapezoidal-like), 0 annihilates the highest ones in one step. 0.8 damps
  /// the unresolved FE modes (rotary inertia, ~1e5 rad/s and above) by 20 % per step while
  /// the resolved bending modes (hω ≪ 1) lose only O((hω)³) per step: the method stays second order.
  double rho_infinity = 0.8;
  /// Generalised-α only: its fixed step [s], required (> 0): genalpha has no adaptive step
  /// control yet and refuses every system while this is 0.
  double fixed_step_s = 0.0;
  /// IDA only (tuning, no case key): re-evaluate the Jacobian when cj has changed by more than
  /// this fraction since the last one (IDASetDeltaCjLSetup; SUNDIALS' default 0.25).
  double ida_delta_cj_lsetup = 0.25;
  /// IDA only: Newton's convergence coefficient (IDASetNonlinConvCoef; SUNDIALS' 0.33): the
  /// iteration stops once its estimated error, in the error test's weighted norm, is below
  /// this. In (0, 1]. Smaller converges the corrections further (docs/solvers.md).
  double newton_tolerance = 0.33;
  /// IDA only: rebuild the Newton matrix before a step once the state has turned by more than
  /// this angle [rad] since the matrix was evaluated (largest |angular-velocity component| at
  /// that evaluation × time since); 0 = off, IDA's own rule only (a new matrix when cj moved by
  /// 25 % or after a Newton failure). The matrix is in gun axes, so on a spinning body a held
  /// one turns against the current one; on the driven whirl rod (63.8 rad/s) that caused about
  /// 70 Newton convergence failures in 0.2 s, none with 0.05 rad (docs/solvers.md). Not applied
  /// to IDAS' simultaneous sensitivity corrector, which has a Newton of its own.
  double jacobian_max_turn_rad = 0.0;
  /// IDA only: Newton iterations a step makes at least before IDA's convergence test may accept
  /// (1 = IDA's own rule; at most 4, IDA's most per attempt). IDA accepts a step's first
  /// iterate on the contraction rate measured on an earlier step; with a held Newton matrix
  /// that leaves part of the predictor's error in the solution, the same sign step after step.
  /// 2 measures the rate on every step. On the driven whirl rod at 0.5 ms steps it took the
  /// orbit error from 2.15 % to 0.42 % (200 elements, 399 steps), BDF2's own, at 1.02–1.11× the
  /// CPU there; on the fired round it doubles the Newton iterations for no gain (docs/solvers.md).
  /// Not applied to IDAS' simultaneous sensitivity corrector, which has a Newton of its own.
  int newton_min_iterations = 1;
  /// KLU fill-reducing ordering (tuning, no case key): 0 AMD, 1 COLAMD (SUNDIALS' default),
  /// 2 natural. Used by ida-klu, cvode-klu and genalpha. AMD: measured on the whirl rod, factorisations 4–6× faster than
  /// COLAMD at 800–3200 elements (docs/solvers.md).
  int klu_ordering = 0;
  /// ida-klu only (case key solver.linear_solver): the Newton systems' linear solver. The reduced
  /// one gives the same solution to rounding (tests/models/reduced_klu_test.cpp) with KLU on
  /// 6 instead of 13 unknowns per node; measured faster on the fired round (docs/solvers.md).
  NewtonLinearSolver newton_linear_solver = NewtonLinearSolver::kKluReduced;

  /// Whether every option lies in its range: tolerances finite and > 0; initial, largest and
  /// fixed steps, the wall-clock budget and jacobian_max_turn_rad finite and >= 0; max_order in
  /// 1..5; newton_min_iterations in 1..4; klu_ordering in 0..2; max_steps > 0; rho_infinity in [0, 1]; newton_tolerance in (0, 1]. When not, and `error` is not null, `*error`
  /// names the first offending option, its value and what was expected, e.g.
  /// "SolverOptions::rtol = -1: expected a finite value > 0". Every solver checks it when
  /// created (and throws std::invalid_argument with that text); as Ceres' Options::IsValid.
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// `options` with rtol set to `rtol` and every absolute tolerance scaled by the same factor,
/// so each keeps its ratio to the relative one (tolerance sweeps, tighter validation runs).
[[nodiscard]] SolverOptions WithRtol(const SolverOptions& options, double rtol);

enum class TerminationReason { kSuccess, kTooMuchWork, kErrorTestFailures, kConvergenceFailures,
                               kResidualFailure, kSetupFailure, kStoppedByObserver,
                               kWallClockLimit, kInterrupted };

struct SolverSummary {
  TerminationReason reason = TerminationReason::kSuccess;
  std::string solver;        ///< e.g. "ida-klu"
  std::string message;       ///< human-readable, names the failure if any
  double t_reached_s = 0.0;
  long steps = 0;
  long residual_evaluations = 0;
  long jacobian_evaluations = 0;
  long linear_setups = 0;    ///< factorisations
  long newton_iterations = 0;
  long error_test_failures = 0;
  long convergence_failures = 0;
  long order_last = 0;
  double step_last_s = 0.0;
  double wall_time_s = 0.0;
  /// Where the wall time went, where the solver measures it (0 otherwise): residual (or
  /// right-hand side) and Jacobian evaluations, factorisations, linear solves.
  double residual_time_s = 0.0;
  double jacobian_time_s = 0.0;
  double factorisation_time_s = 0.0;
  double linear_solve_time_s = 0.0;
  [[nodiscard]] bool Succeeded() const { return reason == TerminationReason::kSuccess; }
};

[[nodiscard]] std::string ToString(TerminationReason reason);

/// Receives the solution at each requested output time. Return false to stop.
using OutputObserver = std::function<bool(double t, std::span<const double> y, std::span<const double> yp)>;

class Solver {
 public:
  virtual ~Solver() = default;
  /// Integrates `system` from (t0, y0, yp0) through every time of `output_times`
  /// (strictly increasing, all > t0), calling `observer` at t0 and at each of them.
  [[nodiscard]] virtual SolverSummary Solve(const DaeSystem& system, double t0, std::span<const double> y0,
                                            std::span<const double> yp0, std::span<const double> output_times,
                                            const OutputObserver& observer) = 0;

  /// Why this solver cannot integrate `system` (e.g. an ODE integrator given algebraic
  /// components), as a sentence fragment naming what to use instead; empty when it can.
  /// Callers ask before Solve so a case is refused before any work is done.
  [[nodiscard]] virtual std::string Refusal(const DaeSystem& system) const;
};

}  // namespace shotdyn
