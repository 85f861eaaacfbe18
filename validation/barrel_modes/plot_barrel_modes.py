#!/usr/bin/env python3
"""Plot of the barrel frequencies validation: cantilever frequency error against mesh size.

Usage: plot_barrel_modes.py DIR   (DIR holds convergence.csv written by check_barrel_modes)
Writes barrel_modes.png into DIR.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import plt, read_csv as read, save_figure, run_script  # noqa: E402


def main(d):
    c = read(os.path.join(d, "convergence.csv"))
    n = c["elements"]
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for m, mark in ((1, "o-"), (2, "s-")):
        ax.semilogx(n, [100 * e for e in c[f"error_mode{m}"]], mark, label=f"mode {m} (βL = {'1.8751' if m == 1 else '4.6941'})")
    ax.axhline(1.0, color="r", lw=0.8, ls="--")
    ax.axhline(-1.0, color="r", lw=0.8, ls="--", label="±1 % limit")
    ax.set_xlabel("elements N")
    ax.set_ylabel("error against Euler–Bernoulli [%]")
    ax.set_title("Uniform barrel clamped at the breech: bending frequencies")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, d, "barrel_modes.png")


if __name__ == "__main__":
    run_script(main, __doc__)
