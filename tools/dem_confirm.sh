#!/usr/bin/env bash
# DEM confirmation of an ensemble (docs/hypothesis.md): for each site of FILE, the
# member closest to the site's observed windows (tools/ensemble_report.py), or,
# where no member makes RSL, the wettest member (largest V at its depth), rerun
# alone as a table-mode season and as a DEM-mode season (slope.model=dem, GRAINS
# grains), each under /usr/bin/time. Resumable: a run whose output exists is not
# run again. Then prints one line per run: site, member, mode, flows, pulses (Ls,
# lengthening), onset / stop / fade Ls, longest RSL, CPU.
# usage: tools/dem_confirm.sh FILE OUTDIR [GRAINS (600)]   (SITES="0 2": only those site indices,
#        e.g. to run two at once on two cores)
set -euo pipefail
cd "$(dirname "$0")/.."
saren=${SAREN:-build/saren}
py=${PYTHON:-/usr/bin/python3}
[ $# -ge 2 ] && [ -f "$1" ] && [ -d "$2" ] || { echo "usage: tools/dem_confirm.sh FILE OUTDIR [GRAINS]" >&2; exit 2; }
file=$1; out=$2; grains=${3:-600}
nsites=$("$py" -c "import netCDF4; print(len(netCDF4.Dataset('$file').getncattr('sites').split('; ')))")
for s in ${SITES:-$(seq 0 $((nsites - 1)))}; do
  # the closest member (the report's line), else the wettest
  m=$("$py" - "$file" "$s" <<'PY'
import sys, numpy as np, netCDF4
sys.path.insert(0, "tools")
from ensemble_report import closest, read_obs
d = netCDF4.Dataset(sys.argv[1]); d.set_auto_mask(False); s = int(sys.argv[2])
g = lambda v: np.asarray(d[v][:, s], float)
ok = (np.asarray(d["failed"][:, s]) == 0)
anyr = ok & (g("max_rsl_length") > 0)
c = closest(read_obs(d, s), g("onset_ls"), g("stop_ls"), g("fade_ls"), np.asarray(d["pulse_count"][:, s]), anyr)
if c is None:
    v = np.where(ok, g("v_max"), -np.inf)
    print(int(np.argmax(v)), "wettest")
else:
    print(c[0], "closest")
PY
)
  why=${m#* }; m=${m% *}
  cmd=$("$py" tools/ensemble_report.py "$file" --member-season "$m" "$s" "$out/site${s}_m$m.ini")
  for mode in table dem; do
    o="$out/site${s}_m${m}_$mode.nc"
    extra=""; [ $mode = dem ] && extra="slope.model=dem dem.grains=$grains dem.v_cap=true"
    if [ ! -s "$o" ]; then
      echo "dem_confirm: site $s member $m ($why), $mode" >&2
      eval "/usr/bin/time -f '%U %S' -o '$out/site${s}_m${m}_$mode.time' '$saren' ${cmd#saren } $extra run.output='$o' --quiet" \
        > "$out/site${s}_m${m}_$mode.log" 2>&1 || echo "dem_confirm: site $s member $m $mode failed: $(tail -1 "$out/site${s}_m${m}_$mode.log")" >&2
    fi
    [ -s "$o" ] && "$py" - "$o" "$s" "$m" "$why" "$mode" "$out/site${s}_m${m}_$mode.time" <<'PY'
import sys, netCDF4, numpy as np
d = netCDF4.Dataset(sys.argv[1]); d.set_auto_mask(False)
cpu = sum(float(x) for x in open(sys.argv[6]).read().split()[-2:])
pl, pn = np.asarray(d["pulse_ls"][:], float), np.asarray(d["pulse_length"][:], float)
pulses = ", ".join(f"{a:.1f} (+{b:.0f} m)" for a, b in zip(pl, pn) if np.isfinite(a)) or "none"
f = lambda k: float(d.getncattr(k))
print(f"site {sys.argv[2]} ({d.getncattr('site')}), member {sys.argv[3]} ({sys.argv[4]}), {sys.argv[5]}: "
      f"flows {int(d.getncattr('flow_event_count'))}, pulses {pulses}, onset/stop/fade Ls {f('onset_ls'):.1f} / "
      f"{f('stop_ls'):.1f} / {f('fade_ls'):.1f}, longest RSL {f('max_rsl_length'):.1f} m, CPU {cpu:.1f} s")
PY
  done
done
