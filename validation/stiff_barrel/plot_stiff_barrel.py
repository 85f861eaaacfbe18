#!/usr/bin/env python3
"""Plots of the stiff-barrel limit: coupled-vs-rigid differences against the barrel's stiffness
factor (two bearings) and against the bearings' stiffness (17 bearings, E x 1000), at each
scored level of both configurations, and the rates' histories of the finest level's runs.

Usage: plot_stiff_barrel.py DIR   (DIR holds compare.csv, levels.csv, launch_rigid.csv,
launch_coupled.csv and launch_coupled_supports.csv written by check_stiff_barrel)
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


CONFIG = {0: "2 bearings", 1: "17 bearings"}


def main(d):
    c = read(os.path.join(d, "compare.csv"))
    lv = read(os.path.join(d, "levels.csv"))
    # Level labels from levels.csv (rows in pairs: rigid, coupled).
    label = {}
    for i, lev in enumerate(lv["level"]):
        if lv["coupled"][i] == 1:
            label[int(lev)] = "%s E×%.0e, %d+%d, rtol %.0e" % (
                CONFIG[int(lv["config"][i])], lv["stiffness_factor"][i], lv["elements_penetrator"][i],
                lv["elements_sabot"][i], lv["rtol"][i])
    n = len(c["level"])
    ratio = [abs(c["difference"][k]) / c["limit"][k] for k in range(n)]
    fig, axes = plt.subplots(1, 4, figsize=(21, 5.2))

    def sweep_panel(ax, config, xof, xlabel, title, marked):
        # The reported levels of one configuration; `marked(k)` rows drawn as x beside the lines.
        rows = [k for k in range(n) if c["scored"][k] == 0 and int(c["config"][k]) == config]
        for p, name in enumerate(SHORT):
            pts = sorted((xof(k), ratio[k]) for k in rows if int(c["parameter_index"][k]) == p and not marked(k))
            if pts:
                line, = ax.loglog([x for x, _ in pts], [max(y, 1e-8) for _, y in pts], "o-", ms=3, label=name)
                g = [(xof(k), ratio[k]) for k in rows if int(c["parameter_index"][k]) == p and marked(k)]
                if g:
                    ax.loglog([x for x, _ in g], [max(y, 1e-8) for _, y in g], "x", ms=7, color=line.get_color())
        ax.axhline(1.0, color="r", lw=0.8, ls="--", label="limit (1 %)")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("|coupled − rigid| / limit")
        ax.set_title(title, fontsize=9)
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=7)

    rigid_n = {int(lv["level"][i]): lv["elements_penetrator"][i] for i in range(len(lv["level"])) if lv["coupled"][i] == 0}
    mesh_n = min(rigid_n.values()) if rigid_n else 0
    sweep_panel(axes[0], 0, lambda k: c["e_factor"][k], "barrel E (and bearing, recoil stiffness) factor",
                "2 bearings: stiffness sweep at N (x: with gravity)", lambda k: c["gravity"][k] == 1)
    sweep_panel(axes[1], 1, lambda k: 5e14 * c["bearing_factor"][k], "bearing stiffness [N/m] (17 bearings, E × 1000)",
                "17 bearings: bearing sweep at N (x: 2N, rtol 1e-9)",
                lambda k: rigid_n.get(int(c["level"][k]), mesh_n) != mesh_n)
    ax = axes[2]
    scored = sorted({int(c["level"][k]) for k in range(n) if c["scored"][k] == 1})
    width = 0.8 / max(1, len(scored))
    for j, lev in enumerate(scored):
        ys = [0.0] * len(SHORT)
        config = 0
        for k in range(n):
            if int(c["level"][k]) == lev:
                ys[int(c["parameter_index"][k])] = max(ratio[k], 1e-8)
                config = int(c["config"][k])
        ax.bar([p + (j - (len(scored) - 1) / 2) * width for p in range(len(SHORT))], ys, width,
               hatch="//" if config == 1 else None, label=label.get(lev, str(lev)))
    ax.set_yscale("log")
    ax.axhline(1.0, color="r", lw=0.8, ls="--")
    ax.set_xticks(range(len(SHORT)))
    ax.set_xticklabels(SHORT, rotation=40, fontsize=8)
    ax.set_ylabel("|coupled − rigid| / limit")
    ax.set_title("Scored levels (hatched: 17 bearings, E × 1000)", fontsize=9)
    ax.grid(True, axis="y", which="both", lw=0.3)
    ax.legend(fontsize=6)
    ax = axes[3]
    runs = [("launch_rigid.csv", "rigid bore", "-", 1.4), ("launch_coupled.csv", "2 bearings, E × 1e6", "--", 1.0),
            ("launch_coupled_supports.csv", "17 bearings, E × 1000", ":", 1.2)]
    for f, name, style, lw in runs:
        path = os.path.join(d, f)
        if not os.path.exists(path):
            continue
        a = read(path)
        for q, colour in (("pitch_rate_rad_s", "C0"), ("yaw_rate_rad_s", "C3")):
            ax.plot([1e3 * t for t in a["t"]], a[q], style, color=colour, lw=lw, label=q.replace("_rad_s", "") + ", " + name)
    ax.set_xlabel("t [ms]")
    ax.set_ylabel("rate (H/I) [rad/s]")
    ax.set_title("Histories at the finest level", fontsize=9)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7)
    fig.suptitle("Stiff-barrel limit: tank gun, barrel vs rigid bore")
    save_figure(fig, d, "stiff_barrel.png")


if __name__ == "__main__":
    run_script(main, __doc__)
