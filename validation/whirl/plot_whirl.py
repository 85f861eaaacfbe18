#!/usr/bin/env python3
"""Plots of the V1 whirl validation (paper Figs 1-3 and the amplitude-speed curve).

Usage: plot_whirl.py DIR   (DIR holds the CSVs written by check_whirl)
Writes whirl_amplitude.png, whirl_orbits.png and whirl_free_spin.png into DIR.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import plt, read_csv as read, run_script  # noqa: E402


def main(d):
    f1 = math.pi / 2 * (0.01 / 4) * math.sqrt(210e9 / 7850)
    sweep = read(os.path.join(d, "sweep_driven.csv"))
    free = read(os.path.join(d, "sweep_free.csv"))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for n, style in ((10, "o-"), (50, "s--")):
        pts = sorted((s, a) for e, s, a in zip(sweep["elements"], sweep["speed_hz"], sweep["max_amplitude_m"]) if e == n)
        ax.plot([p[0] for p in pts], [1e3 * p[1] for p in pts], style, label=f"constant spin, {n} elements")
    ax.plot(free["speed_hz"], [1e3 * a for a in free["max_amplitude_m"]], "^:", label="free spin, 10 elements")
    ax.axvline(f1, color="k", lw=0.8, label=f"analytic f1 = {f1:.2f} Hz")
    ax.set_xlabel("spin speed [Hz]")
    ax.set_ylabel("max mid-span amplitude in 1 s [mm]")
    ax.set_yscale("log")
    ax.legend()
    ax.set_title("V1: whirl amplitude against spin speed")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "whirl_amplitude.png"), dpi=120)

    fig, axes = plt.subplots(1, 3, figsize=(13, 4.5))
    for ax, hz in zip(axes, (10, 20, 40)):
        for n in (10, 50):
            p = os.path.join(d, f"orbit_{n:02d}el_{hz:02d}hz.csv")
            if not os.path.exists(p):
                continue
            o = read(p)
            # Paper's convention: the zero of the plot is the node's starting point.
            ax.plot([1e3 * (z - o["z_m"][0]) for z in o["z_m"]], [1e3 * (y - o["y_m"][0]) for y in o["y_m"]],
                    lw=0.6, label=f"{n} elements")
        ax.set_title(f"mid-span orbit, spin {hz} Hz, 0-1 s")
        ax.set_xlabel("z [mm]")
        ax.set_ylabel("y [mm]")
        ax.set_aspect("equal", adjustable="datalim")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "whirl_orbits.png"), dpi=120)

    h = read(os.path.join(d, "free_history_20hz.csv"))
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    axes[0].plot(h["t"], [s / (2 * math.pi) for s in h["spin_rate_rad_s"]])
    axes[0].set_ylabel("spin [Hz]")
    axes[1].plot(h["t"], [1e3 * math.hypot(y, z) for y, z in zip(h["y_m"], h["z_m"])])
    axes[1].set_ylabel("mid-span offset [mm]")
    e0, h0 = h["energy_j"][0], h["angular_momentum_x"][0]
    axes[2].plot(h["t"], [(e - e0) / e0 for e in h["energy_j"]], label="energy")
    axes[2].plot(h["t"], [(x - h0) / h0 for x in h["angular_momentum_x"]], label="H_x")
    axes[2].set_ylabel("relative drift")
    axes[2].legend()
    axes[2].set_xlabel("t [s]")
    axes[0].set_title("V1 free spin from 20 Hz: spin and whirl exchange energy")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "whirl_free_spin.png"), dpi=120)
    print("wrote", ", ".join(os.path.join(d, f) for f in ("whirl_amplitude.png", "whirl_orbits.png", "whirl_free_spin.png")))


if __name__ == "__main__":
    run_script(main, __doc__)
