#!/bin/bash
# mpirun -n 2 tidalfrag sweep: four Figure-3b-like scenes spread over two ranks.
#   sweep_mpi.sh MPIRUN TIDALFRAG SOURCE_DIR
set -euo pipefail
mpirun=$1; tf=$2; src=$3
dir=$(mktemp -d /tmp/tidalfrag_mpi.XXXX)
trap 'rm -rf "$dir"' EXIT
source "$(dirname "$0")/sweep_fixture.sh"
make_sweep "$src" "$dir"
extra=""
[ "$(id -u)" -eq 0 ] && extra="--allow-run-as-root"
"$mpirun" $extra --oversubscribe -n 2 "$tf" -q sweep "$dir/sweep.yaml" > "$dir/log.txt" 2>&1 || { cat "$dir/log.txt"; exit 1; }
cat "$dir/log.txt"
n=$(ls "$dir"/out/*/thermal.h5 | wc -l)
[ "$n" -eq 4 ] || { echo "FAIL: expected 4 thermal.h5, found $n"; exit 1; }
grep -q "2 rank(s)" "$dir/log.txt" || { echo "FAIL: sweep did not see 2 ranks"; exit 1; }
# Every point's lines name the rank that ran it.
for r in 0 1; do
  grep -q "^\[rank $r/2\] == " "$dir/log.txt" || { echo "FAIL: no point's lines name rank $r"; exit 1; }
done
grep "^== \|^  [a-z]*: ran" "$dir/log.txt" && { echo "FAIL: lines without their rank"; exit 1; }
echo "sweep under mpirun -n 2: ok"
