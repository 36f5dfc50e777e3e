#!/bin/bash
# A sweep produces a result: points that differ only in what a stage does not read
# share that stage's artifact (linked from the point that made it, not recomputed);
# sweep_table.csv and .h5 hold a row per point with the grid's full key paths and each
# point's headline figures; a point not run yet says so; `report` on the sweep folder
# draws the table; `info` reads it.
#   sweep_table.sh TIDALFRAG SOURCE_DIR
set -euo pipefail
tf=$(realpath "$1")
source "$(dirname "$0")/shell_test_lib.sh" sweeptable

# The aggregate does not depend on the orbit (its cache key ignores star and orbit):
# both points need the same 60-sphere pile.
tiny_pile_scene "$dir/base.yaml" pile "$dir/unused"
cat > "$dir/sweep.yaml" <<YAML
base: base.yaml
output_dir: $dir/out
grid:
  orbit.periastron_distance: [3.5e8 m, 6e8 m]
YAML
p1="$dir/out/pile__orbit.periastron_distance=3.5e8_m"
p2="$dir/out/pile__orbit.periastron_distance=6e8_m"

# --part 0/2 runs the first point only: the table lists the second as missing.
out=$("$tf" sweep "$dir/sweep.yaml" --part 0/2 2>&1) || fail "part 0/2: $out"
grep -q "aggregate: ran" <<< "$out" || fail "part 0/2 should run the first point: $out"
csv="$dir/out/sweep_table.csv"
[ -f "$csv" ] && [ -f "$dir/out/sweep_table.h5" ] || fail "no sweep_table.csv/.h5 after the sweep: $(ls "$dir/out")"
head -1 "$csv" | grep -q "^point,status,orbit.periastron_distance,aggregate.particles \[1\]," || fail "header: $(head -1 "$csv")"
grep -q "^pile__orbit.periastron_distance=6e8_m,missing: aggregate,6e8 m," "$csv" || fail "point 2 not missing: $(cat "$csv")"

# The whole sweep: the second point takes the first's pile, by hard link.
out=$("$tf" sweep "$dir/sweep.yaml" 2>&1) || fail "sweep: $out"
grep -q "aggregate: reused" <<< "$out" || fail "the first point should be reused: $out"
grep -q "aggregate: shared" <<< "$out" || fail "the second point should share the first's pile: $out"
[ "$(stat -c %i "$p1/aggregate.h5")" = "$(stat -c %i "$p2/aggregate.h5")" ] || fail "the shared pile is not the same file"
[ "$(grep -c ',complete,' "$csv")" -eq 2 ] || fail "two complete rows expected: $(cat "$csv")"
grep -q "^pile__orbit.periastron_distance=3.5e8_m,complete,3.5e8 m,60,[01]$" "$csv" || fail "row 1: $(cat "$csv")"

# A dry run sees what it would share.
rm "$p2/aggregate.h5"
out=$("$tf" sweep "$dir/sweep.yaml" --dry-run 2>&1) || fail "dry run: $out"
grep -q "aggregate: would share" <<< "$out" || fail "the dry run should say it would share: $out"
[ ! -e "$p2/aggregate.h5" ] || fail "the dry run linked the pile"
# --force computes again instead of sharing.
out=$("$tf" sweep "$dir/sweep.yaml" --force 2>&1) || fail "forced sweep: $out"
[ "$(grep -c "aggregate: ran" <<< "$out")" -eq 2 ] || fail "--force should run both points: $out"

# info and report read the table.
out=$("$tf" info "$dir/out/sweep_table.h5" 2>&1) || fail "info: $out"
grep -q "sweep table: 2 points, 2 complete" <<< "$out" || fail "info summary: $out"
grep -q "axes_si/orbit.periastron_distance  \[2\]  m" <<< "$out" || fail "the SI axis: $out"
out=$("$tf" report "$dir/out" 2>&1) || fail "report: $out"
grep -q "| point | status | \`orbit.periastron_distance\` | aggregate.particles |" "$dir/out/report.md" ||
  fail "report.md lacks the table: $(cat "$dir/out/report.md")"
grep -q '"sweep_table": "sweep_table.csv"' "$dir/out/summary.json" || fail "summary.json: $(cat "$dir/out/summary.json")"
# Nothing varies over this grid but the orbit: no panel to draw, and no error either.
grep -q "with 0 plots" <<< "$out" || fail "report: $out"
echo "sweep table: ok"
