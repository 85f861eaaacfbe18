"""Shared by the Python tests: paths and a quick version of the default round."""

import os

SOURCE_DIR = os.environ.get("SHOTDYN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CASES = os.path.join(SOURCE_DIR, "cases")
BAD_CASES = os.path.join(SOURCE_DIR, "tests", "data", "cases", "bad")
DEFAULT_CASE_FILE = os.path.join(CASES, "apfsds_120mm.toml")
WHIRL_FREE = os.path.join(CASES, "whirl_rod_free.toml")

# The default round on a coarse mesh (8 + 4 elements): the same physics in a fraction of a second.
COARSE = {"part.penetrator.elements": 8, "part.sabot.elements": 4}
# The free whirl rod, 10 elements, 0.05 s: a quick run with constraint pins (multipliers).
WHIRL_QUICK = {"part.rod.elements": 10, "run.t_end": 0.05, "output.nodes": [0, 5, 10],
               "output.snapshot_times": [0.025, 0.05]}
