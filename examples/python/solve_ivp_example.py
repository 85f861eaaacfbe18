#!/usr/bin/env python3
"""Integrate a shotdyn model with scipy's solve_ivp and compare it with ida-klu.

The default round (by default on a coarse 8 + 4 element mesh) has no constraint
multipliers, so it has the ODE form y' = f(t, y) = -F(t, y, 0)/D with the sparse Jacobian
df/dy (shotdyn.Model.ode_rhs / ode_jacobian). solve_ivp's implicit methods Radau (order 5)
and BDF (orders 1-5) integrate it given that Jacobian; the same Recorder as a run
(Model.launch) turns their trajectories into launch parameters at shot exit, which are
compared with ida-klu's on the same case, tolerances and output times.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/solve_ivp_example.py
    ... --full            # the default round's own 40 + 12 element mesh
    ... --rtol 1e-6       # tighter than the case's 1e-5
"""

import argparse
import time

import numpy as np
from scipy.integrate import solve_ivp

import shotdyn

COARSE = {"part.penetrator.elements": 8, "part.sabot.elements": 4}
# Launch values compared (summary["launch"]["at_exit"]) and their units for printing.
COMPARED = [("t_s", 1e3, "ms"), ("axial_velocity_m_s", 1.0, "m/s"), ("pitch_rad", 1e3, "mrad"),
            ("yaw_rad", 1e3, "mrad"), ("pitch_rate_rad_s", 1.0, "rad/s"), ("yaw_rate_rad_s", 1.0, "rad/s"),
            ("bounce_velocity_y_m_s", 1.0, "m/s"), ("bend_m", 1e3, "mm")]


def absolute_tolerances(model, options):
    """The per-kind atol every shotdyn solver uses (SolverOptions), one per component."""
    by_kind = {"position": options["atol_position_m"], "velocity": options["atol_velocity_m_s"],
               "orientation": options["atol_orientation"],
               "angular_velocity": options["atol_angular_velocity_rad_s"]}
    return np.array([by_kind[k] for k in model.kinds])


def run_ida(case, solver="ida-klu"):
    start = time.perf_counter()
    r = case.run(solver=solver)
    s = r.solver_summary
    return {"method": solver, "wall_s": time.perf_counter() - start,
            "solver_wall_s": r.summary["timing"]["solver_wall_time_s"], "steps": s["steps"],
            "rhs_evals": s["residual_evaluations"], "jac_evals": s["jacobian_evaluations"],
            "factorisations": s["linear_setups"], "launch": r.at_exit, "status": r.status}


def run_scipy(case, method, t_stop):
    """solve_ivp on the ODE form from the model's initial state to t_stop."""
    model = case.model()
    options = case.solver_options
    y0, _ = model.initial_state(0.0)
    times = [t for t in case.output_times if t <= t_stop]
    counts = {"rhs": 0, "jac": 0}

    def f(t, y):
        counts["rhs"] += 1
        return model.ode_rhs(t, y)

    def jac(t, y):
        counts["jac"] += 1
        return model.ode_jacobian(t, y)

    start = time.perf_counter()
    sol = solve_ivp(f, (0.0, times[-1]), y0, method=method, jac=jac, rtol=options["rtol"],
                    atol=absolute_tolerances(model, options), dense_output=True)
    solver_wall = time.perf_counter() - start
    if not sol.success:
        raise RuntimeError(f"{method}: {sol.message}")
    # The outputs a run records, from the dense output, through the run's Recorder.
    launch = model.launch(times, sol.sol(times))
    return {"method": f"scipy {method}", "wall_s": time.perf_counter() - start, "solver_wall_s": solver_wall,
            "steps": len(sol.sol.ts) - 1, "rhs_evals": counts["rhs"], "jac_evals": counts["jac"],
            "factorisations": sol.nlu, "launch": launch.get("at_exit"), "status": "complete"}


def compare(full=False, rtol=None, methods=("Radau", "BDF"), quiet=False):
    """Runs ida-klu and each scipy method on the default round; returns their rows."""
    overrides = {} if full else dict(COARSE)
    if rtol is not None:
        overrides["solver.rtol"] = rtol
    case = shotdyn.default_case(set=overrides)
    model = case.model()
    if not model.has_ode_form:
        raise SystemExit(f"no ODE form: {model.ode_refusal}")
    rows = [run_ida(case)]
    # The reference: ida-klu with rtol and every atol 1000 times tighter.
    o = case.solver_options
    reference_case = case.with_overrides({"solver.rtol": 1e-3 * o["rtol"],
                                          "solver.atol_position": 1e-3 * o["atol_position_m"],
                                          "solver.atol_velocity": 1e-3 * o["atol_velocity_m_s"],
                                          "solver.atol_orientation": 1e-3 * o["atol_orientation"],
                                          "solver.atol_angular_velocity": 1e-3 * o["atol_angular_velocity_rad_s"]})
    reference = run_ida(reference_case)
    reference["method"] = "reference"
    # Integrate a little past ida-klu's shot exit (the Recorder finds the exit between two
    # outputs; integrating on to the case's 8 ms upper limit would only add cost after it).
    t_stop = min(case.t_end, 1.05 * rows[0]["launch"]["t_s"])
    rows += [run_scipy(case, m, t_stop) for m in methods]
    for r in rows:  # relative deviation of every launch value from the reference
        r["deviation"] = {k: abs(r["launch"][k] - reference["launch"][k]) / abs(reference["launch"][k])
                          for k, _, _ in COMPARED}
    if not quiet:
        print(f"default round, {model.node_count} nodes, {model.size} states, {model.nonzeros} Jacobian "
              f"non-zeros, rtol {case.solver_options['rtol']:g}")
        print(f"{'method':<12}{'wall s':>9}{'solve s':>9}{'steps':>8}{'f evals':>9}{'J evals':>9}{'LUs':>7}")
        for r in rows:
            print(f"{r['method']:<12}{r['wall_s']:9.3f}{r['solver_wall_s']:9.3f}{r['steps']:8d}{r['rhs_evals']:9d}"
                  f"{r['jac_evals']:9d}{r['factorisations']:7d}")
        print(f"launch values at shot exit (in brackets: relative deviation from the reference, ida-klu at "
              f"rtol {reference_case.solver_options['rtol']:g}, {reference['steps']} steps):")
        print(f"{'':<26}" + "".join(f"{r['method']:>22}" for r in rows) + f"{'reference':>14}")
        for key, scale, unit in COMPARED:
            print(f"{key + ' [' + unit + ']':<26}" +
                  "".join(f"{scale * r['launch'][key]:12.6g} ({r['deviation'][key]:7.1e})" for r in rows) +
                  f"{scale * reference['launch'][key]:14.6g}")
    return rows, reference


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--full", action="store_true", help="the default 40 + 12 element mesh (slower)")
    parser.add_argument("--rtol", type=float, help="relative tolerance (default: the case's, 1e-5)")
    parser.add_argument("--methods", nargs="+", default=["Radau", "BDF"])
    args = parser.parse_args()
    compare(args.full, args.rtol, args.methods)


if __name__ == "__main__":
    main()
