#!/usr/bin/env bash
# saren repose end to end on a small pile: determinism with 1 and 2 threads,
# CF check of the output, and bad input (one clear line, non-zero exit, no file).
set -u
saren=$1
cf=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
bad() { fail=$((fail + 1)); echo "FAIL $*"; }

small="grains.count=150 run.seeds=2 run.save_grains=true"
"$saren" repose $small run.threads=1 run.output="$tmp/a.nc" > "$tmp/a.log" 2>&1 || bad "repose run 1 failed: $(tail -1 "$tmp/a.log")"
"$saren" repose $small run.threads=2 run.output="$tmp/b.nc" > "$tmp/b.log" 2>&1 || bad "repose run 2 failed"
ta=$(ncdump -p 17,17 -v theta_r "$tmp/a.nc" | sed -n '/^ theta_r =/,/;/p')
tb=$(ncdump -p 17,17 -v theta_r "$tmp/b.nc" | sed -n '/^ theta_r =/,/;/p')
if [ -n "$ta" ] && [ "$ta" = "$tb" ]; then ok "same seeds give bit-identical theta_r with 1 and 2 threads: $(echo $ta)"; else bad "theta_r differs: '$ta' vs '$tb'"; fi
xa=$(ncdump -p 17,17 -v x "$tmp/a.nc" | sed -n '/^ x =/,/;/p' | md5sum)
xb=$(ncdump -p 17,17 -v x "$tmp/b.nc" | sed -n '/^ x =/,/;/p' | md5sum)
[ "$xa" = "$xb" ] && ok "final grain positions bit-identical" || bad "final positions differ"
case "$ta" in *90,*90*) bad "determinism checked on piles that did not flow";; esac
grep -q '^theta_r = ' "$tmp/a.log" && ok "summary line printed" || bad "no summary line"
if [ -x "$cf" ] || [ -f "$cf" ]; then
  if bash "$cf" "$tmp/a.nc" > "$tmp/cf.log" 2>&1; then ok "cf-check passes"; else bad "cf-check: $(cat "$tmp/cf.log")"; fi
else
  bad "cf-check not found at $cf"
fi

# bad input: each gives a non-zero exit, exactly one line on stderr, no output file
check_bad() {
  local what=$1; shift
  rm -f "$tmp/out.nc"
  "$saren" repose "$@" run.output="$tmp/out.nc" > "$tmp/o.log" 2> "$tmp/e.log"
  local rc=$? lines
  lines=$(wc -l < "$tmp/e.log")
  if [ $rc -ne 0 ] && [ "$lines" -eq 1 ] && [ ! -e "$tmp/out.nc" ] && ! ls "$tmp"/out.nc.tmp* > /dev/null 2>&1; then
    ok "$what: exit $rc, '$(cat "$tmp/e.log")'"
  else
    bad "$what: exit $rc, $lines lines: $(cat "$tmp/e.log")"
  fi
}
printf '[grains]\ncount = 100\n[bridge]\nvolume = 2e-18\nvolumee = 3\n' > "$tmp/unknown.ini"
printf '[grains]\ncount = many\n' > "$tmp/malformed.ini"
printf '[grains\ncount = 10\n' > "$tmp/syntax.ini"
printf '[grains]\nmean_diameter = -250e-6\n' > "$tmp/negative.ini"
check_bad "unknown key" "$tmp/unknown.ini"
check_bad "malformed value" "$tmp/malformed.ini"
check_bad "malformed line" "$tmp/syntax.ini"
check_bad "negative diameter" "$tmp/negative.ini"
check_bad "missing file" "$tmp/nope.ini"
check_bad "NaN override" bridge.volume=nan
check_bad "V outside the Willett range" bridge.volume=1e-12
check_bad "unknown override key" contact.kk=3
check_bad "spread larger than mean" grains.diameter_spread=300e-6
grep -q "bridge.volume" "$tmp/e.log" 2>/dev/null || true
"$saren" repose bridge.volume=1e-12 run.output="$tmp/out.nc" 2>&1 | grep -q "bridge.volume.*Willett" && ok "Willett message names the key" || bad "Willett message lacks key"
"$saren" repose --help | grep -q "bridge.volume" && ok "--help lists keys" || bad "--help"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
