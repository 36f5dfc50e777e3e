#!/bin/bash
# run --dry-run and sweep --dry-run on a fresh output directory: an input that an
# earlier stage of the same plan would write is not missing; nothing is computed.
#   dry_run.sh TIDALFRAG SOURCE_DIR
set -uo pipefail
# Output is matched with here-strings, never `echo "$out" | grep -q`: under pipefail the
# echo can die of SIGPIPE once grep has found its match and exited.
tf=$1; src=$2
dir=$(mktemp -d /tmp/tidalfrag_dry.XXXX)
trap 'rm -rf "$dir"' EXIT
out=$("$tf" run "$src/configs/quickstart.yaml" --out "$dir/fresh" --dry-run 2>&1); rc=$?
echo "$out"
[ $rc -eq 0 ] || { echo "FAIL: run --dry-run on a fresh directory exited $rc"; exit 1; }
# Every stage the program lists (quickstart names them all).
stages=$("$tf" stages --json | /usr/bin/python3 -c 'import json, sys; print(" ".join(s["name"] for s in json.load(sys.stdin)))')
[ -n "$stages" ] || { echo "FAIL: tidalfrag stages --json listed no stage"; exit 1; }
for stage in $stages; do
  grep -q "^  $stage: would run" <<< "$out" || { echo "FAIL: no 'would run' for $stage"; exit 1; }
done
ls "$dir/fresh"/*.h5 > /dev/null 2>&1 && { echo "FAIL: a dry run wrote an artifact"; exit 1; }
cat > "$dir/sweep.yaml" <<YAML
base: $src/configs/tiny_flyby.yaml
output_dir: $dir/sweep
grid:
  seed: [1, 2]
YAML
out=$("$tf" sweep "$dir/sweep.yaml" --dry-run 2>&1); rc=$?
echo "$out"
[ $rc -eq 0 ] || { echo "FAIL: sweep --dry-run exited $rc"; exit 1; }
[ "$(echo "$out" | grep -c '^  flyby: would run')" -eq 2 ] || { echo "FAIL: expected two flyby 'would run' lines"; exit 1; }
# --only still needs its inputs on disk: that is an error, exit 2, also when dry.
"$tf" run "$src/configs/quickstart.yaml" --out "$dir/fresh2" --only flyby --dry-run > "$dir/only.txt" 2>&1; rc=$?
[ $rc -eq 2 ] || { cat "$dir/only.txt"; echo "FAIL: --only flyby --dry-run without aggregate.h5 exited $rc, expected 2"; exit 1; }
echo "dry runs: ok"
