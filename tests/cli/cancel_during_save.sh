#!/usr/bin/env bash
# Ctrl-C while `octaray build` saves its tree: exit 130, no file, no
# temporary. The save has begun once its temporary exists; a depth-11
# sphere (about 145 MB) then takes a good part of a second to sum and write,
# hundreds of times the 1 ms this script polls at.
#   cancel_during_save.sh OCTARAY DIR
set -u
octaray=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir"
"$octaray" build sphere --depth 11 --threads 2 -o "$dir/big.svo" > "$dir/out.txt" 2>&1 &
pid=$!
saving=0
for ((i = 0; i < 300000; ++i)); do
  if compgen -G "$dir/big.tmp*" > /dev/null; then saving=1; break; fi
  kill -0 "$pid" 2> /dev/null || break
  sleep 0.001
done
kill -INT "$pid" 2> /dev/null
wait "$pid"
rc=$?
cat "$dir/out.txt"
fail() { echo "FAIL: $*"; exit 1; }
[ "$saving" = 1 ] || fail "the save never began (the build ended first, exit $rc)"
[ "$rc" = 130 ] || fail "exit $rc, expected 130"
grep -q "cancelled" "$dir/out.txt" || fail "no 'cancelled' message"
[ ! -e "$dir/big.svo" ] || fail "big.svo was written"
! compgen -G "$dir/big.tmp*" > /dev/null || fail "a temporary was left: $(ls "$dir")"
echo "cancelled during the save: exit 130, nothing written"
