#!/usr/bin/env bash
# Which phases a scene needs, and what dropping each costs in error
# (docs/regolith-water.md, "Phases per scene"). The scene: the Palikir season at
# its sensitive depth (3 cm), whose V comes from the ice-bonded contacts
# (bridge.source = ice: the only source that wets there, docs/sites-by-source.md).
# The reference is the column with every phase (pore ice in equilibrium,
# adsorbed water, CO2 frost) on 32 layers to 1 m, diurnal forcing; each variant
# drops or simplifies one thing. Each run: two spin-up years, one output year.
# Resumable: a variant whose file exists is not run again. Then
# tools/phase_cost.py OUTDIR prints the table (CPU, V windows at 3 cm, error).
# usage: tools/phase_cost.sh OUTDIR
set -euo pipefail
cd "$(dirname "$0")/.."
saren=${SAREN:-build/saren}
[ $# -eq 1 ] && [ -d "$1" ] || { echo "usage: tools/phase_cost.sh OUTDIR (an existing folder)" >&2; exit 2; }
out=$1
ref="ice.pore_ice=1 adsorption.enabled=1 frost.co2=1 bridge.source=ice run.spinup_max=2"
declare -A variant=(
  [ref]=""
  [no_adsorption]="adsorption.enabled=0"
  [no_co2_frost]="frost.co2=0"
  [kinetic_ice]="ice.exchange=kinetic"
  [shallow_30cm]="run.depth=0.3 run.layers=24"
  [sol_mean]="run.forcing=sol-mean"
  [rtol_1e-6]="run.rtol=1e-6"
  [rtol_1e-5]="run.rtol=1e-5"
  [rtol_1e-4]="run.rtol=1e-4"
  [grid_48]="run.layers=48 run.dz_top=5e-4"
  [grid_24]="run.layers=24 run.dz_top=2e-3"
)
for v in ref no_adsorption no_co2_frost kinetic_ice shallow_30cm sol_mean rtol_1e-6 rtol_1e-5 rtol_1e-4 grid_48 grid_24; do
  f="$out/phase_$v.nc"
  [ -s "$f" ] && continue
  echo "phase_cost: $v" >&2
  # shellcheck disable=SC2086
  /usr/bin/time -f "%U %S" -o "$out/phase_$v.time" "$saren" climate climate/palikir.ini $ref ${variant[$v]} \
    run.output="$f" --quiet > "$out/phase_$v.log" 2>&1 || echo "phase_cost.sh: $v failed: $(tail -1 "$out/phase_$v.log")" >&2
done
