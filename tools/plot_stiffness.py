#!/usr/bin/python3
"""Plot theta_r (mean +- sd over seeds) and wall time against the dimensionless
stiffness kappa = k d / (m g) (sphere mass, d = mean diameter) from the
stiffness-study CSVs. usage: tools/plot_stiffness.py OUT.png CSV [CSV ...]"""
import csv, math, re, statistics, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

RHO, D, G = 2000.0, 250e-6, 3.7               # paper Table 1, Fig. 2 point
M = RHO * 4.0 / 3.0 * math.pi * (D / 2) ** 3  # sphere mass of the mean grain
groups = {}
for path in sys.argv[2:]:
    for r in csv.DictReader(open(path)):
        ov = r["overrides"]
        k = float(re.search(r"contact.k=([\d.e+-]+)", ov).group(1))
        f = re.search(r"tc_per_dt=([\d.]+)", ov)
        f = float(f.group(1)) if f else 50.0
        wet = "bridge.volume=2e-18" in ov
        groups.setdefault((wet, f, k), []).append(r)
fig, (ax, ax2) = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
for wet in (False, True):
    for f, mk in ((25, "v"), (50, "o"), (100, "^")):
        pts = sorted((k, rs) for (w, ff, k), rs in groups.items() if w == wet and ff == f)
        if not pts:
            continue
        kap = [k * D / (M * G) for k, _ in pts]
        th = [statistics.mean(float(r["theta_r_deg"]) for r in rs) for _, rs in pts]
        sd = [statistics.stdev([float(r["theta_r_deg"]) for r in rs]) if len(rs) > 1 else 0 for _, rs in pts]
        wall = [statistics.median(float(r["wall_s"]) for r in rs) for _, rs in pts]
        lab = f"{'V = 2e-18 m³' if wet else 'dry'}, dt = t_c/{f:.0f}"
        col = "tab:blue" if wet else "tab:orange"
        ax.errorbar(kap, th, yerr=sd, marker=mk, color=col, ls="-" if f == 50 else "none", capsize=3, label=lab)
        ax2.plot(kap, wall, marker=mk, color=col, ls="-" if f == 50 else "none", label=lab)
ax.set_xscale("log"); ax2.set_xscale("log"); ax2.set_yscale("log")
ax.set_ylabel("θr (deg), mean ± sd over seeds")
ax2.set_ylabel("wall time per seed (s)")
ax2.set_xlabel("κ = k d / (m g)   (sphere mass, d = 250 µm, g = 3.7 m/s²)")
sec = ax.secondary_xaxis("top", functions=(lambda x: x * M * G / D, lambda k: k * D / (M * G)))
sec.set_xlabel("k (N/m)")
ax.axhline(30, color="gray", lw=0.5); ax.legend(fontsize=8); ax2.legend(fontsize=8)
ax.set_title("Repose angle against contact stiffness (800 grains, Mars)")
fig.tight_layout()
fig.savefig(sys.argv[1], dpi=110)
print("wrote", sys.argv[1])
