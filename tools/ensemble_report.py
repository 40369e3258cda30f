#!/usr/bin/python3
"""Report on a `saren ensemble` file (docs/ensemble.md).

    tools/ensemble_report.py runs/out/ensemble_palikir.nc [--plots DIR]

Prints, per site: members, failures, the fraction with any RSL, the fraction
reproducing the site's observed windows, the distribution of onset, stop and
fade Ls and of the pulse count (the prediction for a site without
observations); the fraction reproducing every observed site together; the
accepted region (each input's range over the members that reproduce every
observed site); and the global sensitivity of onset Ls and of "any RSL at all"
to each input.

Sensitivity method: first-order Sobol indices S1_i = Var(E[Y | X_i]) / Var(Y)
estimated from the given sample by binning X_i into equal-count classes (the
correlation ratio; Plischke, Borgonovo & Smith 2013, Eur. J. Oper. Res. 226,
536-550, doi:10.1016/j.ejor.2012.11.047), so any sample (Sobol, Latin
hypercube) serves, with no Saltelli design. Spearman rank correlations are
printed beside them. Onset Ls is unwrapped around its circular mean first.
"""
import argparse
import math
import shlex
import sys

import numpy as np


def first_order_indices(x, y, bins=None):
    """S1 of y to each column of x (n x d) by equal-count binning of x_i."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    n, d = x.shape
    vy = y.var()
    if n < 20 or vy == 0:  # too few members for a conditional variance
        return np.full(d, np.nan)
    if bins is None:
        bins = max(2, min(50, int(round(math.sqrt(n) / 2))))
    s = np.empty(d)
    for i in range(d):
        order = np.argsort(x[:, i], kind="stable")
        groups = np.array_split(y[order], bins)
        means = np.array([g.mean() for g in groups if len(g)])
        sizes = np.array([len(g) for g in groups if len(g)])
        s[i] = np.sum(sizes * (means - y.mean()) ** 2) / n / vy
    return s


def spearman(x, y):
    def ranks(v):  # ties get their mean rank, so a constant output has no correlation
        v = np.asarray(v, float)
        r = np.empty(len(v))
        r[np.argsort(v, kind="stable")] = np.arange(len(v))
        _, inv = np.unique(v, return_inverse=True)
        return (np.bincount(inv, weights=r) / np.bincount(inv))[inv]
    ry = ranks(y)
    out = []
    for i in range(x.shape[1]):
        rx = ranks(x[:, i])
        if rx.std() == 0 or ry.std() == 0:
            out.append(np.nan)
        else:
            out.append(float(np.corrcoef(rx, ry)[0, 1]))
    return np.array(out)


def unwrap_ls(ls):
    """Ls [deg] unwrapped around its circular mean (so a season across Ls 0 stays together)."""
    a = np.radians(ls)
    m = math.degrees(math.atan2(np.sin(a).mean(), np.cos(a).mean()))
    return m + (ls - m + 180.0) % 360.0 - 180.0


def read_obs(d, s):
    """The observed windows of site s as the file records them (obs_* variables)."""
    if d.getncattr("observations").split("; ")[s] == "none":
        return None
    obs = {}
    for k in ("onset", "stop", "fade"):
        ls, sd = float(d[f"obs_{k}_ls"][s]), float(d[f"obs_{k}_sd"][s])
        if math.isfinite(ls):
            obs[k] = (ls, sd)
    if int(d["obs_pulse_count"][s]) >= 0:
        obs["pulses"] = int(d["obs_pulse_count"][s])
    return obs


def describe(v):
    v = v[np.isfinite(v)]
    if len(v) == 0:
        return "none"
    u = unwrap_ls(v) % 360.0 if len(v) else v
    q = np.percentile(unwrap_ls(v), [5, 50, 95]) % 360.0
    return f"{len(v)} members, median Ls {q[1]:.1f} (5-95 %: {q[0]:.1f}-{q[2]:.1f})" if len(u) else "none"


def wetness(x, keys, vmax, wet0, wet1):
    """How wet the members' slopes get: the largest V at the sensitive depth over the
    coupled year (quartiles, and how many reach the 1e-19 and 1e-18 m^3 that begin
    to move theta_c, theta_r), the wet window's Ls, and the Spearman correlation of
    log10 V_max with each input: which inputs decide the wetting even where no member
    flows."""
    if len(vmax) == 0:
        return
    q = np.percentile(vmax, [0, 25, 50, 75, 100])
    print(f"  largest V at the member's depth [m^3]: min {q[0]:.3g}, quartiles {q[1]:.3g} {q[2]:.3g} {q[3]:.3g}, max {q[4]:.3g}; "
          f">= 1e-19 in {(vmax >= 1e-19).sum()}, >= 1e-18 in {(vmax >= 1e-18).sum()} of {len(vmax)}")
    w = np.isfinite(wet0) & np.isfinite(wet1)
    if w.any():
        print(f"  wet window (V above the coupling threshold): starts Ls {describe(wet0[w])}; ends Ls {describe(wet1[w])}")
    lv = np.log10(np.maximum(vmax, 1e-30))
    if len(lv) >= 3 and lv.var() > 0:
        r = spearman(x, lv)
        order = np.argsort(-np.abs(np.nan_to_num(r)))
        print("  log10 V_max, Spearman rho: " + ", ".join(f"{keys[i]} {r[i]:+.2f}" for i in order))


def closest(obs, onset, stop, fade, npulse, ok):
    """The member closest to a site's observed windows among those with RSL: the largest
    of |modelled - observed| / sd over the observed onset, stop and fade (circular Ls
    differences; a date the member lacks counts 180 deg), the pulse count breaking ties;
    None when no member has RSL or the site has no observations. Returns (member,
    distance in sd)."""
    if not obs:
        return None
    best = None
    for m in np.nonzero(ok)[0]:
        dist = 0.0
        for k, v in (("onset", onset), ("stop", stop), ("fade", fade)):
            if k in obs and obs[k][1] > 0:
                # a date the member does not have (no stop, no fade within the season) is as far as
                # a date can be: 180 deg
                off = abs((v[m] - obs[k][0] + 180.0) % 360.0 - 180.0) if math.isfinite(v[m]) else 180.0
                dist = max(dist, off / obs[k][1])
        tie = abs(int(npulse[m]) - obs["pulses"]) if "pulses" in obs else 0
        if best is None or (dist, tie) < best[1:]:
            best = (m, dist, tie)
    return None if best is None else best[:2]


def member_season(d, m, s):
    """The `saren season` run of member m at site s: (INI text, command-line overrides).
    The INI holds every season key of the ensemble's config (run.output left to the
    user) with the site's file, observations and name; the overrides are the
    ensemble's site_overrides, then the member's inputs (site-file keys such as
    surface.albedo apply on the command line, as the ensemble applies them)."""
    recorded = dict(line.partition(" = ")[::2] for line in d.getncattr("config").splitlines() if " = " in line)
    # a NaN is a key left at its default ("not set": the config reader takes no nan)
    cfg = {k: v for k, v in recorded.items()
           if not k.startswith("ensemble.") and k != "run.output" and v.strip().lower() != "nan"}
    cfg["season.site_file"] = d.getncattr("site_files").split("; ")[s]
    obs = d.getncattr("observations").split("; ")[s]
    cfg["season.observations"] = "" if obs == "none" else obs
    cfg["season.site"] = d.getncattr("sites").split("; ")[s]
    cfg["dem.seed"] = str(int(d["member_seed"][m]))  # the member's packing, should DEM mode be asked for
    args = recorded.get("ensemble.site_overrides", "").split()
    nin = len(d.getncattr("input_keys").split())
    for i in range(nin):
        var = d[f"input_{i + 1}"]
        key = var.getncattr("key")
        val = repr(float(var[m]))
        if key.split(".")[0] in ("site", "surface", "atmosphere", "salt"):  # site-file keys (cli_is_site_key)
            args.append(f"{key}={val}")
        else:
            cfg[key] = val
    sections = {}
    for k, v in cfg.items():
        sec, _, name = k.partition(".")
        sections.setdefault(sec, []).append(f"{name} = {v}")
    ini = "".join(f"[{sec}]\n" + "\n".join(lines) + "\n" for sec, lines in sections.items())
    return ini, args


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("file")
    ap.add_argument("--plots", help="directory for PNG plots (onset per site against the observed band, sensitivity bars)")
    ap.add_argument("--member-season", nargs=3, metavar=("MEMBER", "SITE", "INI"),
                    help="write member MEMBER's season at site index SITE (0-based) as a saren season config INI "
                         "and print the command that reruns it (add slope.model=dem for its DEM-mode season)")
    a = ap.parse_args()
    import netCDF4
    d = netCDF4.Dataset(a.file)
    d.set_auto_mask(False)
    if a.member_season:
        m, s, path = int(a.member_season[0]), int(a.member_season[1]), a.member_season[2]
        nm, ns = len(d.dimensions["member"]), len(d.getncattr("sites").split("; "))
        if not (0 <= m < nm and 0 <= s < ns):
            sys.exit(f"ensemble_report.py: --member-season: member {m} or site {s} out of range ({nm} members, {ns} sites)")
        ini, args = member_season(d, m, s)
        with open(path, "w") as f:
            f.write(f"; member {m} of {a.file} at site {s} (tools/ensemble_report.py --member-season)\n" + ini)
        print("saren season " + " ".join(shlex.quote(x) for x in [path] + args))
        return
    sites = d.getncattr("sites").split("; ")
    keys = [d[f"input_{i + 1}"].getncattr("key") for i in range(len(d.getncattr("input_keys").split()))]
    x = np.stack([d[f"input_{i + 1}"][:] for i in range(len(keys))], axis=1)
    get = lambda v: np.asarray(d[v][:], float)
    onset, stop, fade, length = get("onset_ls"), get("stop_ls"), get("fade_ls"), get("max_rsl_length")
    failed, rep, npulse = np.asarray(d["failed"][:]), np.asarray(d["reproduced"][:]), np.asarray(d["pulse_count"][:])
    vmax, wet0, wet1 = get("v_max"), get("wet_start_ls"), get("wet_end_ls")
    rep_all = np.asarray(d["reproduced_all"][:])
    nm = x.shape[0]
    print(f"{a.file}: {nm} members x {len(sites)} sites; inputs: {', '.join(keys)}; sampler {d.getncattr('sampler')}")
    sens = {}
    for s, name in enumerate(sites):
        ok = failed[:, s] == 0
        anyr = ok & (length[:, s] > 0)
        obs = read_obs(d, s)
        print(f"\n{name}: {ok.sum()} runs ({(~ok).sum()} failed); any RSL in {anyr.sum()} ({100 * anyr.mean():.1f} %)")
        if obs is not None and (rep[:, s] == -1).all():
            print(f"  observed {obs}: no date with an uncertainty, nothing scored (ensemble.obs_sd gives one)")
        elif obs is not None:
            print(f"  reproduces the observed windows {obs}: {int((rep[:, s] == 1).sum())} members ({100 * (rep[:, s] == 1).mean():.1f} %)")
        else:
            print("  no observations: prediction only")
        for lab, v in (("onset", onset), ("stop", stop), ("fade", fade)):
            print(f"  {lab:5s}: {describe(v[ok, s])}")
        c = closest(obs, onset[:, s], stop[:, s], fade[:, s], npulse[:, s], anyr)
        if c is not None:
            m = c[0]
            print(f"  closest member to the observed windows: {m} ({c[1]:.2f} sd at its worst date; onset {onset[m, s]:.1f}, "
                  f"stop {stop[m, s]:.1f}, fade {fade[m, s]:.1f}, {npulse[m, s]} pulses; "
                  + ", ".join(f"{k} {x[m, i]:.4g}" for i, k in enumerate(keys)) + ")")
        counts = np.bincount(npulse[ok, s]) if ok.any() else []
        print("  pulse count: " + ", ".join(f"{k}: {c}" for k, c in enumerate(counts) if c))
        s_any = first_order_indices(x[ok], anyr[ok].astype(float))
        r_any = spearman(x[ok], anyr[ok].astype(float))
        has = ok & np.isfinite(onset[:, s])
        s_on = first_order_indices(x[has], unwrap_ls(onset[has, s])) if has.any() else np.full(len(keys), np.nan)
        r_on = spearman(x[has], unwrap_ls(onset[has, s])) if has.sum() >= 3 else np.full(len(keys), np.nan)
        sens[name] = (s_any, s_on)
        print(f"  sensitivity (S1 by binning; Spearman rho):")
        for i, k in enumerate(keys):
            print(f"    {k:28s} any RSL S1 {s_any[i]:6.3f} rho {r_any[i]:+6.3f}   onset S1 {s_on[i]:6.3f} rho {r_on[i]:+6.3f}")
        wetness(x[ok], keys, vmax[ok, s], wet0[ok, s], wet1[ok, s])
    observed = rep_all >= 0
    if observed.any():
        acc = rep_all == 1
        print(f"\nall observed sites together: {acc.sum()} of {nm} members ({100 * acc.mean():.1f} %)")
        if acc.any():
            print("accepted region (inputs over the members that reproduce every observed site):")
            for i, k in enumerate(keys):
                print(f"  {k:28s} {x[acc, i].min():.4g} .. {x[acc, i].max():.4g}")
        else:
            print("accepted region: empty (no member reproduces every observed site)")
    if a.plots:
        plots(a.plots, d, sites, onset, failed, keys, sens)


def plots(outdir, d, sites, onset, failed, keys, sens):
    import os
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(outdir, exist_ok=True)
    fig, axs = plt.subplots(len(sites), 1, figsize=(7, 2.4 * len(sites)), squeeze=False)
    for s, name in enumerate(sites):
        ax = axs[s][0]
        v = onset[(failed[:, s] == 0) & np.isfinite(onset[:, s]), s]
        ax.hist(v, bins=np.arange(0, 361, 5), color="C0", label=f"predicted onset ({len(v)} members)")
        obs = read_obs(d, s)
        if obs and "onset" in obs:
            o, sd = obs["onset"]
            ax.axvspan(o - 2 * sd, o + 2 * sd, color="C1", alpha=0.2, label="observed onset ±2σ")
            ax.axvspan(o - sd, o + sd, color="C1", alpha=0.4, label="±1σ")
        ax.set_xlim(0, 360)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("Ls [deg]")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "onset_ls.png"), dpi=120)
    fig, axs = plt.subplots(1, 2, figsize=(10, 0.4 * len(keys) * len(sites) + 2))
    h = 0.8 / max(1, len(sites))
    for j, (lab, idx) in enumerate((("any RSL at all", 0), ("onset Ls", 1))):
        for s, name in enumerate(sites):
            axs[j].barh(np.arange(len(keys)) + s * h, np.nan_to_num(sens[name][idx]), height=h, label=name)
        axs[j].set_yticks(np.arange(len(keys)) + 0.4 - h / 2)
        axs[j].set_yticklabels(keys, fontsize=7)
        axs[j].set_xlabel(f"first-order Sobol index of {lab}")
        axs[j].set_xlim(0, 1)
    axs[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "sensitivity.png"), dpi=120)
    plt.close("all")
    print(f"\nplots: {outdir}/onset_ls.png, {outdir}/sensitivity.png")


if __name__ == "__main__":
    sys.exit(main())
