#!/usr/bin/env python3
"""Plots of the spinning V2 rigid-versus-flexible validation (paper Figs 4-7) and its E-factor study.

Usage: plot_rigid_flexible_spin.py DIR   (DIR holds the CSVs written by check_rigid_flexible_spin)
Writes into DIR:
  rigid_flexible_spin_fig4-7.png  pitch, yaw, pitch and yaw rates, vertical and horizontal
                                  bounce velocity of the rigid shot, the flexible shot with
                                  E x 100 and with the real E, and E x 100 with its nodal
                                  gyroscopic term sign-flipped (the sensitivity variant);
  rigid_flexible_spin_factors.png departure of each history from the rigid shot against the
                                  modulus factor.
"""
import glob
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import plt, read_csv as read  # noqa: E402

PANELS = [("pitch_rad", 1e3, "pitch [mrad]", "Fig. 4: shot pitch angle"),
          ("yaw_rad", 1e3, "yaw [mrad]", "Fig. 5: shot yaw angle"),
          ("pitch_rate_rad_s", 1.0, "pitch rate H_z/I_zz [rad/s]", "pitch rate"),
          ("yaw_rate_rad_s", 1.0, "yaw rate H_y/I_yy [rad/s]", "yaw rate"),
          ("bounce_velocity_y_m_s", 1.0, "vertical bounce velocity [m/s]", "Fig. 6: vertical bounce velocity"),
          ("bounce_velocity_z_m_s", 1.0, "horizontal bounce velocity [m/s]", "Fig. 7: horizontal bounce velocity")]
RUNS = [("rigid", "rigid shot", "k-", 2.5), ("E_x100", "flexible, E x 100", "C1--", 1.5),
        ("E_x1", "flexible, real E", "C0-", 1.0),
        ("E_x100_gyro_flipped", "E x 100, gyroscopic term flipped (test only)", "C3:", 1.2)]


def main(d):
    data = {name: read(os.path.join(d, f"history_{name}.csv")) for name, *_ in RUNS
            if os.path.exists(os.path.join(d, f"history_{name}.csv"))}
    fig, axes = plt.subplots(3, 2, figsize=(11, 10))
    for ax, (key, scale, ylabel, title) in zip(axes.flat, PANELS):
        for name, label, style, lw in RUNS:
            if name in data:
                h = data[name]
                ax.plot([1e3 * t for t in h["t"]], [scale * v for v in h[key]], style, lw=lw, label=label)
        ax.set_xlabel("time [ms]")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("V2 with spin (30 mm rifled, ~1200 rev/s at exit): rigid vs flexible shot (paper Figs 4-7)")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "rigid_flexible_spin_fig4-7.png"), dpi=110)

    f = read(os.path.join(d, "factors.csv"))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for key, *_ in PANELS:
        ax.loglog(f["E_factor"], f[key], "o-", label=key)
    ax.axhline(0.02, color="k", lw=0.8, ls=":", label="2 % limit at E x 100")
    ax.set_xlabel("modulus factor on E, G (and interface stiffnesses)")
    ax.set_ylabel("max |flexible - rigid| / peak")
    ax.set_title("V2 with spin: convergence of the flexible shot to the rigid shot")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "rigid_flexible_spin_factors.png"), dpi=110)
    print("wrote", ", ".join(sorted(os.path.basename(p) for p in glob.glob(os.path.join(d, "rigid_flexible_spin_*.png")))))


if __name__ == "__main__":
    main(sys.argv[1])
