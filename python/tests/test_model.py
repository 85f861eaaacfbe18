"""shotdyn.Model: the residual, the sparse Jacobian and the ODE form, each checked against
an independent answer (finite differences of the residual, F = 0 at the ODE form's y')."""

import unittest

import numpy as np
import scipy.sparse

import shotdyn
from support import COARSE, WHIRL_FREE, WHIRL_QUICK


def central_difference_jacobian(f, x, h):
    """dF/dx column by column, (F(x + h e_j) - F(x - h e_j)) / 2h (an O(h^2) error)."""
    columns = []
    for j in range(x.size):
        e = np.zeros_like(x)
        e[j] = h[j]
        columns.append((f(x + e) - f(x - e)) / (2 * h[j]))
    return np.column_stack(columns)


class FiringModel(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.model = shotdyn.default_case(set=COARSE).model()
        cls.y0, cls.yp0 = cls.model.initial_state(0.0)
        # A typical size of each kind of component: 1 cm, 1 m/s, 1 mrad (quaternion), 1 rad/s.
        typical = {"position": 1e-2, "velocity": 1.0, "orientation": 1e-3, "angular_velocity": 1.0}
        cls.typical = np.array([typical[k] for k in cls.model.kinds])
        # A state away from the symmetric start (every node displaced, turned and moving a little).
        rng = np.random.default_rng(7)
        cls.y = cls.y0 + 1e-3 * cls.typical * rng.standard_normal(cls.y0.size)
        cls.yp = cls.yp0 + 1e-3 * rng.standard_normal(cls.y0.size)
        # Difference steps of 1e-4 typical sizes: the round-off eps |F| / h of the force rows
        # (|F| ~ 1e5 N) dominates below that (measured: 1e-6 relative error at 1e-4, 1e-4 at 1e-6).
        cls.h = 1e-4 * cls.typical

    def test_sizes_and_kinds(self):
        m = self.model
        self.assertEqual(m.size, 13 * m.node_count)
        self.assertEqual(len(m.kinds), m.size)
        self.assertEqual(m.kinds[:13], ["position"] * 3 + ["velocity"] * 3 + ["orientation"] * 4 +
                         ["angular_velocity"] * 3)
        self.assertTrue(m.differential.all())  # no pins or drives: no multipliers
        self.assertTrue(m.has_ode_form, m.ode_refusal)
        self.assertIn("node", m.component_name(0))

    def test_initial_state_is_consistent(self):
        r = self.model.residual(0.0, self.y0, self.yp0)
        # Each equation has its own scale (forces ~1e6 N, kinematics ~1 m/s): relative to
        # the size of the residual when y' is off by 1 in every component.
        scale = np.abs(self.model.residual(0.0, self.y0, self.yp0 + 1.0) - r)
        self.assertLess(np.max(np.abs(r) / np.maximum(scale, 1e-300)), 1e-10)

    def test_jacobian_matches_central_differences(self):
        m, t, cj = self.model, 1e-4, 2.5e4
        J = m.jacobian(t, self.y, self.yp, cj)
        self.assertIsInstance(J, scipy.sparse.csc_matrix)
        self.assertEqual(J.shape, (m.size, m.size))
        self.assertEqual(J.nnz, m.nonzeros)  # explicit zeros of the fixed pattern kept
        dF_dy = central_difference_jacobian(lambda y: m.residual(t, y, self.yp), self.y, self.h)
        dF_dyp = central_difference_jacobian(lambda yp: m.residual(t, self.y, yp), self.yp, np.full(m.size, 1e-3))
        expected = dF_dy + cj * dF_dyp
        dense = J.toarray()
        # Relative to each column's largest entry; 1e-5 is ten times the differences' own
        # error (truncation h^2 and round-off) measured at these steps.
        col_scale = np.maximum(np.abs(expected).max(axis=0), 1e-12)
        self.assertLess(np.max(np.abs(dense - expected) / col_scale), 1e-5)
        # Nothing outside the pattern: the differences vanish there too.
        outside = np.ones_like(dense, dtype=bool)
        outside[J.nonzero()] = False
        self.assertLess(np.max(np.abs(expected[outside]) / np.broadcast_to(col_scale, dense.shape)[outside]), 1e-7)

    def test_ode_form_solves_the_residual(self):
        m, t = self.model, 2e-4
        ydot = m.ode_rhs(t, self.y)
        d = m.rate_diagonal()
        # y' = -F(t, y, 0)/D with F linear in y' (D y' + g): F(t, y, y') = 0 there.
        r = m.residual(t, self.y, ydot)
        scale = np.abs(m.residual(t, self.y, np.zeros_like(ydot))) + np.abs(d * ydot)
        self.assertLess(np.max(np.abs(r) / np.maximum(scale, 1e-300)), 1e-12)

    def test_ode_jacobian_matches_central_differences(self):
        m, t = self.model, 2e-4
        Jf = m.ode_jacobian(t, self.y)
        self.assertIsInstance(Jf, scipy.sparse.csc_matrix)
        expected = central_difference_jacobian(lambda y: m.ode_rhs(t, y), self.y, self.h)
        col_scale = np.maximum(np.abs(expected).max(axis=0), 1e-12)
        self.assertLess(np.max(np.abs(Jf.toarray() - expected) / col_scale), 1e-5)

    def test_wrong_sizes_raise_value_error(self):
        with self.assertRaises(ValueError) as raised:
            self.model.residual(0.0, self.y0[:-1], self.yp0)
        self.assertIn(f"length {self.model.size}", str(raised.exception))
        with self.assertRaises(ValueError):
            self.model.jacobian(0.0, self.y0, np.zeros((2, 2)), 1.0)
        with self.assertRaises(IndexError):
            self.model.component_name(self.model.size)


class ConstrainedModel(unittest.TestCase):
    def test_multipliers_are_algebraic_and_there_is_no_ode_form(self):
        m = shotdyn.Case.from_file(WHIRL_FREE, set=WHIRL_QUICK).model()
        algebraic = ~m.differential
        self.assertGreater(algebraic.sum(), 0)
        self.assertEqual(algebraic.sum(), m.kinds.count("multiplier"))
        self.assertFalse(m.has_ode_form)
        self.assertIn("algebraic", m.ode_refusal)
        y0, yp0 = m.initial_state()
        with self.assertRaises(ValueError) as raised:
            m.ode_rhs(0.0, y0)
        self.assertIn("no ODE form", str(raised.exception))
        # The DAE itself is still there: dF/dy' is zero in the multipliers' columns.
        J0 = m.jacobian(0.0, y0, yp0, 0.0).toarray()
        J1 = m.jacobian(0.0, y0, yp0, 1.0).toarray()
        self.assertTrue(np.all((J1 - J0)[:, algebraic] == 0.0))


if __name__ == "__main__":
    unittest.main()
