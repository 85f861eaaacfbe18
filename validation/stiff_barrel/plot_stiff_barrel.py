#!/usr/bin/env python3
"""Plots of the stiff-barrel limit: coupled-vs-rigid differences against the barrel's stiffness
factor and at each scored level, and the rates' histories of the finest level's two runs.

Usage: plot_stiff_barrel.py DIR   (DIR holds compare.csv, levels.csv, launch_rigid.csv and
launch_coupled.csv written by check_stiff_barrel)
Writes stiff_barrel.png into DIR.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import plt, read_csv as read, save_figure, run_script  # noqa: E402

# The order of kScored in check_stiff_barrel.cpp.
PARAMETERS = ["t_s", "axial_velocity_m_s", "pitch_rate_rad_s", "yaw_rate_rad_s", "bounce_velocity_y_m_s",
              "bounce_velocity_z_m_s", "pitch_rad", "yaw_rad"]
SHORT = ["t exit", "v exit", "pitch rate", "yaw rate", "bounce v y", "bounce v z", "pitch", "yaw"]


def main(d):
    c = read(os.path.join(d, "compare.csv"))
    lv = read(os.path.join(d, "levels.csv"))
    # Level labels from levels.csv (rows in pairs: rigid, coupled).
    label = {}
    for i, lev in enumerate(lv["level"]):
        if lv["coupled"][i] == 1:
            label[int(lev)] = "%d+%d, rtol %.0e" % (lv["elements_penetrator"][i], lv["elements_sabot"][i], lv["rtol"][i])
    n = len(c["level"])
    ratio = [abs(c["difference"][k]) / c["limit"][k] for k in range(n)]
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    ax = axes[0]
    # The stiffness sweep: the levels not scored (one mesh and tolerance).
    sweep = [k for k in range(n) if c["scored"][k] == 0]
    first = int(c["level"][sweep[0]]) if sweep else 0
    for p, name in enumerate(SHORT):
        pts = sorted((c["stiffness_factor"][k], ratio[k]) for k in sweep
                     if int(c["parameter_index"][k]) == p and c["gravity"][k] == 0)
        if pts:
            line, = ax.loglog([x for x, _ in pts], [max(y, 1e-8) for _, y in pts], "o-", ms=3, label=name)
            g = [(c["stiffness_factor"][k], ratio[k]) for k in sweep if int(c["parameter_index"][k]) == p and c["gravity"][k] == 1]
            if g:
                ax.loglog([x for x, _ in g], [max(y, 1e-8) for _, y in g], "x", ms=7, color=line.get_color())
    ax.axhline(1.0, color="r", lw=0.8, ls="--", label="limit (1 %)")
    ax.set_xlabel("barrel E (and bearing, recoil stiffness) factor")
    ax.set_ylabel("|coupled − rigid| / limit")
    ax.set_title("Stiffness sweep at %s (x: with gravity)" % label.get(first, ""), fontsize=9)
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7)
    ax = axes[1]
    scored = sorted({int(c["level"][k]) for k in range(n) if c["scored"][k] == 1})
    width = 0.8 / max(1, len(scored))
    for j, lev in enumerate(scored):
        ys = [0.0] * len(SHORT)
        for k in range(n):
            if int(c["level"][k]) == lev:
                ys[int(c["parameter_index"][k])] = max(ratio[k], 1e-8)
        ax.bar([p + (j - (len(scored) - 1) / 2) * width for p in range(len(SHORT))], ys, width, label=label.get(lev, str(lev)))
    ax.set_yscale("log")
    ax.axhline(1.0, color="r", lw=0.8, ls="--")
    ax.set_xticks(range(len(SHORT)))
    ax.set_xticklabels(SHORT, rotation=40, fontsize=8)
    ax.set_ylabel("|coupled − rigid| / limit")
    ax.set_title("Scored levels (barrel E × 1e6)", fontsize=9)
    ax.grid(True, axis="y", which="both", lw=0.3)
    ax.legend(fontsize=7)
    ax = axes[2]
    rig, cou = os.path.join(d, "launch_rigid.csv"), os.path.join(d, "launch_coupled.csv")
    if os.path.exists(rig) and os.path.exists(cou):
        a, b = read(rig), read(cou)
        for q, style in (("pitch_rate_rad_s", "-"), ("yaw_rate_rad_s", "-")):
            ax.plot([1e3 * t for t in a["t"]], a[q], style, lw=1.2, label=q.replace("_rad_s", "") + " rigid bore")
            ax.plot([1e3 * t for t in b["t"]], b[q], "--", lw=1.0, label=q.replace("_rad_s", "") + " stiff barrel")
        ax.set_xlabel("t [ms]")
        ax.set_ylabel("rate (H/I) [rad/s]")
        ax.set_title("Histories at the finest level", fontsize=9)
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Stiff-barrel limit: tank gun, barrel vs rigid bore")
    save_figure(fig, d, "stiff_barrel.png")


if __name__ == "__main__":
    run_script(main, __doc__)
