"""A run's outputs read back: tables as pandas DataFrames (or dicts of numpy arrays)."""

import csv
import glob
import json
import os

import numpy as np

try:
    import pandas as _pandas
except ImportError:  # pandas is optional
    _pandas = None


def read_table(path, as_dataframe=None):
    """A CSV written by shotdyn (history.csv, launch.csv, a snapshot, sweep.csv).

    A pandas DataFrame when pandas is installed (as_dataframe=None or True), else a dict
    {column: numpy array}; non-numeric columns (sweep.csv's status, error) stay strings.
    """
    if as_dataframe is None:
        as_dataframe = _pandas is not None
    if as_dataframe:
        if _pandas is None:
            raise ImportError("as_dataframe=True needs pandas (Debian: python3-pandas)")
        return _pandas.read_csv(path)
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    table = {}
    for i, name in enumerate(header):
        column = [row[i] if i < len(row) else "" for row in body]
        try:
            table[name] = np.array([float(v) if v != "" else np.nan for v in column])
        except ValueError:
            table[name] = np.array(column, dtype=object)
    return table


class Result:
    """The outputs of one run (the files `shotdyn run` writes), in memory.

    summary   summary.json as a dict
    history   history.csv (DataFrame or dict of numpy arrays)
    launch    launch.csv
    snapshots list of snapshot tables (every node at a requested time, column "t")
    case_text the case as run (case.toml)
    complete, status, reason, t_reached: summary.json's fields
    folder    the output folder when kept (run(out=...)), else None
    """

    def __init__(self, summary, history, launch, snapshots, case_text, folder):
        self.summary = summary
        self.history = history
        self.launch = launch
        self.snapshots = snapshots
        self.case_text = case_text
        self.folder = folder

    complete = property(lambda self: bool(self.summary["complete"]))
    status = property(lambda self: self.summary["status"])
    reason = property(lambda self: self.summary["reason"])
    t_reached = property(lambda self: self.summary["t_reached_s"])
    solver_summary = property(lambda self: self.summary["solver_summary"])

    @property
    def at_exit(self):
        """The launch parameters at shot exit (summary["launch"]["at_exit"]), or None."""
        return self.summary.get("launch", {}).get("at_exit")

    def __repr__(self):
        s = self.solver_summary
        return (f"shotdyn.Result(status={self.status!r}, t_reached={self.t_reached:.6g} s, "
                f"solver={s['solver']!r}, steps={s['steps']})")

    @classmethod
    def from_folder(cls, folder, keep=True, as_dataframe=None):
        """Reads a run's output folder (written by `shotdyn run` or Case.run)."""
        with open(os.path.join(folder, "summary.json")) as f:
            summary = json.load(f)
        with open(os.path.join(folder, "case.toml")) as f:
            case_text = f.read()
        snapshots = [read_table(p, as_dataframe)
                     for p in sorted(glob.glob(os.path.join(folder, "snapshots", "snapshot_*.csv")))]
        return cls(summary, read_table(os.path.join(folder, "history.csv"), as_dataframe),
                   read_table(os.path.join(folder, "launch.csv"), as_dataframe), snapshots, case_text,
                   folder if keep else None)
