#!/usr/bin/env python3
"""Collect per-seed results of sweep points into a CSV (stdlib only).

usage: tools/collect.py POINTS_FILE OUT.csv
Reads runs/out/sweep/<name>.log for each point of POINTS_FILE and writes one
row per seed: point, overrides, seed, theta_r, theta_0, theta_10, flags,
wall_s. Points not yet run are skipped (the sweep is resumable)."""
import csv, re, sys

pat = re.compile(r"seed (\d+): theta_r = +([-\d.na]+) deg \(theta\(0\) = ([-\d.na]+), theta\(10 d_max\) = ([-\d.na]+)\)(.*?); settle ([\d.]+) s, flow ([\d.]+) s simulated; removed (\d+); max overlap ([\d.e+-]+) m; wall ([\d.]+) s")
rows = []
for line in open(sys.argv[1]):
    line = line.strip()
    if not line or line.startswith("#"):
        continue
    name, *args = line.split()
    try:
        text = open(f"runs/out/sweep/{name}.log").read()
    except OSError:
        continue
    if "\nwrote " not in text:
        continue
    for m in pat.finditer(text):
        flags = m.group(5).strip() or "ok"
        rows.append([name, " ".join(args), m.group(1), m.group(2), m.group(3), m.group(4), flags,
                     m.group(9), m.group(10)])
with open(sys.argv[2], "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["point", "overrides", "seed", "theta_r_deg", "theta_0_deg", "theta_10_deg", "flags",
                "max_overlap_m", "wall_s"])
    w.writerows(rows)
print(f"{len(rows)} rows -> {sys.argv[2]}")
