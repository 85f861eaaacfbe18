#!/usr/bin/env python3
"""Plot of the V3 column validation: first bending frequency against end load.

Usage: plot_column.py DIR   (DIR holds column.csv written by check_column)
Writes column_frequency.png into DIR.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import plt, read_csv as read, save_figure, run_script  # noqa: E402


def main(d):
    c = read(os.path.join(d, "column.csv"))
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    xs = [i / 200 for i in range(201)]
    ax.plot(xs, [math.sqrt(1 - x) for x in xs], "k-", lw=1, label="analytic sqrt(1 - P/Pcr)")
    ax.plot(c["load_ratio"], c["frequency_ratio"], "o", label="model, 50 elements (linearised)")
    ax.set_xlabel("P / Pcr")
    ax.set_ylabel("f1(P) / f1(0)")
    ax.set_title("V3: pinned-pinned column, first bending frequency under end load")
    ax.grid(True, lw=0.3)
    ax.legend()
    save_figure(fig, d, "column_frequency.png")


if __name__ == "__main__":
    run_script(main, __doc__)
