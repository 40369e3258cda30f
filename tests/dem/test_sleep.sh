#!/usr/bin/env bash
# Sleeping resting grains must not change theta_r beyond the seed spread:
# the same seeds with and without sleeping during the fall (300 grains, dry and
# slightly wet), mean
# difference <= the larger seed standard deviation; sleeping must also skip work.
set -u
saren=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
for V in 0 2e-19; do
  common="grains.count=300 run.seeds=4 bridge.volume=$V"
  "$saren" repose $common sleep.speed=0 run.output="$tmp/a.nc" > "$tmp/a.log" 2>&1
  "$saren" repose $common sleep.speed=0.01 sleep.time=1 run.output="$tmp/b.nc" > "$tmp/b.log" 2>&1
  read -r ma sa < <(sed -n 's/^theta_r = \([-0-9.nan]*\) +- \([0-9.]*\) deg.*/\1 \2/p' "$tmp/a.log")
  read -r mb sb < <(sed -n 's/^theta_r = \([-0-9.nan]*\) +- \([0-9.]*\) deg.*/\1 \2/p' "$tmp/b.log")
  slept=$(sed -n 's/.*fall: [0-9]*% of grain-steps on resting grains, \([0-9]*\)% slept/\1/p' "$tmp/b.log" | head -1)
  verdict=$(awk -v ma="$ma" -v mb="$mb" -v sa="$sa" -v sb="$sb" 'BEGIN { d = ma - mb; if (d < 0) d = -d; s = (sa > sb) ? sa : sb; print (ma == ma + 0 && d <= s) ? "ok" : "bad"; print d, s }')
  if [ "$(echo "$verdict" | head -1)" = ok ]; then
    pass=$((pass + 1)); echo "ok   V=$V: no sleep $ma +- $sa, sleep $mb +- $sb deg (|diff|, spread: $(echo "$verdict" | tail -1))"
  else
    fail=$((fail + 1)); echo "FAIL V=$V: no sleep $ma +- $sa, sleep $mb +- $sb deg (|diff|, spread: $(echo "$verdict" | tail -1))"
  fi
  if [ -n "$slept" ] && [ "$slept" -gt 5 ]; then pass=$((pass + 1)); echo "ok   V=$V: sleeping skipped $slept% of the fall's grain-steps"
  else fail=$((fail + 1)); echo "FAIL V=$V: sleeping skipped '${slept}'% of the fall's grain-steps"; fi
done
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
