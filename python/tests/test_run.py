"""Case.run against the shotdyn program, the GIL released during a run, Ctrl-C, info, sweeps."""

import json
import os
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import numpy as np

import shotdyn
from support import COARSE, DEFAULT_CASE_FILE, WHIRL_FREE, WHIRL_QUICK


def column(table, name):
    return np.asarray(table[name])


def without_timing(summary):
    s = dict(summary)
    s.pop("timing")
    s["inputs"] = dict(s["inputs"], source=None)
    return s


class RunMatchesTheProgram(unittest.TestCase):
    def test_the_coarse_default_round_as_shotdyn_run_writes_it(self):
        case = shotdyn.default_case(set=COARSE)
        with tempfile.TemporaryDirectory() as d:
            args = [shotdyn.program(), "run", "-o", os.path.join(d, "cli"), "--quiet"]
            for o in case.overrides:
                args += ["--set", o]
            subprocess.run(args, check=True, capture_output=True)
            result = case.run(out=os.path.join(d, "py"))
            with open(os.path.join(d, "cli", "summary.json")) as f:
                cli = json.load(f)
            # Same outputs, byte for byte, apart from the timing (wall clock).
            for name in ("history.csv", "launch.csv", "case.toml"):
                with open(os.path.join(d, "cli", name)) as a, open(os.path.join(d, "py", name)) as b:
                    self.assertEqual(a.read(), b.read(), name)
        self.assertEqual(without_timing(result.summary), without_timing(cli))
        self.assertTrue(result.complete)
        self.assertEqual(result.status, "complete")
        self.assertTrue(result.summary["launch"]["shot_exited"])
        # The tables: time increasing up to the exit; the launch table's last row is after it.
        t = column(result.history, "t_s" if "t_s" in result.history else "t")
        self.assertTrue(np.all(np.diff(t) > 0))
        self.assertAlmostEqual(t[-1], result.t_reached, delta=1e-12)
        self.assertGreater(column(result.launch, list(result.launch.keys())[0]).size, 10)
        self.assertGreaterEqual(t[-1], result.at_exit["t_s"])

    def test_tables_without_pandas_are_numpy_columns(self):
        with tempfile.TemporaryDirectory() as d:
            shotdyn.Case.from_file(WHIRL_FREE, set=WHIRL_QUICK).run(out=d)
            result = shotdyn.Result.from_folder(d, as_dataframe=False)
        self.assertIsInstance(result.history, dict)
        first = next(iter(result.history.values()))
        self.assertIsInstance(first, np.ndarray)
        self.assertEqual(len(result.snapshots), 2)
        self.assertEqual(len(result.snapshots[0]["t"]), 11)  # every node of 10 elements
        self.assertAlmostEqual(result.snapshots[1]["t"][0], 0.05)
        self.assertIsNone(shotdyn.Case.from_file(WHIRL_FREE, set=WHIRL_QUICK).run().folder)

    def test_run_options_are_case_keys_validated_by_the_reader(self):
        case = shotdyn.Case.from_file(WHIRL_FREE, set=WHIRL_QUICK)
        tight = case.run(rtol=1e-8, max_order=3, t_end=0.02, set={"output.snapshot_times": [0.01]})
        self.assertEqual(tight.summary["inputs"]["solver_options"]["rtol"], 1e-8)
        self.assertEqual(tight.summary["inputs"]["solver_options"]["max_order"], 3)
        self.assertAlmostEqual(tight.t_reached, 0.02)
        with self.assertRaises(shotdyn.InputError) as raised:
            case.run(rtoll=1e-8)
        self.assertIn("solver.rtoll", str(raised.exception))
        with self.assertRaises(shotdyn.InputError):
            case.run(max_order=9)


class GilAndInterrupt(unittest.TestCase):
    def test_other_threads_run_while_a_case_runs(self):
        case = shotdyn.default_case()  # about a second of solver time
        out = {}
        worker = threading.Thread(target=lambda: out.setdefault("result", case.run()))
        gaps, last = [], time.perf_counter()
        worker.start()
        while worker.is_alive():
            now = time.perf_counter()
            gaps.append(now - last)
            last = now
            time.sleep(0.001)
        worker.join()
        solver_wall = out["result"].summary["timing"]["solver_wall_time_s"]
        self.assertGreater(solver_wall, 0.2, "the run is too short to tell")
        # With the GIL held through the solve, this thread would stall for the whole of it.
        # Released, it waits at most for the run's own Python parts (reading the tables)
        # and the 50 ms signal polls: well under half the solve on a loaded 2-core machine.
        self.assertLess(max(gaps), 0.5 * solver_wall, f"longest stall {max(gaps):.3f} s of {solver_wall:.3f} s")

    def test_ctrl_c_stops_the_run_and_keeps_the_outputs(self):
        # 50 elements; 1 s simulated ran in 0.8 s by 2026-12-21, as fast as the timer below, so
        # 20 s simulated (about 16 s of run) keeps the stop in the middle of the run.
        case = shotdyn.Case.from_file(WHIRL_FREE).with_overrides({"run.t_end": 20.0})
        timer = threading.Timer(0.8, lambda: os.kill(os.getpid(), signal.SIGINT))
        with tempfile.TemporaryDirectory() as d:
            start = time.perf_counter()
            timer.start()
            result = case.run(out=os.path.join(d, "run"))
            wall = time.perf_counter() - start
            self.assertTrue(os.path.exists(os.path.join(d, "run", "summary.json")))
        timer.join()
        self.assertFalse(result.complete)
        self.assertEqual(result.status, "interrupted")
        self.assertEqual(result.solver_summary["status"], "interrupted")
        self.assertLess(result.t_reached, case.t_end)
        self.assertGreater(result.t_reached, 0.0)
        t = column(result.history, next(iter(result.history.keys())))
        self.assertAlmostEqual(t[-1], result.t_reached, delta=2e-3)  # outputs every 1 ms up to the stop
        self.assertLess(wall, 30.0)


class InfoAndSweep(unittest.TestCase):
    def test_info_of_cases_and_paths(self):
        coarse = shotdyn.default_case(set=COARSE)
        info = shotdyn.info(coarse)
        self.assertEqual(info["dae"]["size"] if "dae" in info else info["dae_size"], coarse.model().size)
        from_file = shotdyn.info(shotdyn.Case.from_file(DEFAULT_CASE_FILE, set=COARSE))
        # The file (passed to the program with --set) and the compiled-in text (from a scratch
        # file) describe the same model.
        def comparable(i):  # without the source's name and the modal analysis' wall time
            return dict(i, source=None, free_free=dict(i["free_free"], wall_time_s=None))
        self.assertEqual(comparable(from_file), comparable(info))
        self.assertEqual(from_file["source"], DEFAULT_CASE_FILE)
        self.assertEqual(info["source"], "<built-in default>")
        # Mass scales with density (an independent expectation): rho x 2 doubles the rod's mass.
        heavy = shotdyn.info(shotdyn.default_case(set={**COARSE, "part.penetrator.material.rho": 2 * 17600.0}))
        def rod_mass(i):
            return next(p["mass_kg"] for p in i["parts"] if p["name"] == "penetrator")
        self.assertAlmostEqual(rod_mass(heavy) / rod_mass(info), 2.0, places=12)
        with self.assertRaises(shotdyn.InputError):
            shotdyn.info("/nonexistent.toml")

    def test_sweep_returns_sweep_csv(self):
        with tempfile.TemporaryDirectory() as d:
            base = os.path.join(d, "whirl.toml")
            with open(base, "w") as f:
                f.write(shotdyn.Case.from_file(WHIRL_FREE, set=WHIRL_QUICK).text)
            sweep_file = os.path.join(d, "e.toml")
            with open(sweep_file, "w") as f:
                f.write('base = "whirl.toml"\n[[vary]]\nkey = "part.rod.material.E"\nfactors = [0.5, 2.0]\n')
            table = shotdyn.sweep(sweep_file, jobs=2, out=os.path.join(d, "out"))
            self.assertEqual(len(table), 2)
            self.assertTrue(os.path.isdir(os.path.join(d, "out", "run_0001")))
            with self.assertRaises(shotdyn.InputError):
                shotdyn.sweep(os.path.join(d, "missing.toml"), out=os.path.join(d, "out2"))
        self.assertEqual(list(table["status"]), ["ok", "ok"])
        e_column = next(c for c in table.keys() if "material.E" in c)
        self.assertEqual(list(table[e_column]), [0.5 * 210e9, 2.0 * 210e9])


if __name__ == "__main__":
    unittest.main()
