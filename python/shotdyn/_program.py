"""What the package does through the shotdyn program: info and sweeps (the same parallel
runner, child processes and all, as `shotdyn sweep`)."""

import json
import os
import subprocess
import tempfile

from ._config import SHOTDYN_PROGRAM
from ._result import read_table


def program():
    """The path of the shotdyn program this package uses (the build's or the installed one)."""
    if not os.access(SHOTDYN_PROGRAM, os.X_OK):
        raise FileNotFoundError(f"the shotdyn program is not at {SHOTDYN_PROGRAM} (build the `shotdyn` target)")
    return SHOTDYN_PROGRAM


def _run_program(args, what):
    p = subprocess.run([program(), *args], capture_output=True, text=True)
    if p.returncode == 2:  # bad input: the program's message names the file, key and line
        from ._shotdyn import InputError
        message = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else f"shotdyn {what}: bad input"
        raise InputError(message.removeprefix("shotdyn: error: "))
    return p


def info(case=None, modes=6):
    """The model as built (what `shotdyn info --json` prints), as a dict.

    case: a shotdyn.Case, a path, or None for the built-in default.
    """
    from ._case import Case
    if case is None or isinstance(case, (str, os.PathLike)):
        args = ["info"] + ([os.fspath(case)] if case is not None else [])
        p = _run_program(args + ["--json", "--modes", str(modes)], "info")
    elif isinstance(case, Case):
        if case.path is not None:  # the file itself, so its relative table paths resolve
            args = ["info", case.path]
            for o in case.overrides:
                args += ["--set", o]
            p = _run_program(args + ["--json", "--modes", str(modes)], "info")
        else:  # a string or the default: the text as run, from a scratch file
            with tempfile.TemporaryDirectory(prefix="shotdyn-info-") as d:
                path = os.path.join(d, "case.toml")
                with open(path, "w") as f:
                    f.write(case.text)
                p = _run_program(["info", path, "--json", "--modes", str(modes)], "info")
    else:
        raise TypeError(f"case: expected a shotdyn.Case, a path or None, got {type(case).__name__}")
    if p.returncode != 0:
        raise RuntimeError(f"shotdyn info failed (exit {p.returncode}): {p.stderr.strip()}")
    result = json.loads(p.stdout)
    if isinstance(case, Case):
        result["source"] = case.source  # not the scratch file's name
    return result


def sweep(path, jobs=2, out=None, as_dataframe=None, quiet=True):
    """Runs a sweep file (`shotdyn sweep PATH -j JOBS -o OUT`) and returns sweep.csv as a
    DataFrame (or dict of numpy arrays). A rerun into the same `out` skips runs already
    complete; out=None is the program's default, out/<sweep file name>. Raises shotdyn.InputError for a bad sweep file; a sweep with failed runs still
    returns its table (see the status and error columns)."""
    if not isinstance(jobs, int) or isinstance(jobs, bool) or jobs < 1:
        raise TypeError(f"jobs: expected a positive int, got {jobs!r}")
    if out is None:  # the program's default, out/<sweep file name>
        out = os.path.join("out", os.path.splitext(os.path.basename(os.fspath(path)))[0])
    p = _run_program(["sweep", os.fspath(path), "-j", str(jobs), "-o", os.fspath(out)], "sweep")
    csv_path = os.path.join(os.fspath(out), "sweep.csv")
    table = read_table(csv_path, as_dataframe) if os.path.exists(csv_path) else None
    if table is None:
        raise RuntimeError(f"shotdyn sweep failed (exit {p.returncode}): {p.stderr.strip()}")
    if not quiet:
        print(p.stdout, end="")
    return table
