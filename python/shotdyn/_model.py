"""The model of a case for solver research: residual, Jacobian, ODE form."""

import numpy as np


class Model:
    """The DAE F(t, y, y') = 0 of a case, as ida-klu integrates it.

    size, differential (bool per component; False for algebraic multipliers), kinds
    ("position", "velocity", "orientation", "angular_velocity", "multiplier"),
    initial_state(t0) -> (y0, yp0), residual(t, y, yp), jacobian(t, y, yp, cj) ->
    scipy.sparse.csc_matrix dF/dy + cj dF/dy' on the fixed pattern; where ode_refusal is
    empty, ode_rhs(t, y) = -F(t, y, 0)/D and ode_jacobian(t, y) = -D^-1 dF/dy.
    """

    def __init__(self, compiled):
        self._m = compiled
        self._indptr = compiled.jacobian_indptr
        self._indices = compiled.jacobian_indices

    size = property(lambda self: self._m.size)
    nonzeros = property(lambda self: self._m.nonzeros, doc="Non-zeros of the Jacobian pattern.")
    node_count = property(lambda self: self._m.node_count)
    kinds = property(lambda self: self._m.kinds)
    differential = property(lambda self: self._m.differential, doc="True for differential components.")
    ode_refusal = property(lambda self: self._m.ode_refusal,
                           doc="Why the model has no ODE form ('' when ode_rhs / ode_jacobian work).")
    has_ode_form = property(lambda self: not self._m.ode_refusal)

    def __repr__(self):
        return f"shotdyn.Model(size={self.size}, nonzeros={self.nonzeros}, nodes={self.node_count})"

    def component_name(self, i):
        return self._m.component_name(i)

    def initial_state(self, t0=0.0):
        """(y0, yp0): the consistent initial state at t0 (as every solver starts from)."""
        return self._m.initial_state(t0)

    def residual(self, t, y, yp):
        return self._m.residual(t, y, yp)

    def rate_diagonal(self):
        """D = dF/dy' when it is a constant diagonal (numpy array), else None."""
        return self._m.rate_diagonal()

    def _csc(self, values):
        import scipy.sparse
        return scipy.sparse.csc_matrix((values, self._indices, self._indptr), shape=(self.size, self.size))

    def jacobian(self, t, y, yp, cj):
        """dF/dy + cj dF/dy' as a scipy.sparse.csc_matrix on the fixed pattern (explicit zeros kept)."""
        return self._csc(self._m.jacobian_values(t, y, yp, cj))

    def jacobian_values(self, t, y, yp, cj):
        """The Jacobian's values in the order of jacobian_pattern() (no scipy needed)."""
        return self._m.jacobian_values(t, y, yp, cj)

    def jacobian_pattern(self):
        """(indptr, indices) of the CSC pattern, int64."""
        return np.array(self._indptr), np.array(self._indices)

    def ode_rhs(self, t, y):
        """y' = f(t, y) = -F(t, y, 0) / D; ValueError when the model has no ODE form."""
        return self._m.ode_rhs(t, y)

    def ode_jacobian(self, t, y):
        """df/dy = -D^-1 dF/dy as a scipy.sparse.csc_matrix on the model's pattern."""
        return self._csc(self._m.ode_jacobian_values(t, y))

    def launch(self, times, ys, yps=None):
        """The launch parameters of a trajectory, as a run reports them (summary["launch"]).

        times: the output times; ys: the states, scipy's layout (size, len(times)), e.g.
        solve_ivp's sol.t, sol.y; yps: their derivatives (default: ode_rhs where the model
        has an ODE form). The same Recorder as a run finds the shot exit between two outputs
        and interpolates there, so these compare one to one with Case.run's.
        """
        import json
        return json.loads(self._m.launch(list(map(float, times)), np.asarray(ys, dtype=float),
                                         None if yps is None else np.asarray(yps, dtype=float)))
