"""Shared helpers for the validation plot scripts (run under Debian's /usr/bin/python3,
which has python3-matplotlib): a non-interactive pyplot, a CSV reader and the axes' common
finish."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported)


def read_csv(path):
    """Columns of a CSV with a header row, as {name: [float, ...]}."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def finish_axes(ax, ylabel, title=None, xlabel=None, **legend):
    """Labels `ax` (and titles it), with the scripts' light grid and a legend (fontsize 8
    unless `legend` says otherwise)."""
    if xlabel is not None:
        ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title is not None:
        ax.set_title(title)
    ax.grid(True, lw=0.3)
    legend.setdefault("fontsize", 8)
    ax.legend(**legend)


def save_figure(fig, d, name, dpi=120):
    """Lays out `fig`, writes it as DIR/name and says so; returns the path."""
    fig.tight_layout()
    out = os.path.join(d, name)
    fig.savefig(out, dpi=dpi)
    print("wrote", out)
    return out


def run_script(main, doc):
    """The scripts' entry: `main(DIR)` with the one argument, else the usage (`doc`) and exit 1."""
    if len(sys.argv) != 2:
        sys.exit(doc)
    main(sys.argv[1])
