#!/bin/bash
# saren ensemble end to end on tiny ensembles (short sol-mean seasons, no
# spin-up: seconds): the file passes the CF check; mpirun -np 2 and -np 3 give
# the same data as one process; a run killed mid-way resumes to the same data;
# a journal of another config is refused; bad input gives one line and writes
# nothing.
# usage: ensemble_cli.sh SAREN CF_CHECK PYTHON [MPIRUN]   (PYTHON: one with netCDF4, e.g. Debian's /usr/bin/python3)
saren=$1; cf=$2; py=$3; mpirun=$4
# The sanitizer stage of tools/test.sh sets SAREN_SANITIZER_STAGE: LeakSanitizer reports
# Open MPI's own allocations (libmpi and its plugins), so mpirun is tested in the normal stage.
if [ -n "${SAREN_SANITIZER_STAGE:-}" ] && [ -n "$mpirun" ]; then
  echo "skip mpirun tests in the sanitizer stage (Open MPI's own allocations are reported as leaks)"
  mpirun=
fi
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
fail=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=$((fail+1)); fi; }
# data equality: every variable bit for bit (NaN == NaN) and every global attribute but history and config
same() {
  "$py" - "$1" "$2" <<'PY'
import sys, numpy as np, netCDF4
a, b = (netCDF4.Dataset(p) for p in sys.argv[1:3])
for x in (a, b): x.set_auto_mask(False)
ok = set(a.variables) == set(b.variables)
for v in a.variables:
    if not ok: break
    x, y = a[v][:], b[v][:]
    ok = x.shape == y.shape and x.dtype == y.dtype and x.tobytes() == y.tobytes()
    ok = ok and [(k, repr(a[v].getncattr(k))) for k in a[v].ncattrs()] == [(k, repr(b[v].getncattr(k))) for k in b[v].ncattrs()]
    if not ok: print("differs:", v)
skip = {"history", "config"}
ok = ok and [(k, repr(a.getncattr(k))) for k in a.ncattrs() if k not in skip] == [(k, repr(b.getncattr(k))) for k in b.ncattrs() if k not in skip]
sys.exit(0 if ok else 1)
PY
}
cat > "$d/tiny.ini" <<INI
[ensemble]
sites = climate/palikir.ini, climate/garni_n.ini
members = 6
sampler = lhs
seed = 3
input1 = season.depth uniform 0.01 0.05
input2 = surface.albedo uniform 0.1 0.3
input3 = salt.amount log-uniform 1e-15 1e-13
input4 = slope.h0 list 0.2 0.3
input5 = climate.v_init list 0 1e-18

[season]
sols = 15
[climate]
spinup_years = 0
forcing = sol-mean
[calibration]
table = runs/calibration/mars_250um_mur0.1.nc
INI
check "one process: runs" "'$saren' ensemble '$d/tiny.ini' ensemble.output='$d/one.nc' ensemble.threads=1 > '$d/log1' 2>&1"
check "one process: 6 members journalled" "[ \$(grep -c '^m ' '$d/one.nc.journal') = 6 ]"
check "cf-check passes" "'$cf' '$d/one.nc' > '$d/cf' 2>&1"
check "units and long_name on onset_ls; inputs recorded" "ncdump -h '$d/one.nc' | grep -q 'onset_ls:units = \"degree\"' && ncdump -h '$d/one.nc' | grep -q 'input_3:key = \"salt.amount\"'"
# two OpenMP threads = one process, bit for bit. (The race that made onset_ls
# differ in 1 of 3 CI runs was strtok(3) in the config parser's list keys, whose
# hidden position all threads share while members load their site files at once;
# now strtok_r, tested alone by test_config_threads.)
check "two OpenMP threads: runs" "'$saren' ensemble '$d/tiny.ini' ensemble.output='$d/two.nc' ensemble.threads=2 > /dev/null 2>&1"
check "two OpenMP threads: same data as one process" "same '$d/one.nc' '$d/two.nc'"
# progress off a terminal: a line per finished member on stderr when the interval is 0
# (percent, members, rate, ETA), the last at 100 %; --quiet silences them
check "progress lines on stderr off a terminal, silenced by --quiet" \
  "SAREN_PROGRESS_INTERVAL=0 '$saren' ensemble '$d/tiny.ini' ensemble.output='$d/pr.nc' ensemble.threads=1 > /dev/null 2> '$d/pr.err' &&
   [ \$(grep -c '^ensemble .*% (.*/6 members).*ETA' '$d/pr.err') -ge 5 ] && grep -q '^ensemble 100.0% (6/6 members)' '$d/pr.err' &&
   rm -f '$d/pr.nc'* && SAREN_PROGRESS_INTERVAL=0 '$saren' ensemble --quiet '$d/tiny.ini' ensemble.output='$d/pr.nc' ensemble.threads=1 > /dev/null 2> '$d/prq.err' &&
   ! grep -q '^ensemble ' '$d/prq.err'"
# ensemble.member_time_limit: a member over its CPU limit is stopped and recorded as
# failed with the reason (never dropped); a limit no member reaches changes nothing
check "time limit 1e-6 s: every member stopped, recorded failed with the reason, none dropped" \
  "'$saren' ensemble '$d/tiny.ini' ensemble.output='$d/lim.nc' ensemble.threads=1 ensemble.member_time_limit=1e-6 > /dev/null 2>&1 && [ \$(grep -c '^m ' '$d/lim.nc.journal') = 6 ] && '$py' -c \"
import sys, netCDF4, numpy as np
d = netCDF4.Dataset('$d/lim.nc'); f = np.asarray(d['failed'][:]); why = d.failures.split(chr(10))
ok = f.shape == (6, 2) and (f == 1).all() and len(why) == 12 and all('ensemble.member_time_limit' in w for w in why)
ok = ok and all(('stopped by' in w) == w.endswith(')') or 'not run' in w for w in why) and np.isnan(np.asarray(d['onset_ls'][:], float)).all()
sys.exit(0 if ok else 1)\""
check "time limit 1e6 s (not reached): same data as no limit" \
  "'$saren' ensemble '$d/tiny.ini' ensemble.output='$d/nolim.nc' ensemble.threads=1 ensemble.member_time_limit=1e6 > /dev/null 2>&1 && same '$d/one.nc' '$d/nolim.nc'"
# calibration.spread as an input: theta_c(V), theta_r(V) = monotone fit + z sd(V) per member;
# the 5-seed table is warned about in one line and in the attributes; threads still agree
spread="ensemble.input6=calibration.spread uniform -2 2"
check "calibration.spread input: one warning line (fewer than 10 seeds), recorded in the attributes" \
  "'$saren' ensemble --quiet '$d/tiny.ini' ensemble.output='$d/sp1.nc' ensemble.threads=1 '$spread' > /dev/null 2> '$d/sperr' && [ \$(wc -l < '$d/sperr') = 1 ] && grep -q 'warning:.*fewer than 10' '$d/sperr' && ncdump -h '$d/sp1.nc' | grep -q 'calibration_seeds = 4' && ncdump -h '$d/sp1.nc' | grep -q 'calibration_warning' && ncdump -h '$d/sp1.nc' | grep -q 'input_6:key = \"calibration.spread\"'"
check "calibration.spread input: two threads = one process" \
  "'$saren' ensemble '$d/tiny.ini' ensemble.output='$d/sp2.nc' ensemble.threads=2 '$spread' > /dev/null 2>&1 && same '$d/sp1.nc' '$d/sp2.nc'"
check "inputs reach the seasons: input_2 spans its range, some members flow and some do not" "'$py' -c \"
import sys, netCDF4, numpy as np
d = netCDF4.Dataset('$d/one.nc'); v = d['input_2'][:]; L = np.asarray(d['max_rsl_length'][:])
sys.exit(0 if v.min() >= 0.1 and v.max() <= 0.3 and v.max() - v.min() > 0.1 and (L > 0).any() and (L == 0).any() else 1)\""
# a member rerun alone (tools/ensemble_report.py --member-season writes its season config and
# prints the command): saren season gives that member's onset, stop, fade, length and pulses
# exactly, for a member that flows and one that does not
for want in flow dry; do
  m=$("$py" -c "
import netCDF4, numpy as np
e = netCDF4.Dataset('$d/one.nc'); e.set_auto_mask(False); L = np.asarray(e['max_rsl_length'][:, 0])
print(int(np.nonzero(L > 0 if '$want' == 'flow' else L == 0)[0][0]))")
  cmd=$("$py" tools/ensemble_report.py "$d/one.nc" --member-season "$m" 0 "$d/m$m.ini")
  check "member $m ($want) rerun by saren season: the ensemble's numbers exactly" \
    "eval \"'$saren' \${cmd#saren } run.output='$d/m$m.nc' --quiet\" > '$d/m$m.log' 2>&1 && '$py' -c \"
import math, sys, netCDF4
e, s = netCDF4.Dataset('$d/one.nc'), netCDF4.Dataset('$d/m$m.nc'); e.set_auto_mask(False)
same = lambda a, b: (math.isnan(a) and math.isnan(b)) or a == b
ok = all(same(float(e[k][$m, 0]), float(s.getncattr(k))) for k in ('onset_ls', 'stop_ls', 'fade_ls', 'max_rsl_length'))
sys.exit(0 if ok and int(e['pulse_count'][$m, 0]) == int(s.getncattr('pulse_count')) else 1)\""
done
root=""; [ "$(id -u)" = 0 ] && root="--allow-run-as-root"
# ensemble.reuse_spinup: members of one climate (only the depth and the calibration
# spread differ) share the spin-up; a reused spin-up gives the bits of the member's own
# (reuse off: every member computes it), also when the depth moves the start Ls, with
# two threads, and when a climate input (albedo) splits the members into two climates
cat > "$d/spin.ini" <<INI
[ensemble]
sites = climate/palikir.ini
members = 4
sampler = sobol
input1 = season.depth uniform 0.01 0.05
input2 = calibration.spread list -1 0 1
[season]
sols = 15
[climate]
spinup_years = 1
forcing = sol-mean
[calibration]
table = runs/calibration/mars_250um_mur0.1.nc
INI
check "reuse_spinup: 3 of 4 spin-ups reused" "'$saren' ensemble '$d/spin.ini' ensemble.output='$d/ron.nc' ensemble.threads=1 > '$d/logr1' 2>&1 && grep -q 'spin-ups reused 3, computed 1' '$d/logr1'"
check "reuse_spinup=false: none reused" "'$saren' ensemble '$d/spin.ini' ensemble.output='$d/roff.nc' ensemble.threads=1 ensemble.reuse_spinup=false > '$d/logr0' 2>&1 && ! grep -q 'spin-ups reused' '$d/logr0'"
check "reused spin-ups: same data as each member's own, bit for bit" "same '$d/ron.nc' '$d/roff.nc'"
check "reused spin-ups, two threads: same data" "'$saren' ensemble '$d/spin.ini' ensemble.output='$d/ron2.nc' ensemble.threads=2 > /dev/null 2>&1 && same '$d/roff.nc' '$d/ron2.nc'"
alb="ensemble.input3=surface.albedo list 0.1 0.3"
check "a climate input splits the cache: 2 climates, 2 reused, same data as reuse off" \
  "'$saren' ensemble '$d/spin.ini' '$alb' ensemble.output='$d/a1.nc' ensemble.threads=1 > '$d/loga' 2>&1 && grep -q 'spin-ups reused 2, computed 2' '$d/loga' && '$saren' ensemble '$d/spin.ini' '$alb' ensemble.output='$d/a0.nc' ensemble.threads=1 ensemble.reuse_spinup=false > /dev/null 2>&1 && same '$d/a1.nc' '$d/a0.nc' && ! same '$d/a1.nc' '$d/roff.nc'"
check "the reuse switch is not part of the config: a journal made with it resumes without it" \
  "cp '$d/ron.nc.journal' '$d/rj.journal' && '$saren' ensemble '$d/spin.ini' ensemble.journal='$d/rj.journal' ensemble.output='$d/rj.nc' ensemble.reuse_spinup=false > '$d/logrj' 2>&1 && grep -q '(4 already in the journal)' '$d/logrj' && same '$d/roff.nc' '$d/rj.nc'"
if [ -n "$mpirun" ]; then
  check "reused spin-ups, mpirun -np 3 (a cache per rank): same data" "'$mpirun' $root --oversubscribe -np 3 '$saren' ensemble '$d/spin.ini' ensemble.output='$d/rmpi.nc' > '$d/logrm' 2>&1 && grep -q 'rank 1: spin-ups reused' '$d/logrm' && same '$d/roff.nc' '$d/rmpi.nc'"
fi
if [ -n "$mpirun" ]; then
  for np in 2 3; do
    check "mpirun -np $np: runs with rank 0 scheduling" "'$mpirun' $root --oversubscribe -np $np '$saren' ensemble '$d/tiny.ini' ensemble.output='$d/mpi$np.nc' > '$d/logm$np' 2>&1 && grep -q 'worker ranks' '$d/logm$np'"
    check "mpirun -np $np: same data as one process" "same '$d/one.nc' '$d/mpi$np.nc'"
  done
  check "more ranks than members refused (one saren line, nothing written)" \
    "! '$mpirun' $root --oversubscribe -np 4 '$saren' ensemble '$d/tiny.ini' ensemble.members=2 ensemble.output='$d/many.nc' > '$d/logmany' 2>&1 && [ \$(grep -c '^saren ensemble: override .ensemble.members=2.: key .ensemble.members.: .*worker ranks' '$d/logmany') = 1 ] && [ ! -e '$d/many.nc' ] && [ ! -e '$d/many.nc.journal' ]"
else
  echo "skip mpirun tests: no mpirun"
fi
# kill mid-run, resume, same data as an uninterrupted run
big="ensemble.members=16 season.sols=30 ensemble.threads=1"
"$saren" ensemble "$d/tiny.ini" $big ensemble.output="$d/ref.nc" > /dev/null 2>&1
"$saren" ensemble "$d/tiny.ini" $big ensemble.output="$d/kill.nc" > /dev/null 2>&1 &
pid=$!
for i in $(seq 1 400); do
  n=$(grep -c '^m ' "$d/kill.nc.journal" 2>/dev/null || true)
  [ "${n:-0}" -ge 3 ] && break
  sleep 0.02
done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
nk=$(grep -c '^m ' "$d/kill.nc.journal")
check "killed mid-run: $nk of 16 members journalled, no output" "[ $nk -ge 1 ] && [ $nk -lt 16 ] && [ ! -e '$d/kill.nc' ]"
check "resumed: runs only the rest" "'$saren' ensemble '$d/tiny.ini' $big ensemble.output='$d/kill.nc' > '$d/logr' 2>&1 && grep -q \"(\$nk already in the journal)\" '$d/logr'"
check "resumed: same data as the uninterrupted run" "same '$d/ref.nc' '$d/kill.nc'"
if [ -n "$mpirun" ]; then
  cp "$d/kill.nc.journal" "$d/half.journal"; head -n 8 "$d/kill.nc.journal" > "$d/half.journal"
  check "resumed on 3 ranks from a 7-member journal: same data" "'$mpirun' $root --oversubscribe -np 3 '$saren' ensemble '$d/tiny.ini' $big ensemble.journal='$d/half.journal' ensemble.output='$d/half.nc' > /dev/null 2>&1 && same '$d/ref.nc' '$d/half.nc'"
fi
check "journal of another config refused with one line, nothing written" \
  "! '$saren' ensemble '$d/tiny.ini' $big season.sols=61 ensemble.journal='$d/kill.nc.journal' ensemble.output='$d/other.nc' > /dev/null 2> '$d/err' && [ \$(wc -l < '$d/err') = 1 ] && grep -q 'another config' '$d/err' && [ ! -e '$d/other.nc' ]"
cat "$d/err"
# bad input: one line naming the origin and key, nothing written
bad() { # name, expected text, overrides...
  local name=$1 want=$2; shift 2
  "$saren" ensemble "$d/tiny.ini" ensemble.output="$d/bad.nc" "$@" > /dev/null 2> "$d/err"
  local rc=$?
  check "$name: refused with one line naming '$want'" "[ $rc -ne 0 ] && [ \$(wc -l < '$d/err') = 1 ] && grep -q -- '$want' '$d/err' && [ ! -e '$d/bad.nc' ] && [ ! -e '$d/bad.nc.journal' ]"
  cat "$d/err"
}
bad "range min > max" "ensemble.input1" "ensemble.input1=season.depth uniform 0.05 0.01"
bad "unknown input key" "season.nonsense" "ensemble.input2=season.nonsense uniform 0 1"
bad "unknown ensemble key" "ensemble.foo" "ensemble.foo=1"
bad "log range touching 0" "ensemble.input3" "ensemble.input3=salt.amount log-uniform 0 1e-13"
bad "missing site file" "climate/nowhere.ini" "ensemble.sites=climate/palikir.ini climate/nowhere.ini"
bad "input outside the key's allowed range" "season.depth" "ensemble.input1=season.depth uniform 0.01 20"
bad "log range below 0" "override .ensemble.input3=salt.amount log-uniform -1 1e-13.: key .ensemble.input3." "ensemble.input3=salt.amount log-uniform -1 1e-13"
bad "empty list" "key .ensemble.input4.*empty list" "ensemble.input4=slope.h0 list"
bad "missing calibration table" "override .calibration.table=$d/none.nc.: key .calibration.table.: $d/none.nc" "calibration.table=$d/none.nc"
bad "calibration.spread outside -5..5 sd" "key .ensemble.input6.: range -9..1 of .calibration.spread." "ensemble.input6=calibration.spread uniform -9 1"
bad "negative time limit" "key .ensemble.member_time_limit." "ensemble.member_time_limit=-1"
bad "site_overrides: a season key" "key .ensemble.site_overrides.: .season.depth=0.02.: not a site-file key" "ensemble.site_overrides=season.depth=0.02"
bad "site_overrides: not key=value" "key .ensemble.site_overrides.: .salt.name.: an entry is not key=value" "ensemble.site_overrides=salt.name"
bad "site_overrides: an unknown salt" "key .ensemble.site_overrides.: .*unknown salt .MgSO4." "ensemble.site_overrides=salt.name=MgSO4"
# ensemble.site_overrides reach every member: a fixed albedo that equals a member's sampled
# one gives that member's data; the sampled input of the same key wins over the fixed one
"$saren" ensemble "$d/tiny.ini" ensemble.members=2 ensemble.output="$d/fx0.nc" > /dev/null 2>&1
a2=$("$py" -c "import netCDF4,sys; print('%.17g' % netCDF4.Dataset(sys.argv[1])['input_2'][0])" "$d/fx0.nc")
"$saren" ensemble "$d/tiny.ini" ensemble.members=2 ensemble.site_overrides="surface.albedo=0.95" ensemble.output="$d/fx1.nc" > /dev/null 2>&1
check "site_overrides: a sampled input of the same key wins (same data)" "same '$d/fx0.nc' '$d/fx1.nc'"
"$saren" ensemble "$d/tiny.ini" ensemble.members=2 ensemble.input2= ensemble.site_overrides="surface.albedo=$a2 atmosphere.mixing_height=10.8e3" \
  ensemble.output="$d/fx2.nc" > /dev/null 2>&1
"$saren" ensemble "$d/tiny.ini" ensemble.members=2 ensemble.input2= ensemble.site_overrides="surface.albedo=$a2 atmosphere.mixing_height=3e3" \
  ensemble.output="$d/fx3.nc" > /dev/null 2>&1
check "site_overrides: a fixed key reaches the members (mixing height 3 km changes the V windows)" \
  "[ -s '$d/fx2.nc' ] && [ -s '$d/fx3.nc' ] && ! same '$d/fx2.nc' '$d/fx3.nc' && ncdump -h '$d/fx3.nc' | grep -q 'site_overrides = surface.albedo'"
# a hard case: with a 1 km mixing height member 0 at Palikir made CVODE's root search ask
# for t = inf and search forever (a tangency slot at -DBL_MIN overflowed its Illinois step;
# column.c, falling); it then failed with CV_RTFUNC_FAIL, and now completes
timeout 300 "$saren" ensemble "$d/tiny.ini" ensemble.members=2 ensemble.input2= ensemble.site_overrides="surface.albedo=$a2 atmosphere.mixing_height=1e3" \
  ensemble.output="$d/fx4.nc" > /dev/null 2>&1
check "the member whose root search once asked for t = inf completes: no member failed, no hang" \
  "[ -s '$d/fx4.nc' ] && '$py' -c \"import netCDF4,sys; d=netCDF4.Dataset(sys.argv[1]); sys.exit(0 if d['failed'][:].sum() == 0 else 1)\" '$d/fx4.nc'"
echo "$fail failed"
[ $fail = 0 ]
