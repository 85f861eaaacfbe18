#!/usr/bin/env python3
"""Plots of the V2 rigid-versus-flexible validation (paper Figs 4-7) and the E-factor study.

Usage: plot_rigid_flexible.py DIR   (DIR holds the CSVs written by check_rigid_flexible)
Writes rigid_flexible_fig4-7.png (pitch, yaw, vertical and horizontal bounce velocity of the
rigid shot, the flexible shot with E x 100 and with the real E) and rigid_flexible_factors.png
(departure of each history from the rigid shot against the modulus factor) into DIR.
"""
import glob
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import plt, read_csv as read  # noqa: E402

PANELS = [("pitch_rad", 1e3, "pitch [mrad]", "Fig. 4: shot pitch angle"),
          ("yaw_rad", 1e3, "yaw [mrad]", "Fig. 5: shot yaw angle"),
          ("bounce_velocity_y_m_s", 1.0, "vertical bounce velocity [m/s]", "Fig. 6: vertical bounce velocity"),
          ("bounce_velocity_z_m_s", 1.0, "horizontal bounce velocity [m/s]", "Fig. 7: horizontal bounce velocity")]


def main(d):
    runs = [("rigid", "rigid shot", "k-", 2.5), ("E_x100", "flexible, E x 100", "C1--", 1.5),
            ("E_x1", "flexible, real E", "C0-", 1.2)]
    data = {name: read(os.path.join(d, f"history_{name}.csv")) for name, *_ in runs}
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    for ax, (key, scale, ylabel, title) in zip(axes.flat, PANELS):
        for name, label, style, lw in runs:
            h = data[name]
            ax.plot([1e3 * t for t in h["t"]], [scale * v for v in h[key]], style, lw=lw, label=label)
        ax.set_xlabel("time [ms]")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(alpha=0.3)
    axes[0, 0].legend()
    fig.suptitle("V2: rigid shot, stiff flexible shot (E x 100) and flexible shot (paper Figs 4-7)")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "rigid_flexible_fig4-7.png"), dpi=110)

    f = read(os.path.join(d, "factors.csv"))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for key, label in (("pitch_departure", "pitch"), ("yaw_departure", "yaw"),
                       ("bounce_velocity_y_departure", "bounce velocity y"),
                       ("bounce_velocity_z_departure", "bounce velocity z")):
        ax.loglog(f["E_factor"], f[key], "o-", label=label)
    ax.axhline(0.02, color="k", lw=0.8, ls=":", label="2 % limit at E x 100")
    ax.set_xlabel("modulus factor on E, G and the interface stiffnesses")
    ax.set_ylabel("max |flexible - rigid| / peak")
    ax.set_title("V2: convergence of the flexible shot to the rigid shot")
    ax.legend()
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "rigid_flexible_factors.png"), dpi=110)
    print("wrote", ", ".join(sorted(os.path.basename(p) for p in glob.glob(os.path.join(d, "rigid_flexible_*.png")))))


if __name__ == "__main__":
    main(sys.argv[1])
