"""Work-precision plot from work_precision.csv: max relative end-state error against wall
time, one line per solver. Run under Debian's /usr/bin/python3 (python3-matplotlib).

    /usr/bin/python3 bench/plot_work_precision.py work_precision.csv work_precision.png [TITLE]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, png_path, title=""):
    with open(csv_path, newline="") as f:
        rows = [r for r in csv.DictReader(f)]
    reference_error = [float(r["max_error"]) for r in rows if r["solver"] == "reference-check"]
    fig, ax = plt.subplots(figsize=(7, 5))
    for solver in dict.fromkeys(r["solver"] for r in rows if r["solver"] != "reference-check"):
        pts = [(float(r["wall_time_s"]), float(r["max_error"]), r["parameter"]) for r in rows
               if r["solver"] == solver and r["status"] == "ok" and r["max_error"] not in ("nan", "")]
        if not pts:
            continue
        pts.sort()
        ax.loglog([p[0] for p in pts], [max(p[1], 1e-16) for p in pts], "o-", label=solver)
    if reference_error:
        ax.axhline(max(reference_error[0], 1e-16), color="grey", ls=":", label="reference uncertainty")
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel("max relative error of end-state quantities")
    ax.set_title("Work-precision" + (": " + title if title else ""))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)


if __name__ == "__main__":
    main(*sys.argv[1:4])
