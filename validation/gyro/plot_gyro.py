#!/usr/bin/env python3
"""Plots of the V4 gyro validation: axis tip trace and precession angle against time.

Usage: plot_gyro.py DIR   (DIR holds history.csv written by check_gyro)
Writes gyro_coning.png into DIR.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import plt, read_csv as read, save_figure, run_script  # noqa: E402


def main(d):
    h = read(os.path.join(d, "history.csv"))
    m_l, dia = 0.1, 0.06  # gyro.toml geometry
    i_xx = dia**2 / 8
    i_t = m_l**2 / 12 + dia**2 / 16
    rate = i_xx / i_t * 200.0  # (I_xx / I_t) Omega, per unit mass
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    axes[0].plot([1e3 * z for z in h["tip_z_m"]], [1e3 * y for y in h["tip_y_m"]], lw=0.8)
    axes[0].set_xlabel("tip z - cg z [mm]")
    axes[0].set_ylabel("tip y - cg y [mm]")
    axes[0].set_aspect("equal", adjustable="datalim")
    axes[0].set_title("front-node trace (transverse), rod coning")
    a0 = h["angle_rad"][0]
    axes[1].plot(h["t"], h["angle_rad"], label="model: precession angle about H")
    axes[1].plot(h["t"], [a0 + rate * t for t in h["t"]], "k--", lw=0.8,
                 label=f"analytic slope (I_xx/I_t) Omega = {rate:.2f} rad/s")
    axes[1].set_xlabel("t [s]")
    axes[1].set_ylabel("unwrapped angle [rad]")
    axes[1].legend()
    axes[1].set_title("V4: coning angle against time")
    save_figure(fig, d, "gyro_coning.png")


if __name__ == "__main__":
    run_script(main, __doc__)
