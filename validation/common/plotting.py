"""Shared helpers for the validation plot scripts (run under Debian's /usr/bin/python3,
which has python3-matplotlib): a non-interactive pyplot and a CSV reader."""
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported)


def read_csv(path):
    """Columns of a CSV with a header row, as {name: [float, ...]}."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}
