#!/usr/bin/python3
"""Paper-style figures (PNG) from shotdyn outputs.

Usage:
    tools/plot_run.py RUN_DIR [-o OUT_DIR]     # a run folder: history.csv, launch.csv, snapshots/
    tools/plot_run.py SWEEP_DIR [-o OUT_DIR]   # a sweep folder: sweep.csv
    tools/plot_run.py CONVERGE_DIR [-o OUT_DIR]  # a `shotdyn converge` folder: converge.csv, summary.json
(or `shotdyn plot DIR`). Figures go to OUT_DIR (default DIR/plots/).

Run figures: pitch_yaw.png, bounce.png, bounce_velocity.png, angular_rates.png,
band_forces.png, spin.png (launch quantities against time; from launch.csv, so only for
a firing), orbit.png (the mid-span node's transverse path, from history.csv),
deformed_shape.png (transverse deflection along the shot at each snapshot time, each part
drawn where it is along the shot, the rigid line of each part removed, magnified by the
axis scale); with a [barrel] also muzzle.png (the muzzle's y, z displacement and pitch, yaw
against time, shot exit marked), recoil.png (recoil stroke and velocity), support_forces.png
(the cradle bearings' forces, the recoil force and the breech-pressure force) and
barrel_shapes.png (the barrel's y, z displacement from its stress-free shape against station
at each snapshot time, from snapshots/barrel_*.csv, and its change from the first snapshot);
with sensitivities (`shotdyn sensitivity`, a [sensitivity] table) also
tornado.png (elasticities at shot exit per launch quantity and parameter) and
sensitivity_history.png (p dq/dp of the pitch and yaw rates against time). Sweep figures: sensitivity_<key>.png, each summary result against that swept
key (ok runs only).
Convergence figure: convergence.png, each launch parameter at exit against the relative
element size h, with the rtol/100 run at the finest mesh and, where the convergence is
monotone, the Richardson-extrapolated value at h = 0 and its GCI band.
Needs numpy and matplotlib (Debian: python3-numpy, python3-matplotlib).
"""
import argparse
import csv
import json
import math
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:  # the C++ front end checks first; this is for direct use
    sys.exit(f"plot_run.py: needs numpy and matplotlib (apt-get install python3-matplotlib): {e}")

STYLE = {"font.family": "serif", "font.size": 9, "axes.grid": True, "grid.alpha": 0.3,
         "figure.dpi": 150, "savefig.bbox": "tight", "lines.linewidth": 1.0}


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {}
    for i, name in enumerate(header):
        vals = []
        for r in body:
            try:
                vals.append(float(r[i]) if i < len(r) and r[i] != "" else math.nan)
            except ValueError:
                vals.append(math.nan)
        cols[name] = np.array(vals)
    return header, cols, body


def save(fig, out, name, written):
    path = os.path.join(out, name)
    fig.savefig(path)
    plt.close(fig)
    written.append(path)


def pair_plot(t_ms, series, ylabel, title, out, name, written):
    fig, ax = plt.subplots(figsize=(5, 3))
    for label, y in series:
        ax.plot(t_ms, y, label=label)
    ax.set_xlabel("time [ms]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if len(series) > 1:
        ax.legend()
    save(fig, out, name, written)


def plot_run(run, out):
    written = []
    launch_path = os.path.join(run, "launch.csv")
    if os.path.exists(launch_path):
        header, c, _ = read_csv(launch_path)
        t = 1e3 * c["t"]
        pair_plot(t, [("pitch", 1e3 * c["pitch_rad"]), ("yaw", 1e3 * c["yaw_rad"])], "angle [mrad]",
                  "Pitch and yaw", out, "pitch_yaw.png", written)
        pair_plot(t, [("y", 1e3 * c["bounce_y_m"]), ("z", 1e3 * c["bounce_z_m"])], "bounce [mm]",
                  "Bounce (CG offset from the bore axis)", out, "bounce.png", written)
        pair_plot(t, [("y", c["bounce_velocity_y_m_s"]), ("z", c["bounce_velocity_z_m_s"])], "velocity [m/s]",
                  "Bounce velocity", out, "bounce_velocity.png", written)
        rates = [("pitch rate (H/I)", c["pitch_rate_rad_s"]), ("yaw rate (H/I)", c["yaw_rate_rad_s"])]
        if "pitch_axis_rate_rad_s" in c:  # the fitted axis line's rates (differ from H/I with spin)
            rates += [("pitch axis rate", c["pitch_axis_rate_rad_s"]), ("yaw axis rate", c["yaw_axis_rate_rad_s"])]
        pair_plot(t, rates, "rate [rad/s]", "Pitch and yaw rates", out, "angular_rates.png", written)
        bands = [h for h in header if h.startswith("band.") and h.endswith(".normal_force_N")]
        if bands:
            pair_plot(t, [(h[5:-len(".normal_force_N")], 1e-3 * c[h]) for h in bands], "normal force [kN]",
                      "Band forces", out, "band_forces.png", written)
        pair_plot(t, [("spin", c["spin_rate_rad_s"] / (2 * math.pi))], "spin rate [rev/s]", "Spin", out, "spin.png",
                  written)
        if "muzzle_y_m" in c:
            plot_barrel_histories(run, header, c, out, written)
    history_path = os.path.join(run, "history.csv")
    if os.path.exists(history_path):
        header, c, _ = read_csv(history_path)
        if not os.path.exists(launch_path):
            pair_plot(1e3 * c["t"], [("spin", c["spin_rate_rad_s"] / (2 * math.pi))], "spin rate [rev/s]",
                      "Spin (reference node)", out, "spin.png", written)
        ys = [h for h in header if h.endswith(".y_m") and ".node[" in h]
        if ys:
            # The middle history node of the first part: mid-span by the default history nodes.
            part = ys[0].split(".node[")[0]
            ys = [h for h in ys if h.startswith(part + ".node[")]
            mid = ys[len(ys) // 2]
            z = mid[:-len(".y_m")] + ".z_m"
            fig, ax = plt.subplots(figsize=(4, 4))
            ax.plot(1e3 * c[z], 1e3 * c[mid])
            ax.set_xlabel("z [mm]")
            ax.set_ylabel("y [mm]")
            ax.set_title(f"Orbit of {mid[:-len('.y_m')]}")
            ax.set_aspect("equal", adjustable="datalim")
            save(fig, out, "orbit.png", written)
    snap_dir = os.path.join(run, "snapshots")
    snaps = sorted(f for f in os.listdir(snap_dir) if f.startswith("snapshot_") and f.endswith(".csv")) \
        if os.path.isdir(snap_dir) else []
    if snaps:
        fig, (ay, az) = plt.subplots(2, 1, figsize=(5, 4.5), sharex=True)
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        for n, f in enumerate(snaps):
            colour = colours[n % len(colours)]
            header, c, _ = read_csv(os.path.join(snap_dir, f))
            if len(c["t"]) == 0:
                continue
            label = f"t = {1e3 * c['t'][0]:.3g} ms"
            # Every part where it is along the shot: its nodes' axial positions from the shot's
            # rear end at this time (a part's own station would start each part at 0).
            x_rear = np.min(c["x_m"])
            for k, p in enumerate(np.unique(c["part"])):
                sel = c["part"] == p
                s, y, zz = c["station_m"][sel], c["y_m"][sel], c["z_m"][sel]
                if len(s) < 3:
                    continue  # a rigid part: no deformation to show
                # Deflection from the straight line through the part's end nodes (rigid motion removed).
                ly = y[0] + (y[-1] - y[0]) * (s - s[0]) / (s[-1] - s[0])
                lz = zz[0] + (zz[-1] - zz[0]) * (s - s[0]) / (s[-1] - s[0])
                x = c["x_m"][sel] - x_rear
                style = "-" if k == 0 else "--"
                ay.plot(x, 1e3 * (y - ly), style, color=colour, label=label if k == 0 else None)
                az.plot(x, 1e3 * (zz - lz), style, color=colour)
        ay.set_ylabel("y deflection [mm]")
        az.set_ylabel("z deflection [mm]")
        az.set_xlabel("position along the shot from its rear end [m] (first part solid, others dashed)")
        ay.set_title("Deformed shape (rigid line removed; transverse scale magnified)")
        ay.legend(fontsize=7)
        save(fig, out, "deformed_shape.png", written)
    barrel_snaps = sorted(f for f in os.listdir(snap_dir) if f.startswith("barrel_") and f.endswith(".csv")) \
        if os.path.isdir(snap_dir) else []
    if barrel_snaps:
        plot_barrel_shapes([os.path.join(snap_dir, f) for f in barrel_snaps], out, written)
    written += plot_sensitivity(run, out)
    return written


def exit_time(run):
    """The shot's exit time from summary.json [s], or None."""
    try:
        with open(os.path.join(run, "summary.json")) as f:
            return json.load(f)["launch"]["at_exit"]["t_s"]
    except (OSError, KeyError, ValueError, TypeError):
        return None


def mark_exit(ax, t_exit_ms):
    if t_exit_ms is not None:
        ax.axvline(t_exit_ms, color="k", linestyle=":", linewidth=0.8, label="shot exit")


def plot_barrel_histories(run, header, c, out, written):
    """muzzle.png, recoil.png, support_forces.png from launch.csv's barrel columns."""
    t = 1e3 * c["t"]
    te = exit_time(run)
    te = None if te is None else 1e3 * te
    fig, axes = plt.subplots(2, 2, figsize=(8, 5), sharex=True)
    panels = [(axes[0][0], [("y", 1e3 * c["muzzle_y_m"]), ("z", 1e3 * c["muzzle_z_m"])], "displacement [mm]"),
              (axes[0][1], [("pitch", 1e3 * c["muzzle_pitch_rad"]), ("yaw", 1e3 * c["muzzle_yaw_rad"])],
               "pointing angle [mrad]"),
              (axes[1][0], [("y", c["muzzle_velocity_y_m_s"]), ("z", c["muzzle_velocity_z_m_s"])], "velocity [m/s]"),
              (axes[1][1], [("pitch", c["muzzle_pitch_rate_rad_s"]), ("yaw", c["muzzle_yaw_rate_rad_s"])],
               "pointing rate [rad/s]")]
    for ax, series, ylabel in panels:
        for label, y in series:
            ax.plot(t, y, label=label)
        mark_exit(ax, te)
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7)
    for ax in axes[1]:
        ax.set_xlabel("time [ms]")
    fig.suptitle("Muzzle motion (front node of the barrel, in G)")
    fig.tight_layout()
    save(fig, out, "muzzle.png", written)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(5, 4.5), sharex=True)
    a1.plot(t, 1e3 * c["recoil_stroke_m"])
    a1.set_ylabel("recoil stroke [mm]")
    a2.plot(t, c["recoil_velocity_m_s"])
    a2.set_ylabel("recoil velocity [m/s]")
    a2.set_xlabel("time [ms]")
    for ax in (a1, a2):
        mark_exit(ax, te)
    a1.set_title("Recoil (breech, rearward positive)")
    save(fig, out, "recoil.png", written)

    bearings = [h for h in header if h.startswith("bearing[") and h.endswith(".force_y_N")]
    axial = [(h, label) for h, label in (("recoil_force_N", "recoil system"),
                                         ("breech_pressure_force_N", "breech pressure")) if h in c]
    if bearings or axial:
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(5, 4.5), sharex=True)
        for h in bearings:
            name = h[:-len(".force_y_N")]
            a1.plot(t, 1e-3 * c[h], label=f"{name} y")
            a1.plot(t, 1e-3 * c[name + ".force_z_N"], "--", label=f"{name} z")
        a1.set_ylabel("bearing force on barrel [kN]")
        a1.legend(fontsize=7)
        for h, label in axial:
            a2.plot(t, 1e-3 * c[h], label=label)
        a2.set_yscale("symlog", linthresh=1.0)
        a2.set_ylabel("axial force on breech [kN]")
        a2.set_xlabel("time [ms]")
        a2.legend(fontsize=7)
        for ax in (a1, a2):
            mark_exit(ax, te)
        a1.set_title("Barrel supports")
        save(fig, out, "support_forces.png", written)


def plot_barrel_shapes(paths, out, written):
    """barrel_shapes.png: each barrel snapshot's y and z displacement against station (left),
    and, with more than one snapshot, its change from the first (right: the whip, which the
    static droop would hide at the same scale)."""
    snaps = [c for _, c, _ in (read_csv(p) for p in paths) if len(c["t"]) > 0]
    if not snaps:
        return
    cols = 2 if len(snaps) > 1 else 1
    fig, axes = plt.subplots(2, cols, figsize=(5 * cols, 4.5), sharex=True, squeeze=False)
    first = snaps[0]
    for c in snaps:
        label = f"t = {1e3 * c['t'][0]:.3g} ms"
        for row, key in enumerate(("dy_m", "dz_m")):
            axes[row][0].plot(c["station_m"], 1e3 * c[key], label=label)
            if cols == 2 and len(c[key]) == len(first[key]):
                axes[row][1].plot(c["station_m"], 1e3 * (c[key] - first[key]), label=label)
    for row, axis in enumerate(("y", "z")):
        axes[row][0].set_ylabel(f"{axis} displacement [mm]")
        if cols == 2:
            axes[row][1].set_ylabel(f"{axis} change [mm]")
    for ax in axes[1]:
        ax.set_xlabel("station from the breech [m]")
    axes[0][0].set_title("Barrel shape (from its stress-free shape)")
    if cols == 2:
        axes[0][1].set_title(f"Change since t = {1e3 * first['t'][0]:.3g} ms")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    save(fig, out, "barrel_shapes.png", written)


TORNADO_QUANTITIES = ["pitch_rate_rad_s", "yaw_rate_rad_s", "pitch_rad", "yaw_rad", "bounce_velocity_y_m_s",
                      "bounce_velocity_z_m_s", "axial_velocity_m_s", "t_exit_s"]


def plot_sensitivity(run, out):
    """tornado.png: the elasticities (p/q) dq/dp at shot exit of the main launch quantities, one
    panel per quantity, a bar per parameter, largest |elasticity| at the top (from sensitivity.csv);
    sensitivity_history.png: p dq(t)/dp against time for the pitch and yaw rates (from
    sensitivity_history.csv), i.e. the change of q for a 100 % change of p, to first order."""
    written = []
    path = os.path.join(run, "sensitivity.csv")
    if not os.path.exists(path):
        return written
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    by_quantity = {}
    for r in rows:
        try:
            e = float(r["elasticity"])
        except ValueError:
            continue
        if math.isfinite(e):
            by_quantity.setdefault(r["quantity"], []).append((r["parameter"], e))
    quantities = [q for q in TORNADO_QUANTITIES if q in by_quantity]
    if not quantities:  # a case without a bore: its history nodes' quantities
        quantities = list(by_quantity)[:6]
    if quantities:
        cols = 2 if len(quantities) > 1 else 1
        nrows = (len(quantities) + cols - 1) // cols
        params = sorted({p for q in quantities for p, _ in by_quantity[q]})
        fig, axes = plt.subplots(nrows, cols, figsize=(5.5 * cols, 0.6 + (0.35 * len(params) + 0.8) * nrows),
                                 squeeze=False)
        for k, q in enumerate(quantities):
            ax = axes[k // cols][k % cols]
            bars = sorted(by_quantity[q], key=lambda pe: abs(pe[1]))
            names = [p for p, _ in bars]
            values = [e for _, e in bars]
            ax.barh(range(len(bars)), values, color=["tab:red" if v < 0 else "tab:blue" for v in values])
            ax.set_yticks(range(len(bars)))
            ax.set_yticklabels(names, fontsize=7)
            ax.axvline(0.0, color="k", linewidth=0.6)
            ax.set_title(q, fontsize=8)
            ax.set_xlabel("elasticity (p/q) dq/dp")
        for k in range(len(quantities), nrows * cols):
            axes[k // cols][k % cols].axis("off")
        fig.suptitle("Sensitivities at shot exit (IDAS; local derivatives)")
        fig.tight_layout()
        save(fig, out, "tornado.png", written)
    hist = os.path.join(run, "sensitivity_history.csv")
    if os.path.exists(hist):
        header, c, _ = read_csv(hist)
        p_values = parameter_values(run)
        fig, axes = plt.subplots(1, 2, figsize=(9, 3.2))
        for ax, q in zip(axes, ["pitch_rate_rad_s", "yaw_rate_rad_s"]):
            for name in header:
                if name.startswith(f"d({q})/d(") and name.endswith(")"):
                    key = name[len(f"d({q})/d("):-1]
                    scale = p_values.get(key, 1.0)
                    ax.plot(1e3 * c["t_s"], scale * c[name], label=key)
            ax.set_xlabel("time [ms]")
            ax.set_ylabel(f"p d({q})/dp")
            ax.set_title(q, fontsize=8)
            ax.legend(fontsize=6)
        fig.suptitle("Sensitivity histories at fixed time (p dq/dp: first-order change for a 100 % change of p)")
        fig.tight_layout()
        save(fig, out, "sensitivity_history.png", written)
    return written


def parameter_values(run):
    try:
        with open(os.path.join(run, "summary.json")) as f:
            return {p["key"]: p["value"] for p in json.load(f)["sensitivity"]["parameters"]}
    except (OSError, KeyError, ValueError):
        return {}


def plot_sweep(sweep, out):
    written = []
    header, c, body = read_csv(os.path.join(sweep, "sweep.csv"))
    # run, [member (an ensemble)], status, the swept keys, the results up to wall_time_s, then
    # in an ensemble each perturbed key's drawn value, and error (docs/workflows.md).
    status = header.index("status")
    first_result = header.index("shot_exited") if "shot_exited" in header else len(header)
    end_results = header.index("wall_time_s") + 1 if "wall_time_s" in header else len(header)
    end_perturbed = header.index("error") if "error" in header else len(header)
    keys = header[status + 1:first_result] + header[end_results:end_perturbed]
    ok = np.array([r[status] == "ok" for r in body]) if body else np.array([], dtype=bool)
    results = [h for h in header[first_result:end_results] if h != "shot_exited"]
    results = [h for h in results if np.any(np.isfinite(c[h][ok])) and np.nanstd(c[h][ok]) > 0]
    for key in keys:
        x = c[key][ok]
        if not np.any(np.isfinite(x)):
            continue  # a non-numeric key (e.g. a solver name)
        n = len(results)
        if n == 0:
            break
        cols = min(4, n)
        rows = (n + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.4 * rows), squeeze=False)
        order = np.argsort(x)
        for i, r in enumerate(results):
            ax = axes[i // cols][i % cols]
            # Lines only when each value of the key is one run; with other keys varied too, points.
            style = "o-" if len(np.unique(x)) == len(x) else "o"
            ax.plot(x[order], c[r][ok][order], style, markersize=3, alpha=0.8 if style == "o" else 1.0)
            ax.set_xlabel(key, fontsize=7)
            ax.set_title(r, fontsize=8)
            if np.all(x > 0) and np.nanmax(x) / np.nanmin(x) > 50:
                ax.set_xscale("log")
        for j in range(n, rows * cols):
            axes[j // cols][j % cols].axis("off")
        fig.suptitle(f"Sensitivity to {key} ({int(ok.sum())} complete runs)")
        fig.tight_layout()
        safe = "".join(ch if ch.isalnum() or ch in "._-" else "_" for ch in key)
        save(fig, out, f"sensitivity_{safe}.png", written)
    return written


def convergence_figure(h, params, title, out, name, written):
    """params: dicts with name, values (one per h), tolerance (the rtol/100 run, at
    tolerance_h when given, else at min h), kind, richardson, gci (relative to scale) and scale."""
    n = len(params)
    if n == 0:
        return
    cols = min(4, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.5 * rows), squeeze=False)
    h = np.asarray(h, dtype=float)
    for i, p in enumerate(params):
        ax = axes[i // cols][i % cols]
        ax.plot(h, p["values"], "o-", markersize=4, label="meshes")
        ax.plot([p.get("tolerance_h", h.min())], [p["tolerance"]], "x", color="C3", markersize=7, label="rtol/100")
        r = p.get("richardson")
        if p["kind"] == "monotone" and r is not None and np.isfinite(r):
            band = (p.get("gci") or 0.0) * (p.get("scale") or 0.0)
            ax.errorbar([0.0], [r], yerr=[band], fmt="s", color="C2", markersize=4, capsize=3,
                        label="Richardson ± GCI")
            ax.plot([0.0, h.min()], [r, p["values"][int(np.argmin(h))]], ":", color="C2")
        ax.set_xlim(left=-0.05 * h.max())
        ax.set_xlabel("h (relative element size)", fontsize=7)
        ax.set_title(f"{p['name']} ({p['kind']})", fontsize=8)
        if i == 0:
            ax.legend(fontsize=6)
    for j in range(n, rows * cols):
        axes[j // cols][j % cols].axis("off")
    fig.suptitle(title)
    fig.tight_layout()
    save(fig, out, name, written)


def plot_converge(folder, out):
    written = []
    with open(os.path.join(folder, "summary.json")) as f:
        doc = json.load(f)
    nan = float("nan")
    params = []
    for name, p in doc.get("parameters", {}).items():
        values = [nan if v is None else v for v in p.get("values", [])]
        if not values or not np.all(np.isfinite(values)):
            continue
        params.append({"name": name, "values": values, "kind": p.get("kind", "?"),
                       "tolerance": nan if p.get("tolerance_value") is None else p["tolerance_value"],
                       "richardson": p.get("richardson"), "gci": p.get("gci_fine"), "scale": p.get("scale")})
    mesh = " + ".join(f"{k} {v[0]}" for k, v in doc.get("elements", {}).items())
    convergence_figure(doc["h"], params, f"Mesh convergence of {doc.get('source', folder)} "
                       f"(h = 1: {mesh} elements; factor {doc.get('factor')})", out, "convergence.png", written)
    return written


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("-o", "--output")
    a = ap.parse_args()
    out = a.output or os.path.join(a.dir, "plots")
    is_sweep = os.path.exists(os.path.join(a.dir, "sweep.csv"))
    is_converge = os.path.exists(os.path.join(a.dir, "converge.csv"))
    if not is_sweep and not is_converge and not os.path.exists(os.path.join(a.dir, "history.csv")):
        print(f"plot_run.py: error: {a.dir}: neither a run folder (history.csv), a sweep folder (sweep.csv) "
              "nor a converge folder (converge.csv)", file=sys.stderr)
        return 2
    os.makedirs(out, exist_ok=True)
    plt.rcParams.update(STYLE)
    written = (plot_sweep(a.dir, out) if is_sweep else plot_converge(a.dir, out) if is_converge
               else plot_run(a.dir, out))
    for w in written:
        print(w)
    return 0


if __name__ == "__main__":
    sys.exit(main())
