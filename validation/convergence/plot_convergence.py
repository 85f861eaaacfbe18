#!/usr/bin/env python3
"""Plot of the convergence validation: each launch parameter of the default round at shot exit
against the relative element size h (1 = the shipped 320 + 96 elements), the rtol/100 run at the
shipped mesh, and the Richardson value with its GCI band where the convergence is monotone.

Usage: plot_convergence.py DIR   (DIR holds levels.csv and analysis.csv from check_convergence)
Writes convergence.png into DIR, drawn by the same function as `shotdyn plot` on a converge folder.
"""
import csv
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
sys.path.insert(0, os.path.join(HERE, "..", "common"))
from plotting import read_csv  # noqa: E402
from plot_run import convergence_figure  # noqa: E402


def main(d):
    levels = read_csv(os.path.join(d, "levels.csv"))
    mesh = [i for i, t in enumerate(levels["tolerance"]) if t == 0]
    tol = [i for i, t in enumerate(levels["tolerance"]) if t == 1][0]
    with open(os.path.join(d, "analysis.csv"), newline="") as f:
        analysis = list(csv.DictReader(f))
    params = [{"name": a["parameter"], "values": [levels[a["parameter"]][i] for i in mesh],
               "tolerance": levels[a["parameter"]][tol], "tolerance_h": levels["h"][tol], "kind": a["kind"], "richardson": float(a["richardson"]),
               "gci": float(a["gci_fine"]), "scale": float(a["scale"])} for a in analysis]
    written = []
    convergence_figure([levels["h"][i] for i in mesh], params,
                       "Default round: launch parameters at exit against mesh size (h = 1: the shipped 320 + 96 elements)",
                       d, "convergence.png", written)
    print("\n".join(written))


if __name__ == "__main__":
    main(sys.argv[1])
