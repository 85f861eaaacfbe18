#!/usr/bin/env python3
"""Plot of the barrel droop validation: the model's static droop against beam theory.

Usage: plot_barrel_droop.py DIR   (DIR holds droop.csv written by check_barrel_droop)
Writes barrel_droop.png into DIR.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import finish_axes, plt, read_csv as read, save_figure, run_script  # noqa: E402


def main(d):
    c = read(os.path.join(d, "droop.csv"))
    s = c["station_m"]
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(6.5, 6), sharex=True)
    ax.plot(s, [1e3 * v for v in c["reference_droop_m"]], "k-", lw=1.2, label="beam theory (quadrature)")
    ax.plot(s, [1e3 * v for v in c["model_droop_m"]], "o", ms=3, label="model (static Newton, KLU)")
    finish_axes(ax, "droop y [mm]", "Barrel on two bearings under gravity")
    peak = max(abs(v) for v in c["reference_droop_m"])
    ax2.plot(s, [100 * (m - r) / peak for m, r in zip(c["model_droop_m"], c["reference_droop_m"])], "o-", ms=3)
    ax2.axhline(0.5, color="r", lw=0.8, ls="--")
    ax2.axhline(-0.5, color="r", lw=0.8, ls="--", label="±0.5 % limit")
    finish_axes(ax2, "error [% of the largest droop]", xlabel="station from the rear end [m]")
    save_figure(fig, d, "barrel_droop.png")


if __name__ == "__main__":
    run_script(main, __doc__)
