"""examples/python/solve_ivp_example.py on the coarse default round: scipy's Radau and BDF,
given the model's ODE form and sparse Jacobian, reach the launch values of a tight ida-klu
reference."""

import os
import sys
import unittest

from support import SOURCE_DIR

sys.path.insert(0, os.path.join(SOURCE_DIR, "examples", "python"))
import solve_ivp_example  # noqa: E402


class SolveIvpExample(unittest.TestCase):
    def test_radau_and_bdf_reach_the_reference_launch_values(self):
        rows, reference = solve_ivp_example.compare(quiet=True)
        self.assertEqual([r["method"] for r in rows], ["ida-klu", "scipy Radau", "scipy BDF"])
        self.assertEqual(reference["status"], "complete")
        for r in rows:
            with self.subTest(method=r["method"]):
                self.assertEqual(r["status"], "complete")
                self.assertGreater(r["steps"], 100)
                d = r["deviation"]
                # Exit time and velocity integrate the whole 5.5 ms of axial motion; at rtol 1e-5
                # each method lands within 1e-5 of the reference (measured: ≤ 2e-6).
                self.assertLess(d["t_s"], 1e-5)
                self.assertLess(d["axial_velocity_m_s"], 1e-5)
                # The angles and rates are small transverse quantities (mrad, rad/s), differences
                # of nearly equal node positions, so their relative error is larger: measured
                # ≤ 1.2e-2 for ida-klu (BDF order ≤ 2), ≤ 5e-4 for Radau and BDF (orders to 5).
                # 5e-2 and 5e-3 leave a margin of 4-10; a wrong Jacobian entry, sign or lost
                # term of the ODE form moves them by order one.
                bound = 5e-2 if r["method"] == "ida-klu" else 5e-3
                for key in ("pitch_rad", "yaw_rad", "pitch_rate_rad_s", "yaw_rate_rad_s", "bend_m"):
                    self.assertLess(d[key], bound, key)


if __name__ == "__main__":
    unittest.main()
