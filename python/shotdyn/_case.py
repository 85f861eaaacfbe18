"""Cases: read from a file or a TOML string, with overrides checked by the case reader."""

import math
import numbers
import os
import shutil
import tempfile
from collections.abc import Mapping

from . import _shotdyn
from ._model import Model
from ._result import Result

# Case.run keywords that are not [solver] keys, and the case key each sets.
_RUN_KEYS = {"solver": "run.solver", "t_end": "run.t_end", "wall_clock_limit": "run.wall_clock_limit",
             "after_exit": "run.after_exit", "stop_at_shot_exit": "run.stop_at_shot_exit",
             "shot_model": "run.shot_model"}


def _toml_value(key, value):
    """The TOML text of one override value; TypeError naming the key for anything else."""
    if isinstance(value, bool) or type(value).__name__ == "bool_":
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(value, (list, tuple)) or type(value).__name__ == "ndarray":
        return "[" + ", ".join(_toml_value(key, v) for v in list(value)) + "]"
    raise TypeError(f"set[{key!r}]: expected a number, string, bool or a list of them, "
                    f"got {type(value).__name__} {value!r}")


def _overrides(set_):
    """[(key, TOML value text)] from a mapping of case keys to Python values."""
    if set_ is None:
        return []
    if not isinstance(set_, Mapping):
        raise TypeError(f"set: expected a dict of case keys to values, got {type(set_).__name__}")
    pairs = []
    for key, value in set_.items():
        if not isinstance(key, str) or not key:
            raise TypeError(f"set: keys must be non-empty strings (dotted case keys), got {key!r}")
        pairs.append((key, _toml_value(key, value)))
    return pairs


class Case:
    """A validated case. Build one with Case.from_file, Case.from_string or default_case().

    Every override (`set={...}`, the options of run()) goes through the case reader, so a
    wrong key or value raises shotdyn.InputError with the message `shotdyn run --set` prints.
    """

    def __init__(self, data):
        self._data = data

    @classmethod
    def from_file(cls, path, set=None):  # noqa: A002 (the keyword the docs use)
        """Reads the case file at `path`, with overrides {dotted key: value}."""
        return cls(_shotdyn.load_file(os.fspath(path), _overrides(set)))

    @classmethod
    def from_string(cls, toml, set=None, name="<string>"):  # noqa: A002
        """Reads a case from TOML text; `name` stands for the file in messages. Relative
        table paths (bore.profile, pressure.table) resolve against the current directory."""
        if not isinstance(toml, str):
            raise TypeError(f"toml: expected the case's TOML text as str, got {type(toml).__name__}")
        return cls(_shotdyn.load_string(toml, name, _overrides(set)))

    # What the case is.
    path = property(lambda self: self._data.path, doc="The case file, or None.")
    source = property(lambda self: self._data.source, doc="The name used in messages (the path, or the string's name).")
    title = property(lambda self: self._data.title)
    text = property(lambda self: self._data.text, doc="The TOML as run, overrides applied (written as case.toml).")
    overrides = property(lambda self: list(self._data.overrides), doc="The overrides applied, as 'key=value'.")
    solver = property(lambda self: self._data.solver, doc="run.solver")
    t_end = property(lambda self: self._data.t_end, doc="run.t_end [s]")
    output_times = property(lambda self: self._data.output_times, doc="The times a run records [s].")
    solver_options = property(lambda self: self._data.solver_options, doc="The [solver] options as read.")

    def __repr__(self):
        extra = f", overrides={self.overrides}" if self.overrides else ""
        return f"shotdyn.Case({self.source!r}{extra})"

    def with_overrides(self, set=None):  # noqa: A002
        """This case re-read with more overrides (after its own)."""
        return Case(self._data.with_overrides(_overrides(set)))

    def model(self):
        """The assembled DAE of the case (shotdyn.Model)."""
        return Model(self._data.model())

    def run(self, solver=None, out=None, set=None, **options):  # noqa: A002
        """Integrates the case and returns a shotdyn.Result.

        solver: a name of shotdyn.solver_names() (default: the case's run.solver).
        out: output folder to keep (as `shotdyn run -o`); None = a temporary one, removed
             once the tables are read.
        set: more overrides {dotted key: value}.
        options: [solver] keys (rtol, atol_position, max_order, max_steps, initial_step,
             max_step, fixed_step, rho_infinity, ...) and t_end, wall_clock_limit, after_exit,
             stop_at_shot_exit, shot_model (the [run] keys); each is validated as in a file.

        The GIL is released while the run goes on. Ctrl-C (SIGINT) stops it at the next
        step; the outputs so far are kept and the result says complete = False,
        status = "interrupted".
        """
        extra = dict(set or {})
        if solver is not None:
            extra["run.solver"] = solver
        for name, value in options.items():
            extra[_RUN_KEYS.get(name, "solver." + name)] = value
        case = self.with_overrides(extra) if extra else self
        if out is not None:
            out = os.path.abspath(os.fspath(out))
            case._data.run(out)
            return Result.from_folder(out, keep=True)
        scratch = tempfile.mkdtemp(prefix="shotdyn-run-")
        try:
            folder = os.path.join(scratch, "run")
            case._data.run(folder)
            return Result.from_folder(folder, keep=False)
        finally:
            shutil.rmtree(scratch, ignore_errors=True)


def default_case(set=None):  # noqa: A002
    """The built-in default round (cases/apfsds_120mm.toml as compiled in), as `shotdyn run` runs it."""
    return Case(_shotdyn.load_string(_shotdyn.default_case_text(), "<built-in default>", _overrides(set)))
