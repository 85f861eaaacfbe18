#!/usr/bin/env python3
"""Plot of the free-recoil validation: shot and barrel axial momentum and their imbalance.

Usage: plot_free_recoil.py DIR   (DIR holds momentum.csv written by check_free_recoil)
Writes free_recoil.png into DIR.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import finish_axes, plt, read_csv as read, save_figure  # noqa: E402


def main(d):
    c = read(os.path.join(d, "momentum.csv"))
    t = [1e3 * v for v in c["t"]]
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(6.5, 6), sharex=True)
    ax.plot(t, c["shot_momentum_kg_m_s"], label="shot")
    ax.plot(t, [-v for v in c["barrel_momentum_kg_m_s"]], "--", label="barrel (sign changed)")
    finish_axes(ax, "axial momentum [kg m/s]", "Free recoil: shot and barrel momentum")
    p_exit = c["shot_momentum_kg_m_s"][-1]
    ax2.semilogy(t, [max(abs(v) / abs(p_exit), 1e-18) for v in c["total_momentum_kg_m_s"]])
    ax2.axhline(1e-6, color="r", lw=0.8, ls="--", label="1e-6 limit")
    finish_axes(ax2, "|p_shot + p_barrel| / p_shot,exit", xlabel="t [ms]")
    save_figure(fig, d, "free_recoil.png", dpi=130)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
