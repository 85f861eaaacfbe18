#!/usr/bin/env python3
"""Plot of the moving-force validation: mid-span deflection while a constant force crosses a
simply supported beam, model against the series solution, one panel per speed ratio.

Usage: plot_moving_force.py DIR   (DIR holds moving_force.csv and moving_force_alpha_*.csv)
Writes moving_force.png into DIR.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import plt, read_csv as read, save_figure, run_script  # noqa: E402


def main(d):
    s = read(os.path.join(d, "moving_force.csv"))
    alphas = s["alpha"]
    fig, axes = plt.subplots(len(alphas), 1, figsize=(6.5, 2.6 * len(alphas)), squeeze=False)
    for ax, a, rel in zip(axes[:, 0], alphas, s["rms_error_rel"]):
        c = read(os.path.join(d, "moving_force_alpha_%.2f.csv" % a))
        t_end = c["t_s"][-1]
        ax.plot([t / t_end for t in c["t_s"]], [1e3 * w for w in c["series_m"]], "k-", lw=1, label="series (Fryba)")
        ax.plot([t / t_end for t in c["t_s"]], [1e3 * w for w in c["model_m"]], "--", lw=1.2,
                label="model, %d elements (RMS error %.2f %%)" % (s["elements"][0], 100 * rel))
        ax.set_title("v / v_cr = %.2f" % a)
        ax.set_ylabel("mid-span w [mm]")
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("t v / L (force position along the span)")
    save_figure(fig, d, "moving_force.png")


if __name__ == "__main__":
    run_script(main, __doc__)
