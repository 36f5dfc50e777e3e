#!/bin/bash
# Wall time of the paper's 20,000-sphere pile (issue target: <= 10 min on 2 threads):
# builds configs/aggregate_paper.yaml into a scratch directory and prints the stage's
# wall time, the settle phases and the steps. Extra arguments go to `tidalfrag run`
# (e.g. --set aggregate.count=2000 for a quick check, --set threads=1).
#
#   bash bench/dem/pile_build.sh [--set KEY=VALUE ...]
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-build/tidalfrag}
OUT=$(mktemp -d /tmp/pile_build.XXXXXX)
trap 'rm -rf "$OUT"' EXIT
start=$(date +%s%N)
"$BIN" run configs/aggregate_paper.yaml --out "$OUT" "$@" > "$OUT/log" 2>&1 || { tail -5 "$OUT/log"; exit 1; }
wall=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')
grep -E 'aggregate: [0-9]+ spheres|aggregate: collapse|not at rest|max overlap' "$OUT/log" | sed 's/^\[[a-z]*\] //'
printf 'pile build: %s s wall (%s)\n' "$wall" "$("$BIN" --version 2>/dev/null | head -1)"
