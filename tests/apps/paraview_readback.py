#!/usr/bin/python3
"""Reads a run's ParaView output back with VTK's own readers and checks it against the
run's snapshot CSVs and its case file (ctest `apps.paraview.*`).

Usage: paraview_readback.py SHOTDYN CASE.toml OUT_DIR [--set KEY=VALUE]...

Runs `SHOTDYN run CASE -o OUT_DIR --paraview --quiet`, then, for every DataSet of
OUT_DIR/paraview/run.pvd (a plain XML index, parsed here: its reader is ParaView's,
not in python3-vtk9):
- the .vtu opens in vtkXMLUnstructuredGridReader without a VTK error;
- a shot frame (part 0) has one point per snapshot-CSV row and one polyline (cell type 4)
  per part through that part's nodes rear to front; positions, velocities, spin rates,
  part ids, node indices and stations are the CSV's; displacement_G_m is the node's
  (y, z) minus the bore centreline interpolated here from the case's profile table at the
  node's x (plus the prescribed bore motion at that time); displacement_S_m is that vector turned into the spin axes by the angle that
  takes the CSV's (y, z) to its (y_s, z_s); section_radius_m is half the outer diameter of
  the case's section(s) at the node's station (the larger at a section change);
- a bore frame (part 1) is one polyline from bore.origin_x to bore.muzzle_x through every
  profile row between, on the (moved) centreline, with section_radius_m = bore.radius;
- with a [barrel], a barrel frame (part 2) is one polyline through the rows of the
  snapshot's barrel_NNN.csv, breech to muzzle, at the CSV's positions and velocities;
  displacement_G_m is the node's position less its stress-free place worked out here
  (x = barrel.rear_x + station, y, z the barrel's profile table at the station, or 0),
  and the CSV's dx, dy, dz; section_radius_m and bore_radius_m are half the outer and inner
  diameter of the case's section table interpolated here at the mid-span of the element
  behind or ahead of the node (the one with the larger outer diameter);
- the pvd lists one shot frame (and one bore frame, and one barrel frame) per snapshot CSV,
  at its time.
Needs Debian's python3-vtk9 and numpy; Python 3.11 for tomllib.
"""
import csv
import math
import os
import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET

import numpy as np
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
from vtkmodules.util.numpy_support import vtk_to_numpy

# Same double written twice by the same shortest round-trip formatter: a correctly
# rounding parser gives it back exactly; allow 2 ulp for a parser that does not.
def same_double(a, b):
    return np.all(np.abs(np.asarray(a) - np.asarray(b)) <= 2 * np.spacing(np.maximum(np.abs(a), np.abs(b))))

# Quantities recomputed here (profile interpolation, rotation into S): positions of
# ~5 m and offsets below 2 mm carry rounding of order 1e-15 m; 1e-12 m is 1e-8 of the
# 0.1 mm bow yet a wrong station, axis, sign or rotation would be off by > 1e-7 m.
TOL_M = 1e-12

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def read_csv(path):
    with open(path, newline="") as f:  # '#' lines are comments, as the case reader takes them
        rows = list(csv.DictReader((line for line in f if line.strip() and not line.lstrip().startswith("#")),
                                   skipinitialspace=True))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def read_vtu(path):
    errors = []
    reader = vtkXMLUnstructuredGridReader()
    reader.AddObserver(vtkCommand.ErrorEvent, lambda obj, ev: errors.append(ev))
    reader.GetExecutive().AddObserver(vtkCommand.ErrorEvent, lambda obj, ev: errors.append(ev))
    reader.SetFileName(path)
    reader.Update()
    check(not errors, f"{path}: VTK reported an error")
    return reader.GetOutput()


def cells(grid):
    out = []
    for c in range(grid.GetNumberOfCells()):
        ids = grid.GetCell(c).GetPointIds()
        out.append((grid.GetCellType(c), [ids.GetId(k) for k in range(ids.GetNumberOfIds())]))
    return out


def arrays(grid):
    pd = grid.GetPointData()
    return {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}


def section_radius(part, station):
    """Half the outer diameter at a station; the larger where two sections meet."""
    start, radii = 0.0, []
    length = sum(s["length"] for s in part["section"])
    for s in part["section"]:
        end = start + s["length"]
        if start - 1e-9 * length <= station <= end + 1e-9 * length:
            radii.append(0.5 * s["outer_diameter"])
        start = end
    return max(radii)


def check_barrel_frame(out, pv, snap, t, e, barrel, sections, profile):
    name = e.get("file")
    check(same_double(float(e.get("timestep")), t), f"{name}: pvd time {e.get('timestep')} vs {t}")
    c = read_csv(os.path.join(out, "snapshots", snap.replace("snapshot_", "barrel_")))
    check(np.all(c["t"] == t), f"{snap}: barrel CSV at another time")
    grid = read_vtu(os.path.join(pv, name))
    n = len(c["node"])
    check(grid.GetNumberOfPoints() == n, f"{name}: {grid.GetNumberOfPoints()} points, barrel CSV {n} nodes")
    if grid.GetNumberOfPoints() != n:
        return
    check(cells(grid) == [(4, list(range(n)))], f"{name}: not one polyline through every node")
    check(list(c["node"]) == list(range(n)) and np.all(np.diff(c["station_m"]) > 0),
          f"{name}: barrel CSV not breech to muzzle")
    a = arrays(grid)
    expected = {"displacement_G_m", "velocity_G_m_s", "section_radius_m", "bore_radius_m", "node", "station_m"}
    check(set(a) == expected, f"{name}: arrays {sorted(a)}")
    if set(a) != expected:
        return
    pts = vtk_to_numpy(grid.GetPoints().GetData())
    check(same_double(pts, np.column_stack([c["x_m"], c["y_m"], c["z_m"]])), f"{name}: positions")
    check(same_double(a["velocity_G_m_s"], np.column_stack([c["vx_m_s"], c["vy_m_s"], c["vz_m_s"]])),
          f"{name}: velocities")
    check(np.array_equal(a["node"], c["node"]) and same_double(a["station_m"], c["station_m"]), f"{name}: nodes")
    s = c["station_m"]
    ref_y = np.interp(s, profile["x"], profile["y"]) if profile else 0 * s
    ref_z = np.interp(s, profile["x"], profile["z"]) if profile else 0 * s
    d = np.column_stack([c["x_m"] - (barrel.get("rear_x", 0.0) + s), c["y_m"] - ref_y, c["z_m"] - ref_z])
    err = np.max(np.abs(a["displacement_G_m"] - d))
    check(err <= TOL_M, f"{name}: displacement_G off by {err:.3g} m")
    check(same_double(a["displacement_G_m"], np.column_stack([c["dx_m"], c["dy_m"], c["dz_m"]])),
          f"{name}: displacement vs the CSV's dx, dy, dz")
    # Sections at the elements' mid-spans (never on a step: the table's rows are nodes).
    mid = 0.5 * (s[:-1] + s[1:])
    outer = np.interp(mid, sections["x"], sections["outer_diameter"])
    inner = np.interp(mid, sections["x"], sections["inner_diameter"])
    behind, ahead = np.r_[0, np.arange(n - 1)], np.r_[np.arange(n - 1), n - 2]
    pick = np.where(outer[behind] >= outer[ahead], behind, ahead)
    # Linear interpolation of millimetre-scale diameters: rounding ~1e-17 m.
    check(np.max(np.abs(a["section_radius_m"] - 0.5 * outer[pick])) <= 1e-15, f"{name}: outer radii")
    check(np.max(np.abs(a["bore_radius_m"] - 0.5 * inner[pick])) <= 1e-15, f"{name}: bore radii")
    check(same_double(a["section_radius_m"], c["outer_radius_m"]) and same_double(a["bore_radius_m"], c["bore_radius_m"]),
          f"{name}: radii vs the CSV's")


def main():
    shotdyn, case_path, out = sys.argv[1:4]
    sets = sys.argv[4:]
    run = subprocess.run([shotdyn, "run", case_path, "-o", out, "--paraview", "--quiet", *sets],
                         capture_output=True, text=True)
    print(run.stdout, run.stderr)
    if run.returncode != 0:
        sys.exit(f"FAIL: shotdyn exited {run.returncode}")
    with open(os.path.join(out, "case.toml"), "rb") as f:  # the case as run, overrides applied
        case = tomllib.load(f)
    bore = case.get("bore")
    profile = None
    if bore and "profile" in bore:
        profile = read_csv(os.path.join(os.path.dirname(os.path.abspath(case_path)), bore["profile"]))
    motion = None
    if bore and "motion" in bore:
        motion = read_csv(os.path.join(os.path.dirname(os.path.abspath(case_path)), bore["motion"]["table"]))
        pivot = bore["motion"].get("pivot_x", 0.0)

    def centreline(t, x):
        """(y_c, z_c) of the bore at time t and stations x: the profile (linear, held past
        its ends) plus the prescribed rigid motion, pitch about z_G (+x towards +y) and yaw
        about y_G (+x towards -z) about pivot_x (docs/case-reference.md, [bore.motion])."""
        yc = np.interp(x, profile["x"], profile["y"]) if profile else 0 * x
        zc = np.interp(x, profile["x"], profile["z"]) if profile else 0 * x
        if motion:
            at = {k: np.interp(t, motion["t"], motion[k]) for k in ("y", "z", "pitch", "yaw")}
            yc = yc + at["y"] + at["pitch"] * (x - pivot)
            zc = zc + at["z"] - at["yaw"] * (x - pivot)
        return yc, zc

    parts = case["part"]
    barrel = case.get("barrel")
    if barrel:
        case_dir = os.path.dirname(os.path.abspath(case_path))
        sections = read_csv(os.path.join(case_dir, barrel["sections"]))
        barrel_profile = read_csv(os.path.join(case_dir, barrel["profile"])) if "profile" in barrel else None

    pv = os.path.join(out, "paraview")
    root = ET.parse(os.path.join(pv, "run.pvd")).getroot()
    check(root.tag == "VTKFile" and root.get("type") == "Collection", "run.pvd: not a VTKFile Collection")
    entries = root.findall("./Collection/DataSet")
    check(all(os.path.isfile(os.path.join(pv, e.get("file", ""))) for e in entries), "run.pvd names a missing file")
    snaps = sorted(f for f in os.listdir(os.path.join(out, "snapshots")) if f.startswith("snapshot_") and f.endswith(".csv"))
    check(len(snaps) >= 2, f"at least two snapshots written, got {len(snaps)}")
    per_frame = (2 if bore else 1) + (1 if barrel else 0)
    check(len(entries) == per_frame * len(snaps), f"pvd lists {len(entries)} data sets for {len(snaps)} snapshots")

    shot_frames = [e for e in entries if e.get("part") == "0"]
    bore_frames = [e for e in entries if e.get("part") == "1"]
    barrel_frames = [e for e in entries if e.get("part") == "2"]
    check(len(barrel_frames) == (len(snaps) if barrel else 0), f"pvd lists {len(barrel_frames)} barrel frames")
    for k, snap in enumerate(snaps):
        c = read_csv(os.path.join(out, "snapshots", snap))
        t = c["t"][0]
        e = shot_frames[k]
        check(same_double(float(e.get("timestep")), t), f"{snap}: pvd time {e.get('timestep')} vs {t}")
        grid = read_vtu(os.path.join(pv, e.get("file")))
        n = len(c["t"])
        check(grid.GetNumberOfPoints() == n, f"{e.get('file')}: {grid.GetNumberOfPoints()} points, CSV {n} nodes")
        if grid.GetNumberOfPoints() != n:
            continue
        pts = vtk_to_numpy(grid.GetPoints().GetData())
        cl = cells(grid)
        check(len(cl) == len(parts), f"{e.get('file')}: {len(cl)} cells for {len(parts)} parts")
        for p, (ctype, ids) in enumerate(cl):
            rows = np.flatnonzero(c["part"] == p)
            check(ctype == 4, f"{e.get('file')} cell {p}: type {ctype}, expected 4 (polyline)")
            check(list(ids) == list(rows), f"{e.get('file')} cell {p}: points {ids[:3]}... not the part's nodes")
            check(list(c["node"][ids]) == list(range(len(ids))), f"{e.get('file')} cell {p}: nodes not rear to front")
        a = arrays(grid)
        expected = {"displacement_G_m", "displacement_S_m", "velocity_G_m_s", "spin_rate_rad_s", "section_radius_m",
                    "part_id", "node", "station_m"}
        check(set(a) == expected, f"{e.get('file')}: arrays {sorted(a)}")
        if set(a) != expected:
            continue
        check(same_double(pts, np.column_stack([c["x_m"], c["y_m"], c["z_m"]])), f"{e.get('file')}: positions")
        check(same_double(a["velocity_G_m_s"], np.column_stack([c["vx_m_s"], c["vy_m_s"], c["vz_m_s"]])),
              f"{e.get('file')}: velocities")
        check(same_double(a["spin_rate_rad_s"], c["spin_rate_rad_s"]), f"{e.get('file')}: spin rates")
        check(np.array_equal(a["part_id"], c["part"]) and np.array_equal(a["node"], c["node"]),
              f"{e.get('file')}: part ids / node indices")
        check(same_double(a["station_m"], c["station_m"]), f"{e.get('file')}: stations")

        yc, zc = centreline(t, c["x_m"])
        d_g = np.column_stack([0 * yc, c["y_m"] - yc, c["z_m"] - zc])
        check(np.max(np.abs(a["displacement_G_m"] - d_g)) <= TOL_M,
              f"{e.get('file')}: displacement_G off by {np.max(np.abs(a['displacement_G_m'] - d_g)):.3g} m")
        # The spin-axes turn: (y_s + i z_s) = e^{-iφ} (y + i z), from the node farthest off the x axis.
        j = np.argmax(np.hypot(c["y_m"], c["z_m"]))
        check(np.hypot(c["y_m"][j], c["z_m"][j]) > 1e-6, f"{snap}: no node off the x axis to find the spin turn from")
        turn = complex(c["y_s_m"][j], c["z_s_m"][j]) / complex(c["y_m"][j], c["z_m"][j])
        turn /= abs(turn)
        d_s = turn * (d_g[:, 1] + 1j * d_g[:, 2])
        err_s = max(np.max(np.abs(a["displacement_S_m"][:, 0])),
                    np.max(np.abs(a["displacement_S_m"][:, 1] - d_s.real)),
                    np.max(np.abs(a["displacement_S_m"][:, 2] - d_s.imag)))
        check(err_s <= TOL_M, f"{e.get('file')}: displacement_S off by {err_s:.3g} m")
        r = np.array([section_radius(parts[int(p)], s) for p, s in zip(c["part"], c["station_m"])])
        check(same_double(a["section_radius_m"], r), f"{e.get('file')}: section radii")

        if bore:
            b = bore_frames[k]
            check(b.get("timestep") == e.get("timestep"), f"bore frame {k} time {b.get('timestep')}")
            bg = read_vtu(os.path.join(pv, b.get("file")))
            bp = vtk_to_numpy(bg.GetPoints().GetData())
            bc = cells(bg)
            check(len(bc) == 1 and bc[0][0] == 4 and bc[0][1] == list(range(len(bp))),
                  f"{b.get('file')}: one polyline through every point")
            x = bp[:, 0]
            origin, muzzle = bore.get("origin_x", 0.0), bore["muzzle_x"]
            check(x[0] == origin and x[-1] == muzzle and np.all(np.diff(x) > 0),
                  f"{b.get('file')}: x from {x[0]} to {x[-1]}, expected {origin} to {muzzle}, increasing")
            if profile:
                inside = profile["x"][(profile["x"] > origin) & (profile["x"] < muzzle)]
                check(np.all(np.isin(inside, x)), f"{b.get('file')}: not every profile row inside the bore drawn")
            by, bz = centreline(t, x)
            check(np.max(np.abs(bp[:, 1] - by)) <= TOL_M and np.max(np.abs(bp[:, 2] - bz)) <= TOL_M,
                  f"{b.get('file')}: centreline off the profile")
            radius = bore.get("radius", None)
            if radius is None and barrel:  # the barrel's inner radius at the muzzle sets the bore's
                radius = 0.5 * np.interp(muzzle - barrel.get("rear_x", 0.0), sections["x"], sections["inner_diameter"])
            check(np.all(np.abs(arrays(bg)["section_radius_m"] - radius) <= 1e-15), f"{b.get('file')}: radius")

        if barrel and k < len(barrel_frames):
            check_barrel_frame(out, pv, snap, t, barrel_frames[k], barrel, sections, barrel_profile)

    if failures:
        sys.exit(f"FAIL: {len(failures)} check(s)")
    print(f"PASS: {len(snaps)} frames of {len(parts)} parts{' and the bore' if bore else ''}"
          f"{' and the barrel' if barrel else ''} read back")


if __name__ == "__main__":
    main()
