"""shotdyn: in-bore dynamics of spinning, flexible projectiles, from Python.

    import shotdyn
    case = shotdyn.Case.from_file("cases/apfsds_120mm.toml", set={"part.penetrator.material.E": 4e11})
    result = case.run(solver="ida-klu", rtol=1e-7)
    result.launch["pitch_rad"]          # numpy array, or a pandas column when pandas is installed
    result.summary["launch"]["at_exit"] # summary.json as a dict

    m = case.model()                    # the DAE for solver research
    y0, yp0 = m.initial_state(0.0)
    J = m.jacobian(0.0, y0, yp0, cj=1e4)  # scipy.sparse.csc_matrix on the fixed pattern

The API is documented in docs/python.md.
"""

from ._shotdyn import InputError
from ._case import Case, default_case
from ._model import Model
from ._result import Result, read_table
from ._program import info, sweep, program

__all__ = ["Case", "InputError", "Model", "Result", "default_case", "info", "program", "read_table",
           "solver_names", "sweep"]


def solver_names():
    """The solvers `Case.run(solver=...)` accepts."""
    from ._shotdyn import solver_names as _names
    return list(_names())
