#!/bin/bash
# tidalfrag sweep --part K/N (a job-array task): runs scenes K, K+N, ...; a bad part is exit 2.
#   sweep_part.sh TIDALFRAG SOURCE_DIR
set -uo pipefail
tf=$1; src=$2
dir=$(mktemp -d /tmp/tidalfrag_part.XXXX)
trap 'rm -rf "$dir"' EXIT
source "$(dirname "$0")/sweep_fixture.sh"
make_sweep "$src" "$dir"
out=$("$tf" sweep "$dir/sweep.yaml" --part 0/3 --dry-run 2>&1); rc=$?
echo "$out"
[ $rc -eq 0 ] || { echo "FAIL: --part 0/3 exited $rc"; exit 1; }
grep -q "4 scenes, part 0/3: 2 of them" <<< "$out" || { echo "FAIL: part 0/3 should hold 2 of 4 scenes"; exit 1; }
n=$(echo "$out" | grep -c '^== ')
[ "$n" -eq 2 ] || { echo "FAIL: part 0/3 planned $n scenes, expected 2 (scenes 0 and 3)"; exit 1; }
for bad in 3/3 -1/2 1/0 x/2 1/2x 12; do
  "$tf" sweep "$dir/sweep.yaml" --part "$bad" --dry-run > "$dir/bad.txt" 2>&1; rc=$?
  [ $rc -eq 2 ] || { cat "$dir/bad.txt"; echo "FAIL: --part $bad exited $rc, expected 2"; exit 1; }
  grep -q -- "--part must be K/N" "$dir/bad.txt" || { cat "$dir/bad.txt"; echo "FAIL: no explanation for --part $bad"; exit 1; }
done
echo "sweep --part: ok"
