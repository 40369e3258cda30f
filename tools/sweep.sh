#!/usr/bin/env bash
# Resumable sweep driver: tools/sweep.sh POINTS_FILE [SAREN_BINARY]
# POINTS_FILE has one point per line: "<name> <key=value> <key=value> ..."
# (lines starting with # are skipped). Each point runs `saren repose` with its
# overrides, writing runs/out/sweep/<name>.nc and runs/out/sweep/<name>.log.
# A point whose log ends with "wrote ..." is done and skipped, so the sweep can
# be stopped and restarted (across sessions). Collect results with
# tools/collect.py.
set -u
points=$1
saren=${2:-build/saren}
out=runs/out/sweep
mkdir -p "$out"
while read -r name args; do
  [ -z "$name" ] && continue
  case "$name" in \#*) continue ;; esac
  log="$out/$name.log"
  if [ -f "$log" ] && grep -q '^wrote ' "$log"; then continue; fi
  echo "$(date -u +%H:%M:%S) $name $args" >&2
  # shellcheck disable=SC2086
  "$saren" repose $args run.output="$out/$name.nc" > "$log.tmp" 2>&1 && mv "$log.tmp" "$log" || {
    mv "$log.tmp" "$log.failed"; echo "point $name failed (see $log.failed)" >&2; }
done < "$points"
# collect what is done into docs/data/<points name>.csv
base=$(basename "$points"); base=${base%.*}
python3 "$(dirname "$0")/collect.py" "$points" "docs/data/$base.csv"
