"""Work-precision plot of bench/fired_round_precision.py's CSV: user CPU time against the largest
relative error of the launch pitch and yaw rates and bounce velocities y, z, log-log, one line
per solver, with the 1 % line and, per solver, the cheapest measured run at or below it.
Run under Debian's /usr/bin/python3 (python3-matplotlib).

    /usr/bin/python3 bench/plot_fired_round_precision.py fired_round_precision.csv out.png [TITLE]

Prints, per solver, that cheapest run (measured, not interpolated) and the ratios of the
user times at 1 % against ida-klu's.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TARGET = 0.01  # issue 17: "1 % accuracy in every launch rate and bounce velocity"
SETTING = {"genalpha": "h [s]"}  # what each point is annotated with; rtol for the others


def at_target(points):
    """The cheapest measured (user, error, parameter) at or below TARGET, or None."""
    ok = [p for p in points if p[1] <= TARGET]
    return min(ok) if ok else None


def main(csv_path, png_path, title=""):
    with open(csv_path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["label"] != "reference" and r.get("user_s")]
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    ax.axhline(TARGET, color="black", lw=1, ls="--", label="1 % (issue 17)")
    best = {}
    for solver in dict.fromkeys(r["solver"] for r in rows):
        pts = [(float(r["user_s"]), float(r["max_err"]), r["parameter"]) for r in rows if r["solver"] == solver]
        pts.sort(key=lambda p: float(p[2]), reverse=solver != "genalpha")  # loosest setting first
        line, = ax.loglog([p[0] for p in pts], [max(p[1], 1e-16) for p in pts], "o-",
                          label=f"{solver} (points: {SETTING.get(solver, 'rtol')})")
        for u, e, par in pts:
            ax.annotate(f"{float(par):g}", (u, e), textcoords="offset points", xytext=(4, 3), fontsize=7,
                        color=line.get_color())
        best[solver] = at_target(pts)
        if best[solver]:
            ax.axvline(best[solver][0], color=line.get_color(), lw=1, ls=":")
    ax.set_xlabel("user CPU time [s] (median of the alternated repeats)")
    ax.set_ylabel("max relative error: pitch, yaw rate, bounce vel. y, z")
    ax.set_title("Work-precision, fired round" + (": " + title if title else ""), fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)
    for solver, b in best.items():
        print(f"{solver:14s} cheapest at <= 1 %: " + (f"setting {float(b[2]):g}, {b[0]:.2f} s user, max error "
                                                       f"{100 * b[1]:.2f} %" if b else "none measured"))
    ida = best.get("ida-klu")
    for solver, b in best.items():
        if ida and b and solver != "ida-klu":
            print(f"at 1 %: {solver} / ida-klu user time = {b[0] / ida[0]:.2f}")


if __name__ == "__main__":
    main(*sys.argv[1:4])
