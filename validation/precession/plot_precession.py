#!/usr/bin/env python3
"""Plots of the precession validation: the axis trace against the analytic cycloid, and the
paper's H/I rates beside the axis rates.

Usage: plot_precession.py DIR   (DIR holds history_flexible.csv, history_rigid.csv from check_precession)
Writes precession_axis.png and precession_rates.png into DIR.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import plt, read_csv as read, save_figure, run_script  # noqa: E402

# precession.toml: 0.1 m x 60 mm solid rod, p = 2000 rad/s, M = 0.4 N m about y_G.
L, D, P, M, RHO = 0.1, 0.06, 2000.0, 0.4, 7850.0
MASS = RHO * math.pi * D**2 / 4 * L
I_A = MASS * D**2 / 8
I_T = MASS * L**2 / 12 + MASS * D**2 / 16
C = M / (I_A * P)      # precession rate
W_N = I_A * P / I_T    # nutation rate


def main(d):
    runs = {name: read(os.path.join(d, f"history_{name}.csv")) for name in ("flexible", "rigid")}
    t = runs["rigid"]["t"]
    pitch_ref = [C * s - C / W_N * math.sin(W_N * s) for s in t]
    yaw_ref = [C / W_N * (1 - math.cos(W_N * s)) for s in t]

    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for name, h, style in (("flexible E x 100", runs["flexible"], "-"), ("rigid", runs["rigid"], "--")):
        axes[0].plot([1e3 * y for y in h["pitch_rad"]], [1e3 * z for z in h["yaw_rad"]], style, lw=0.9, label=name)
        axes[1].plot([1e3 * s for s in h["t"]], [1e3 * y for y in h["pitch_rad"]], style, lw=0.9, label=f"{name}: pitch")
    axes[0].plot([1e3 * y for y in pitch_ref], [1e3 * z for z in yaw_ref], "k:", lw=0.8, label="analytic cycloid")
    axes[0].set_xlabel("pitch [mrad]")
    axes[0].set_ylabel("yaw [mrad]")
    axes[0].set_title("axis trace: precession towards +y, nutation")
    axes[0].legend()
    axes[1].plot([1e3 * s for s in t], [1e3 * C * s for s in t], "k:", lw=0.8, label=f"c t, c = M/(I_a p) = {C:.4f} rad/s")
    axes[1].set_xlabel("t [ms]")
    axes[1].set_ylabel("pitch [mrad]")
    axes[1].set_title("pitch against time")
    axes[1].legend()
    save_figure(fig, d, "precession_axis.png")

    h = runs["flexible"]
    ts = [1e3 * s for s in h["t"]]
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    axes[0].plot(ts, h["pitch_axis_rate_rad_s"], lw=0.8, label="axis rate dθ/dt")
    axes[0].plot(ts, h["pitch_rate_rad_s"], lw=0.8, label="paper's H_z / I_zz")
    axes[0].axhline(C, color="k", ls=":", lw=0.8, label="c (mean axis rate)")
    axes[0].set_title("pitch rates (flexible E x 100)")
    axes[1].plot(ts, h["yaw_axis_rate_rad_s"], lw=0.8, label="axis rate dψ/dt")
    axes[1].plot(ts, h["yaw_rate_rad_s"], lw=0.8, label="paper's H_y / I_yy")
    axes[1].plot(ts, [M * s / I_T for s in h["t"]], "k:", lw=0.8, label="M t / I_t")
    axes[1].set_title("yaw rates (flexible E x 100)")
    for a in axes:
        a.set_xlabel("t [ms]")
        a.set_ylabel("rate [rad/s]")
        a.legend()
    save_figure(fig, d, "precession_rates.png")


if __name__ == "__main__":
    run_script(main, __doc__)
