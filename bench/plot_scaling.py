"""Log-log scaling plots from scaling.csv: wall time, steps, time per step per node and peak
memory against the number of elements, one line per solver. Runs that hit the wall-clock
budget are drawn hollow at the time they would take at the rate they ran (wall · t_end / t_reached).
Run under Debian's /usr/bin/python3 (python3-matplotlib).

    /usr/bin/python3 bench/plot_scaling.py scaling.csv scaling.png [TITLE]

TITLE names the case (default "Whirl rod").
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, png_path, title="Whirl rod"):
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    t_end = max(float(r["t_reached_s"]) for r in rows)
    panels = [("wall_time_s", "wall time [s]"), ("steps", "steps"),
              ("time_per_step_per_node_us", "time per step per node [µs]"), ("peak_rss_mb", "peak resident memory [MB]")]
    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    for ax, (key, label) in zip(axes.flat, panels):
        for solver in dict.fromkeys(r["solver"] for r in rows):
            mine = [r for r in rows if r["solver"] == solver]
            done = [(float(r["elements"]), float(r[key])) for r in mine if r["status"] == "ok"]
            cut = [r for r in mine if r["status"] == "wall-clock-limit" and float(r["t_reached_s"]) > 0]
            line, = ax.loglog([p[0] for p in done], [p[1] for p in done], "o-", label=solver)
            if cut and key in ("wall_time_s", "steps"):
                ax.loglog([float(r["elements"]) for r in cut],
                          [float(r[key]) * t_end / float(r["t_reached_s"]) for r in cut], "o", mfc="none",
                          color=line.get_color())
        ax.set_xlabel("elements")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axes.flat[0].legend()
    fig.suptitle("%s refined: t_end %g s" % (title, t_end))
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)


if __name__ == "__main__":
    main(*sys.argv[1:4])
