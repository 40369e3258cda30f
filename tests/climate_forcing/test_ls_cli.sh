#!/bin/bash
# saren ls from the command line: a published Ls, the longitude option,
# --help, and malformed input refused with exit != 0 and one stderr line.
exe="$1"
fail=0; pass=0
ok()  { echo "ok   $*"; pass=$((pass+1)); }
bad() { echo "FAIL $*"; fail=$((fail+1)); }

out=$("$exe" ls 2015-02-09 2>&1); rc=$?
ls=$(echo "$out" | awk '$1=="Ls"{print $2}')
if [ $rc -eq 0 ] && awk -v x="$ls" 'BEGIN{exit !(x>287.8 && x<288.4)}'; then ok "saren ls 2015-02-09: Ls $ls (HiRISE caption 288.1)"; else bad "saren ls 2015-02-09: rc $rc, Ls '$ls'"; fi
my=$(echo "$out" | awk '$1=="mars_year"{print $2}')
[ "$my" = 32 ] && ok "2015-02-09 is MY32" || bad "mars year '$my' (expected 32)"

# longitude: 90E is 6 h ahead of 0E
l0=$("$exe" ls 2015-02-09T12:00:00Z | awk '$1=="lmst"{print $3}' | tr -d '()')
l90=$("$exe" ls 2015-02-09T12:00:00Z longitude=90 | awk '$1=="lmst"{print $3}' | tr -d '()')
if awk -v a="$l0" -v b="$l90" 'BEGIN{d=b-a; if(d<0)d+=24; exit !(d>5.9999 && d<6.0001)}'; then ok "longitude=90: LMST $l90 h = $l0 h + 6 h"; else bad "longitude=90: LMST $l90 vs $l0"; fi
l90b=$("$exe" ls 2015-02-09T12:00:00Z site.longitude=90 | awk '$1=="lmst"{print $3}' | tr -d '()')
[ "$l90b" = "$l90" ] && ok "site.longitude=90 accepted" || bad "site.longitude=90: '$l90b'"

"$exe" ls --help | grep -q "usage: saren ls DATE" && ok "--help prints usage" || bad "--help"

refuse() {  # args...: expect rc != 0 and exactly one stderr line starting "saren ls:"
  err=$("$exe" "$@" 2>&1 >/dev/null); rc=$?
  n=$(printf '%s\n' "$err" | wc -l)
  if [ $rc -ne 0 ] && [ "$n" -eq 1 ] && [[ "$err" == "saren ls: "* ]]; then ok "refused ($*): $err"; else bad "($*): rc $rc, $n lines: $err"; fi
}
refuse ls 2015-02-30
refuse ls 2015/02/09
refuse ls 2015-02-09T12:00+02:00
refuse ls 2015-02-09 longitude=abc
refuse ls 2015-02-09 longitude=500
refuse ls 2015-02-09 height=3
refuse ls
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
