#!/usr/bin/env python3
"""Table of tools/phase_cost.sh: for each variant of the Palikir column, the CPU
time of its run (two spin-up years and the output year), the Ls window in which
the sol maximum of V at the sensitive depth (3 cm, linear between layer centres
as saren season reads it) exceeds 1e-19 and 1e-18 m^3, the largest V there, and
the error against the reference (every phase): the largest |V - V_ref| over the
year as a share of the reference's largest V, and the largest RH w.r.t. ice at
depths >= 1 cm. Markdown to stdout.

usage: phase_cost.py OUTDIR
"""
import os
import sys

import numpy as np
import netCDF4

VARIANTS = ["ref", "no_adsorption", "no_co2_frost", "kinetic_ice", "shallow_30cm", "sol_mean", "rtol_1e-6", "rtol_1e-5",
            "rtol_1e-4", "grid_48", "grid_24"]
DEPTH = 0.03
THRESHOLDS = [1e-19, 1e-18]


def sol_max_v(path):
    with netCDF4.Dataset(path) as d:
        z = d["depth"][:]
        v = np.array([np.interp(DEPTH, z, row) for row in d["bridge_volume"][:]])
        sol = np.floor(d["sol"][:]).astype(int)
        ls = d["ls"][:]
        rh = d["rh"][:]
        rhmax = float(rh[:, z >= 0.01].max())
    sols = np.unique(sol)
    vmax = np.array([v[sol == s].max() for s in sols])
    lss = np.array([ls[sol == s][0] for s in sols])
    return lss, vmax, rhmax


def window(ls, vmax, th):
    on = ls[vmax > th]
    return f"{on.min():.0f}-{on.max():.0f} ({len(on)} sols)" if len(on) else "none"


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    ref_path = os.path.join(out, "phase_ref.nc")
    if not os.path.exists(ref_path):
        sys.exit(f"phase_cost.py: {ref_path}: no reference run (tools/phase_cost.sh {out})")
    ls_r, v_r, _ = sol_max_v(ref_path)
    print("| variant | CPU s | V > 1e-19 at 3 cm (Ls) | V > 1e-18 at 3 cm (Ls) | largest V at 3 cm [m^3] | "
          "max |V - V_ref| / max V_ref | largest RH_ice at >= 1 cm |")
    print("|---|---|---|---|---|---|---|")
    for v in VARIANTS:
        p = os.path.join(out, f"phase_{v}.nc")
        if not os.path.exists(p):
            log = os.path.join(out, f"phase_{v}.log")
            why = open(log).read().strip().splitlines()[-1] if os.path.exists(log) else ""
            print(f"| {v} | {'refused: ' + why.replace('|', '/') if why else 'not run'} | | | | | |")
            continue
        with open(os.path.join(out, f"phase_{v}.time")) as f:
            cpu = sum(float(x) for x in f.read().split()[:2])
        ls, vm, rhmax = sol_max_v(p)
        n = min(len(vm), len(v_r))
        err = np.abs(vm[:n] - v_r[:n]).max() / v_r.max() if v_r.max() > 0 else float("nan")
        cells = [v, f"{cpu:.0f}", window(ls, vm, THRESHOLDS[0]), window(ls, vm, THRESHOLDS[1]), f"{vm.max():.3g}",
                 "0 (reference)" if v == "ref" else f"{100 * err:.1f} %", f"{rhmax:.6f}"]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
