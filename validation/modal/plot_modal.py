#!/usr/bin/env python3
"""Plot of the V2 modal validation: pinned-pinned frequency error against mesh size.

Usage: plot_modal.py DIR   (DIR holds the CSVs written by check_modal)
Writes modal_convergence.png into DIR.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import plt, read_csv as read, save_figure, run_script  # noqa: E402


def main(d):
    c = read(os.path.join(d, "convergence.csv"))
    n = c["elements"]
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for m, mark in ((1, "o-"), (2, "s-"), (3, "^-")):
        ax.loglog(n, c[f"error_mode{m}"], mark, label=f"pinned-pinned mode {m}")
    # Reference slopes through the mode-3 error at the coarsest mesh.
    e0 = c["error_mode3"][0]
    for p, style in ((2, "k--"), (4, "k:")):
        ax.loglog(n, [e0 * (n[0] / x) ** p for x in n], style, lw=0.8, label=f"O(h^{p})")
    ax.set_xlabel("elements N")
    ax.set_ylabel("relative error against Timoshenko formula")
    ax.set_title("V2: pinned-pinned bending frequencies, lumped-mass convergence")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, d, "modal_convergence.png")


if __name__ == "__main__":
    run_script(main, __doc__)
