#!/usr/bin/env python3
"""Summarises a SHOTDYN_IDA_ERROR_LOG file (solvers/ida/ida_solver.cpp): what limits IDA's step.

    SHOTDYN_IDA_ERROR_LOG=err.csv build/release/apps/shotdyn run CASE ...
    bench/ida_error_log_summary.py err.csv [--windows 0,1e-3,3e-3,5e-3,1]

For the component with the largest weighted local error of every accepted step (rank 0):
its kind (position p, velocity v, quaternion q, angular velocity w; x axial, y/z transverse),
whether it sits on a part's end node, the nodes seen most, and per time window the number of
steps, their mean size and the leading kinds.
"""
import argparse
import collections
import csv
import re


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("log")
    p.add_argument("--windows", default="")
    args = p.parse_args()
    rows = list(csv.DictReader(open(args.log)))
    top = [r for r in rows if r["rank"] == "0"]
    # The last node of each part: the largest index seen for it in the whole log.
    last = collections.defaultdict(int)
    parsed = []
    for r in rows:
        m = re.match(r"(\w+)\.node\[(\d+)\]\.(\w+)", r["component"])
        if m:
            last[m.group(1)] = max(last[m.group(1)], int(m.group(2)))
    for r in top:
        m = re.match(r"(\w+)\.node\[(\d+)\]\.(\w+)", r["component"])
        if not m:
            parsed.append((r, r["component"], "", False))
            continue
        part, node, name = m.group(1), int(m.group(2)), m.group(3)
        parsed.append((r, name, f"{part}.node[{node}]", node in (0, last[part])))
    n = len(parsed)
    print(f"{n} accepted steps; leading component by kind:")
    for kind, c in collections.Counter(k for _, k, _, _ in parsed).most_common():
        print(f"  {kind:4s} {c:7d}  {100 * c / n:5.1f} %")
    ends = sum(1 for _, _, _, e in parsed if e)
    print(f"on a part's end node: {ends} ({100 * ends / n:.1f} %); most frequent nodes:")
    print("  " + ", ".join(f"{k} {c}" for k, c in collections.Counter(nd for _, _, nd, _ in parsed).most_common(8)))
    ratio = sorted(float(r["weighted_error"]) / float(r["wrms"]) for r, _, _, _ in parsed if float(r["wrms"]) > 0)
    if ratio:
        print(f"largest / WRMS of the step: median {ratio[len(ratio) // 2]:.1f} (1 = all equal; sqrt(N) = one alone)")
    if args.windows:
        edges = [float(x) for x in args.windows.split(",")]
        for lo, hi in zip(edges, edges[1:]):
            sel = [(r, k) for r, k, _, _ in parsed if lo <= float(r["t_s"]) < hi]
            if not sel:
                continue
            mean_h = sum(float(r["h_s"]) for r, _ in sel) / len(sel)
            kinds = ", ".join(f"{k} {c}" for k, c in collections.Counter(k for _, k in sel).most_common(4))
            print(f"  t in [{lo:g}, {hi:g}) s: {len(sel):6d} steps, mean h {mean_h:.3g} s; {kinds}")


if __name__ == "__main__":
    main()
