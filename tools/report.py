#!/usr/bin/python3
"""Markdown tables (mean +- sd over seeds) from sweep CSVs (tools/collect.py).

usage: tools/report.py CSV [CSV ...]
Prints one table per CSV: point, overrides, n seeds, theta_r mean +- sd, the
per-seed values, flags, mean wall time. Runs that did not flow count as 90
(the paper's convention) and are flagged; runs not at rest or with lost grains
are listed but excluded from the mean."""
import csv, statistics, sys

for path in sys.argv[1:]:
    rows = list(csv.DictReader(open(path)))
    points = {}
    for r in rows:
        points.setdefault(r["point"], []).append(r)
    print(f"\n### {path}\n")
    print("| point | overrides | n | theta_r (deg) mean +- sd | per seed | flags | max overlap (um) | wall (s/seed) |")
    print("|---|---|---|---|---|---|---|---|")
    for name, rs in points.items():
        ok = [r for r in rs if "NOT AT REST" not in r["flags"] and "LOST" not in r["flags"]]
        vals = [float(r["theta_r_deg"]) for r in ok]
        mean = statistics.mean(vals) if vals else float("nan")
        sd = statistics.stdev(vals) if len(vals) > 1 else 0.0
        flags = sorted({r["flags"] for r in rs if r["flags"] != "ok"})
        ov = max(float(r["max_overlap_m"]) for r in rs) * 1e6
        wall = statistics.mean(float(r["wall_s"]) for r in rs)
        over = " ".join(a for a in rs[0]["overrides"].split() if not a.startswith("run.") and not a.endswith(".ini"))
        per = ", ".join(f"{float(r['theta_r_deg']):.1f}" for r in rs)
        print(f"| {name} | {over} | {len(vals)} | {mean:.1f} +- {sd:.1f} | {per} | {'; '.join(flags) or 'ok'} | {ov:.2f} | {wall:.1f} |")
