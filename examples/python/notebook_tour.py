#!/usr/bin/env python3
"""A notebook-style tour of the shotdyn package (docs/python.md): the default round, its
pitch and yaw, a sweep of the penetrator's Young's modulus, two solvers compared.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/notebook_tour.py [--quick]

Each block below is one notebook cell. --quick runs a coarse mesh (for the test suite).
"""
import os
import sys
import tempfile

import matplotlib
matplotlib.use("Agg")  # files, no display; drop this line in Jupyter
import matplotlib.pyplot as plt

import shotdyn

QUICK = "--quick" in sys.argv
mesh = {"part.penetrator.elements": 8, "part.sabot.elements": 4} if QUICK else {}
out = tempfile.mkdtemp(prefix="shotdyn-tour-") if QUICK else "out/tour"
os.makedirs(out, exist_ok=True)

# %% 1. Run the default round (the built-in cases/apfsds_120mm.toml).
case = shotdyn.default_case(set=mesh)
result = case.run()
exit_ = result.at_exit
print(result)
print(f"shot exit at {1e3 * exit_['t_s']:.4f} ms, {exit_['axial_velocity_m_s']:.1f} m/s, "
      f"pitch {1e3 * exit_['pitch_rad']:+.4f} mrad, yaw {1e3 * exit_['yaw_rad']:+.4f} mrad")

# %% 2. Plot pitch and yaw against time (launch.csv as a DataFrame).
launch = result.launch
fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(1e3 * launch["t"], 1e3 * launch["pitch_rad"], label="pitch")
ax.plot(1e3 * launch["t"], 1e3 * launch["yaw_rad"], label="yaw")
ax.axvline(1e3 * exit_["t_s"], color="k", lw=0.8, ls="--", label="shot exit")
ax.set(xlabel="t [ms]", ylabel="angle [mrad]", title=case.title)
ax.legend()
fig.savefig(os.path.join(out, "pitch_yaw.png"), dpi=120)

# %% 3. Sweep the penetrator's Young's modulus: the program's parallel sweep runner.
base = os.path.abspath(os.path.join(out, "base.toml"))
with open(base, "w") as f:
    f.write(case.text)  # the case as run, coarse mesh and all
sweep_file = os.path.join(out, "sweep_E.toml")
with open(sweep_file, "w") as f:
    f.write(f'base = "{base}"\n[[vary]]\nkey = "part.penetrator.material.E"\n'
            'factors = [0.6, 0.8, 1.0, 1.2, 1.4]\n')
table = shotdyn.sweep(sweep_file, jobs=2, out=os.path.join(out, "sweep_E"))
print(table[["part.penetrator.material.E", "pitch_rad", "yaw_rad", "status"]])
fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(table["part.penetrator.material.E"] / 1e9, 1e3 * table["pitch_rate_rad_s"], "o-", label="pitch rate")
ax.plot(table["part.penetrator.material.E"] / 1e9, 1e3 * table["yaw_rate_rad_s"], "s-", label="yaw rate")
ax.set(xlabel="penetrator E [GPa]", ylabel="rate at shot exit [mrad/s]")
ax.legend()
fig.savefig(os.path.join(out, "sweep_E.png"), dpi=120)

# %% 4. Compare two solvers on the same case: cost and launch values.
for solver in ("ida-klu", "cvode-klu"):
    r = case.run(solver=solver)
    s, e = r.solver_summary, r.at_exit
    print(f"{solver:10s} {r.summary['timing']['solver_wall_time_s']:7.3f} s {s['steps']:6d} steps "
          f"{s['residual_evaluations']:6d} residuals {s['linear_setups']:4d} factorisations   "
          f"pitch {1e3 * e['pitch_rad']:+.5f} mrad  yaw rate {e['yaw_rate_rad_s']:+.5f} rad/s")
print(f"figures in {out}")
