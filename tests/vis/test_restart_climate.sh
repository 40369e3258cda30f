#!/usr/bin/env bash
# Restart files of saren climate and DEM-mode saren season: a run split in two
# (or three) equals the run in one, bit for bit on every output variable
# (ncdump -p 17,17 of the data), whether it is split at a SIGTERM (exit 143,
# one line naming the state file) or resumed from the last periodic state
# file; the printed report (solver counters, Ls windows) is the same too. A
# restart file of another config, command or checkpoint interval, a missing
# records file, and restart keys in a table-mode season are refused in one
# line naming the key, and nothing is written; so is a file of another build.
# usage: test_restart_climate.sh SAREN MAKE_TABLE SRCDIR PYTHON3
set -u
saren=$1; mk=$2; src=$3; py=$4
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
cd "$src"
pass=0 fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
bad() { fail=$((fail + 1)); echo "FAIL $*"; }
sig() { ncdump -p 17,17 "$1" | sed -n '/^data/,$p' | md5sum | cut -c1-32; }
# a run stopped by SIGTERM once it has written its first periodic state file (then at
# least one checkpoint is still ahead of it, whatever the machine's speed; at most $2 s
# are waited for that file; with wait_for=restart_records.nc: its first checkpoint in
# the output years): exit 143, one line naming its state file
wait_for=restart.nc
term() { # out_stem max_seconds args...
  local stem=$1 t=$2; shift 2
  rm -f "$d/$stem.restart.nc" "$d/$stem.restart_records.nc"
  "$saren" "$@" run.output="$d/$stem.nc" > "$d/$stem.log" 2> "$d/$stem.err" &
  local pid=$! i
  for i in $(seq 1 "$(awk -v t="$t" 'BEGIN { print int(t * 100) + 100 }')"); do
    [ -e "$d/$stem.$wait_for" ] && break
    kill -0 $pid 2> /dev/null || break
    sleep 0.01
  done
  kill -TERM $pid 2> /dev/null
  wait $pid; local rc=$?
  grep -v ': warning: ' "$d/$stem.err" > "$d/$stem.err1" # a spin-up that ends in this piece warns
  if [ $rc -eq 143 ] && [ "$(wc -l < "$d/$stem.err1")" -eq 1 ] && grep -q "stopped by SIGTERM at .*$stem.restart.nc" "$d/$stem.err1" &&
     [ ! -e "$d/$stem.nc" ]; then
    ok "SIGTERM after the first state file: exit 143, one line, no result file: $(cut -c1-110 "$d/$stem.err1")"
    return 0
  fi
  bad "SIGTERM after the first state file: rc $rc (0: finished before the signal), stderr: $(cat "$d/$stem.err")"
  return 1
}

# ---- saren climate: sol-mean forcing, a salt that deliquesces (phase switches), 12 layers
clim="climate climate/palikir.ini run.forcing=sol-mean run.layers=12 run.spinup_max=1 salt.drh1=0.08 salt.drh2=0.08
      salt.erh=0.02 salt.eutectic=198 run.restart_every=20 --quiet"
"$saren" $clim run.output="$d/c.nc" > "$d/c.log" 2>&1 || bad "climate in one failed: $(tail -1 "$d/c.log")"
full=$(sig "$d/c.nc")
sw=$(sed -n 's/.* \([0-9]*\) phase switches$/\1/p' "$d/c.log")
[ -n "$sw" ] && [ "$sw" -gt 0 ] && ok "the climate run switches phases ($sw switches in the output year)" || bad "no phase switches"
[ -f "$d/c.restart.nc" ] && [ -f "$d/c.restart_records.nc" ] && ok "c.restart.nc and c.restart_records.nc written" ||
  bad "no state or records file"
"$saren" $clim run.restart="$d/c.restart.nc" run.output="$d/c2.nc" > "$d/c2.log" 2>&1 || bad "resume failed: $(tail -1 "$d/c2.log")"
[ "$(sig "$d/c2.nc")" = "$full" ] && ok "climate resumed from the last periodic state: bit-identical" ||
  bad "climate resumed from the periodic state differs"
# three pieces: SIGTERM, resume, SIGTERM again, resume to the end
if term ta 1.5 $clim && wait_for=restart_records.nc term tb 5 $clim run.restart="$d/ta.restart.nc"; then
  "$saren" $clim run.restart="$d/tb.restart.nc" run.output="$d/tc.nc" > "$d/tc.log" 2>&1 || bad "last piece failed: $(tail -1 "$d/tc.log")"
  [ "$(sig "$d/tc.nc")" = "$full" ] && ok "climate in three pieces: bit-identical to the run in one" ||
    bad "climate in three pieces differs"
  diff <(grep -v "wrote\|restart state\|warning" "$d/c.log") <(grep -v "wrote\|restart state\|warning" "$d/tc.log") > /dev/null &&
    ok "the same report (ranges, Ls windows, solver counters)" || bad "the report differs"
fi
# a stop in the spin-up, where the column has run up liquid time (liquid_hours are differences
# of it): checkpoints every 300 sols, SIGTERM after the first (sol 300) stops at sol 600, before
# the output year starts at sol 669; resumed to the end it equals the run in one
sp="${clim/run.restart_every=20/run.restart_every=300}"
"$saren" $sp run.output="$d/u.nc" > "$d/u.log" 2>&1 || bad "climate with 300-sol checkpoints failed: $(tail -1 "$d/u.log")"
if term ua 5 $sp && grep -q "spin-up" "$d/ua.err1"; then
  "$saren" $sp run.restart="$d/ua.restart.nc" run.output="$d/ub.nc" > "$d/ub.log" 2>&1 || bad "resume failed: $(tail -1 "$d/ub.log")"
  [ "$(sig "$d/ub.nc")" = "$(sig "$d/u.nc")" ] && ok "climate stopped in the spin-up and resumed: bit-identical" ||
    bad "climate stopped in the spin-up and resumed differs"
else bad "the SIGTERM after the first 300-sol checkpoint did not stop the spin-up: $(cat "$d/ua.err")"; fi
# the checkpoints are part of the numerics: without them the run differs in the last bits only
"$saren" ${clim/run.restart_every=20/} run.output="$d/n.nc" > "$d/n.log" 2>&1
ncdump -v bridge_volume "$d/n.nc" > /dev/null && ok "a run without checkpoints runs ($(grep -o '[0-9]* steps' "$d/n.log" | head -1) against $(grep -o '[0-9]* steps' "$d/c.log" | head -1))"

refused() { # label key words... (rc in $rc, stderr in e.err)
  local label=$1 key=$2; shift 2
  local ok1=1
  [ $rc -ne 0 ] && [ "$(wc -l < "$d/e.err")" -eq 1 ] && grep -q "$key" "$d/e.err" || ok1=0
  for w in "$@"; do grep -q "$w" "$d/e.err" || ok1=0; done
  [ ! -e "$d/e.nc" ] || ok1=0
  [ $ok1 -eq 1 ] && ok "$label refused: $(cat "$d/e.err")" || bad "$label: rc $rc, $(cat "$d/e.err")"
}
"$saren" $clim run.rtol=1e-6 run.restart="$d/c.restart.nc" run.output="$d/e.nc" > /dev/null 2> "$d/e.err"; rc=$?
refused "climate: another config" "key 'run.restart'" "config hash"
"$saren" ${clim/run.restart_every=20/run.restart_every=30} run.restart="$d/c.restart.nc" run.output="$d/e.nc" > /dev/null 2> "$d/e.err"; rc=$?
refused "climate: another checkpoint interval" "key 'run.restart_every'" "part of the numerics"
cp "$d/c.restart.nc" "$d/v.restart.nc"
"$py" -c "import netCDF4; d = netCDF4.Dataset('$d/v.restart.nc', 'a'); d.saren_version = '0.0.0 (git 0000000)'; d.close()"
"$saren" $clim run.restart="$d/v.restart.nc" run.output="$d/e.nc" > /dev/null 2> "$d/e.err"; rc=$?
refused "climate: another build" "key 'run.restart'" "0.0.0" "same build"
mv "$d/tb.restart_records.nc" "$d/x.nc"
"$saren" $clim run.restart="$d/tb.restart.nc" run.output="$d/e.nc" > /dev/null 2> "$d/e.err"; rc=$?
if grep -q "output years" "$d/tb.err"; then refused "climate: a missing records file" "key 'run.restart'" "records file"
else bad "the second SIGTERM fell in the spin-up: no records file to miss"; fi

# ---- saren season, DEM mode: a tiny strip over the synthetic ramp, and over the climate
"$mk" "$d/table.nc" || { echo "FAIL make_table"; exit 1; }
ramp="season runs/season_ramp_dem.ini calibration.table=$d/table.nc dem.grains=30 season.sols=100 coupling.v_frac=0.2
      season.start_ls=215 run.restart_every=1 --quiet"
"$saren" $ramp run.output="$d/s.nc" > "$d/s.log" 2>&1 || bad "season in one failed: $(tail -1 "$d/s.log")"
sfull=$(sig "$d/s.nc")
grep -q "^flows: [1-9]" "$d/s.log" && ok "the DEM season has flows ($(grep '^flows' "$d/s.log"))" || bad "no flows"
"$saren" ${ramp/run.restart_every=1/} run.output="$d/s0.nc" > /dev/null 2>&1
[ "$(sig "$d/s0.nc")" = "$sfull" ] && ok "DEM season: writing state files changes nothing (ramp: no climate)" ||
  bad "state files changed the DEM season"
"$saren" $ramp run.restart="$d/s.restart.nc" run.output="$d/s2.nc" > "$d/s2.log" 2>&1 || bad "season resume failed"
[ "$(sig "$d/s2.nc")" = "$sfull" ] && ok "DEM season resumed from the last periodic state: bit-identical" ||
  bad "DEM season resumed from the periodic state differs"
if term sa 1.5 $ramp; then
  "$saren" $ramp run.restart="$d/sa.restart.nc" run.output="$d/sb.nc" > "$d/sb.log" 2>&1 || bad "resume after SIGTERM failed"
  [ "$(sig "$d/sb.nc")" = "$sfull" ] && ok "DEM season resumed after SIGTERM: bit-identical to the run in one" ||
    bad "DEM season resumed after SIGTERM differs"
fi
pclim="season runs/season_palikir_dem.ini calibration.table=$d/table.nc dem.grains=30 season.sols=40 climate.spinup_years=0
       climate.forcing=sol-mean climate.layers=12 season.start_ls=10 run.restart_every=5 --quiet"
"$saren" $pclim run.output="$d/p.nc" > "$d/p.log" 2>&1 || bad "climate-driven DEM season failed: $(tail -1 "$d/p.log")"
if term pa 1 $pclim; then
  "$saren" $pclim run.restart="$d/pa.restart.nc" run.output="$d/pb.nc" > "$d/pb.log" 2>&1 || bad "resume failed"
  [ "$(sig "$d/pb.nc")" = "$(sig "$d/p.nc")" ] && ok "climate-driven DEM season resumed after SIGTERM: bit-identical" ||
    bad "climate-driven DEM season resumed after SIGTERM differs"
fi
"$saren" ${ramp/season_ramp_dem.ini/season_ramp.ini} slope.model=table run.output="$d/e.nc" > /dev/null 2> "$d/e.err"; rc=$?
refused "a table-mode season with run.restart_every" "key 'run.restart_every'" "slope.model = dem"
"$saren" $ramp run.restart="$d/c.restart.nc" run.output="$d/e.nc" > /dev/null 2> "$d/e.err"; rc=$?
refused "a climate state file given to season" "key 'run.restart'" "saren climate"
"$saren" $ramp dem.grains=31 run.restart="$d/s.restart.nc" run.output="$d/e.nc" > /dev/null 2> "$d/e.err"; rc=$?
refused "season: another config" "key 'run.restart'" "config hash"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
