#!/usr/bin/env python3
"""Plot of the V5 conservation validation: drift of the invariants against time.

Usage: plot_conservation.py DIR   (DIR holds history.csv written by check_conservation)
Writes conservation_drift.png into DIR.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import plt, read_csv as read, save_figure, run_script  # noqa: E402


def main(d):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    floor = 1e-18  # log axis: exact zeros at t = 0
    runs = [("history.csv", "generalised-alpha, rho_inf = 1", "-")]
    if os.path.exists(os.path.join(d, "history_bdf.csv")):
        runs.append(("history_bdf.csv", "BDF2 (IDA), not checked", ":"))
    for file, run, style in runs:
        h = read(os.path.join(d, file))
        for (key, label), colour in zip((("energy_drift_rel", "energy (relative)"),
                                         ("linear_momentum_drift_rel", "linear momentum / (m Omega a)"),
                                         ("angular_momentum_drift_rel", "angular momentum (relative)")),
                                        ("C0", "C1", "C2")):
            ax.semilogy(h["t"], [max(v, floor) for v in h[key]], lw=0.8, ls=style, color=colour,
                        label=run + ": " + label)
    ax.axhline(1e-6, color="k", lw=0.8, ls="--", label="limit 1e-6")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("drift")
    ax.set_title("V5: free spinning bowed rod, conservation")
    ax.legend(fontsize=8)
    save_figure(fig, d, "conservation_drift.png")


if __name__ == "__main__":
    run_script(main, __doc__)
