"""shotdyn.Case: reading, overrides, and every kind of bad input raising a clear exception."""

import glob
import os
import unittest

import shotdyn
from support import BAD_CASES, COARSE, DEFAULT_CASE_FILE, WHIRL_FREE, WHIRL_QUICK


class CaseReading(unittest.TestCase):
    def test_from_file_reads_the_case(self):
        case = shotdyn.Case.from_file(DEFAULT_CASE_FILE)
        self.assertEqual(case.path, DEFAULT_CASE_FILE)
        self.assertEqual(case.source, DEFAULT_CASE_FILE)
        self.assertIn("APFSDS", case.title)
        self.assertEqual(case.solver, "ida-klu")
        self.assertEqual(case.overrides, [])
        with open(DEFAULT_CASE_FILE) as f:
            self.assertEqual(case.text, f.read())  # no overrides: the file's text as run

    def test_default_case_is_the_compiled_in_round(self):
        with open(DEFAULT_CASE_FILE) as f:
            self.assertEqual(shotdyn.default_case().text, f.read())
        self.assertEqual(shotdyn.default_case().source, "<built-in default>")

    def test_from_string_with_name(self):
        with open(WHIRL_FREE) as f:
            case = shotdyn.Case.from_string(f.read(), name="whirl.toml")
        self.assertEqual(case.source, "whirl.toml")
        self.assertIsNone(case.path)
        self.assertEqual(case.t_end, 1.0)

    def test_overrides_are_applied_and_kept_in_the_text(self):
        case = shotdyn.Case.from_file(DEFAULT_CASE_FILE, set={"part.penetrator.material.E": 4e11,
                                                             "run.solver": "cvode-klu", **COARSE})
        self.assertEqual(case.solver, "cvode-klu")
        self.assertIn("part.penetrator.material.E=400000000000.0", case.overrides)
        # The text as run carries the new value: re-reading it gives the same case.
        again = shotdyn.Case.from_string(case.text)
        self.assertEqual(again.model().size, case.model().size)
        self.assertIn("400000000000.0", case.text)

    def test_overrides_change_the_model(self):
        # 8 + 4 elements: 9 + 5 nodes of 13 states each (r, v, q, omega), no multipliers.
        self.assertEqual(shotdyn.default_case(set=COARSE).model().size, 14 * 13)

    def test_with_overrides_adds_to_the_case_s_own(self):
        case = shotdyn.default_case(set=COARSE).with_overrides({"run.t_end": 5e-3})
        self.assertEqual(case.t_end, 5e-3)
        self.assertEqual(len(case.overrides), 3)

    def test_values_of_every_python_type(self):
        case = shotdyn.Case.from_file(WHIRL_FREE, set={**WHIRL_QUICK, "run.stop_at_shot_exit": False,
                                                       "solver.max_order": 3, "solver.rtol": 1e-7})
        self.assertAlmostEqual(case.t_end, 0.05)
        self.assertEqual(case.output_times[-1], 0.05)

    def test_solver_options_as_read_include_the_newton_linear_solver(self):
        case = shotdyn.default_case(set={"solver.linear_solver": "klu", "solver.max_order": 3})
        self.assertEqual(case.solver_options["linear_solver"], "klu")
        self.assertEqual(case.solver_options["max_order"], 3)
        self.assertEqual(shotdyn.default_case().solver_options["linear_solver"], "klu-reduced")

    def test_solver_options_as_read_include_the_newton_settings(self):
        case = shotdyn.default_case(set={"solver.newton_tolerance": 0.01, "solver.atol_multiplier": 1e-3,
                                         "solver.jacobian_max_turn": 0.05})
        self.assertEqual(case.solver_options["newton_tolerance"], 0.01)
        self.assertEqual(case.solver_options["atol_multiplier"], 1e-3)
        self.assertEqual(case.solver_options["jacobian_max_turn_rad"], 0.05)
        defaults = shotdyn.default_case().solver_options
        self.assertEqual((defaults["newton_tolerance"], defaults["atol_multiplier"], defaults["jacobian_max_turn_rad"]),
                         (0.33, 1e6, 0.0))


class BadInput(unittest.TestCase):
    def assertInputError(self, call, *fragments):
        with self.assertRaises(shotdyn.InputError) as raised:
            call()
        for fragment in fragments:
            self.assertIn(fragment, str(raised.exception))
        return raised.exception

    def test_unknown_key_names_it_with_a_suggestion(self):
        e = self.assertInputError(lambda: shotdyn.default_case(set={"part.penetrator.material.EE": 4e11}),
                                  "part[0].material.EE", "did you mean 'E'")
        self.assertTrue(e.key.endswith("material.EE"), e.key)
        self.assertIsInstance(e, ValueError)

    def test_wrong_value_type_for_the_key(self):
        self.assertInputError(lambda: shotdyn.default_case(set={"part.penetrator.material.E": "stiff"}),
                              "material.E", "expected a positive number")

    def test_out_of_range_value_names_the_override(self):
        self.assertInputError(lambda: shotdyn.default_case(set={"solver.rtol": -1.0}), "rtol")

    def test_python_values_that_are_not_toml_raise_type_error_naming_the_key(self):
        for value in ({"a": 1}, None, object()):
            with self.assertRaises(TypeError) as raised:
                shotdyn.default_case(set={"part.penetrator.material.E": value})
            self.assertIn("part.penetrator.material.E", str(raised.exception))
        with self.assertRaises(TypeError):
            shotdyn.default_case(set=["part.penetrator.material.E", 1.0])
        with self.assertRaises(TypeError):
            shotdyn.default_case(set={3: 1.0})

    def test_a_path_through_a_value_or_a_missing_array_entry(self):
        self.assertInputError(lambda: shotdyn.default_case(set={"part.nosuchpart.elements": 3}), "nosuchpart")
        self.assertInputError(lambda: shotdyn.default_case(set={"run.t_end.x": 3}), "run.t_end")

    def test_unknown_solver(self):
        self.assertInputError(lambda: shotdyn.default_case().run(solver="rk4"), "run.solver", "ida-klu")

    def test_a_solver_that_refuses_the_case(self):
        case = shotdyn.Case.from_file(WHIRL_FREE, set=WHIRL_QUICK)
        e = self.assertInputError(lambda: case.run(solver="cvode-klu"), "cvode-klu", "cannot take this case",
                                  "algebraic")
        self.assertEqual(e.key, "run.solver")
        self.assertEqual(e.file, WHIRL_FREE)

    def test_missing_file_and_bad_toml(self):
        self.assertInputError(lambda: shotdyn.Case.from_file("/nonexistent/case.toml"), "/nonexistent/case.toml")
        e = self.assertInputError(lambda: shotdyn.Case.from_string("[run\nt_end = 1", name="inline.toml"),
                                  "inline.toml")
        self.assertEqual(e.file, "inline.toml")
        with self.assertRaises(TypeError):
            shotdyn.Case.from_string(b"[run]")

    def test_the_bad_input_corpus(self):
        """Every case of tests/data/cases/bad raises InputError through the binding with the
        message the program prints: the file first, the `# expect:` text, the `# line:` line."""
        files = sorted(glob.glob(os.path.join(BAD_CASES, "*.toml")))
        self.assertGreater(len(files), 50)
        for path in files:
            with self.subTest(case=os.path.basename(path)):
                with open(path) as f:
                    first, second = f.readline().rstrip("\n"), f.readline().rstrip("\n")
                self.assertTrue(first.startswith("# expect: "), path)
                expect = first[len("# expect: "):]
                with self.assertRaises(shotdyn.InputError) as raised:
                    shotdyn.Case.from_file(path)
                e = raised.exception
                self.assertTrue(str(e).startswith(path), str(e))
                self.assertIn(expect, str(e))
                self.assertEqual(e.file, path)
                if second.startswith("# line: "):
                    line = int(second[len("# line: "):])
                    self.assertEqual(e.line, line, str(e))
                    self.assertIn(f"{path}:{line}: ", str(e))


if __name__ == "__main__":
    unittest.main()
