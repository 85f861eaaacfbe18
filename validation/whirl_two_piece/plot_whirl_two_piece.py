#!/usr/bin/env python3
"""Plot of the V1b two-piece whirl validation: mid-span amplitude against spin speed for the
one-piece rod and its two-piece equivalent (tube + core joined by a very stiff interface).

Usage: plot_whirl_two_piece.py DIR   (DIR holds sweep.csv written by check_whirl_two_piece)
Writes whirl_two_piece_amplitude.png into DIR.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import plt, read_csv as read, save_figure, run_script  # noqa: E402

LABELS = {0: ("one-piece rod, 10 elements", "o-"),
          1: ("two-piece: tube + core, 10 + 10 elements", "s--"),
          2: ("two-piece, non-matching meshes: 10 + 15 elements", "^:")}


def main(d):
    f1 = math.pi / 2 * (0.01 / 4) * math.sqrt(210e9 / 7850)
    s = read(os.path.join(d, "sweep.csv"))
    fig, (ax, ax_rel) = plt.subplots(2, 1, figsize=(7, 7), sharex=True, gridspec_kw={"height_ratios": [3, 1.3]})
    one = {}
    for m, (label, style) in LABELS.items():
        pts = sorted((f, a) for mm, f, a in zip(s["model"], s["speed_hz"], s["max_amplitude_m"]) if int(mm) == m)
        if not pts:
            continue
        if m == 0:
            one = dict(pts)
        ax.plot([p[0] for p in pts], [1e3 * p[1] for p in pts], style, label=label, mfc="none")
        if m > 0:
            ax_rel.plot([p[0] for p in pts], [100 * (p[1] / one[p[0]] - 1) for p in pts], style, label=label, mfc="none")
    ax.axvline(f1, color="k", lw=0.8, label=f"analytic f1 = {f1:.2f} Hz")
    ax.set_ylabel("max mid-span amplitude in 1 s [mm]")
    ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.set_title("V1b: two-piece whirl against the one-piece rod")
    ax_rel.axhline(0, color="k", lw=0.5)
    ax_rel.set_ylabel("two-piece / one-piece − 1 [%]")
    ax_rel.set_xlabel("spin speed [Hz]")
    save_figure(fig, d, "whirl_two_piece_amplitude.png")


if __name__ == "__main__":
    run_script(main, __doc__)
