#!/bin/bash
# Following the load during a flyby (docs/performance.md "Threads on a shared machine"):
# the flyby of a longer tiny_flyby (configs/tiny_flyby.yaml with a smaller step and a
# later end, so it runs for minutes) on 2 threads, with the count fixed (OMP_NUM_THREADS=2) and
# following the load (`threads: 2`, re-chosen every 30 s), on an idle machine and with a
# busy process at normal priority (`yes > /dev/null`) that starts START s into the run
# and stops at STOP s. Runs are interleaved; each cell is the median of REPEATS.
#   bench/threads/bench_follow.sh [--repeats R] [--start S] [--stop S] [--loads idle,busy]
#                                 [--set KEY=VALUE ...] BINARY
# Pause other work on the machine while it runs; it prints a Markdown table, and each
# run (with the thread changes it logged) on stderr.
set -euo pipefail
repeats=1
start=5
stop=95
loads=(idle busy)
# The longer flyby: 16x tiny_flyby's steps (an 8x smaller step, to 7 h instead of 3 h),
# about 2 min on 2 idle cores, so that the 30 s looks see the load come and go.
sets=(--set flyby.integration.steps_per_contact=120 --set "flyby.end_time=7 h")
bin=
while [ $# -gt 0 ]; do
  case $1 in
    --repeats) repeats=$2; shift 2 ;;
    --start) start=$2; shift 2 ;;
    --stop) stop=$2; shift 2 ;;
    --loads) IFS=, read -r -a loads <<< "$2"; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    -*) echo "usage: $0 [--repeats R] [--start S] [--stop S] [--loads idle,busy] [--set KEY=VALUE] BINARY" >&2; exit 2 ;;
    *) bin=$1; shift ;;
  esac
done
[ -n "$bin" ] || { echo "name the tidalfrag binary" >&2; exit 2; }
src=$(cd "$(dirname "$0")/../.." && pwd)
scene=$src/configs/tiny_flyby.yaml
work=$(mktemp -d /tmp/tidalfrag_bench_follow.XXXX)
hog=
stop_hog() { [ -z "$hog" ] || { kill "$hog" 2> /dev/null || true; wait "$hog" 2> /dev/null || true; }; hog=; }
trap 'stop_hog; rm -rf "$work"' EXIT

# One settled pile for every run: only the flyby is timed.
"$bin" -q run "$scene" --out "$work/pile" --set "stages=[aggregate]" --no-report > /dev/null

# flyby_seconds MODE LOAD: the flyby stage's own time, as the run prints it; MODE fixed
# (OMP_NUM_THREADS=2) or follow (threads: 2); LOAD idle or busy.
flyby_seconds() {
  local env=() dir log
  [ "$1" = fixed ] && env=(OMP_NUM_THREADS=2)
  dir=$(mktemp -d "$work/run.XXXX")
  log=$dir.log
  if [ "$2" = busy ]; then
    ( sleep "$start"; exec timeout "$((stop - start))" yes > /dev/null ) &
    hog=$!
  fi
  env "${env[@]}" "$bin" run "$scene" --out "$dir" --no-report --set threads=2 --set "stages=[flyby]" \
    --set "inputs.aggregate=$work/pile/aggregate.h5" "${sets[@]}" > "$log" 2>&1
  stop_hog
  grep -o 'threads: [0-9]* -> [0-9]* from now on: .* over the last [0-9.]* s' "$log" |
    sed 's/: of the .*, \([0-9.]*\) are busy.* over the last \([0-9.]*\) s/ (\1 busy over \2 s)/; s/^/    /' >&2 || true
  rm -rf "$dir"
  # "8.3 s" under a minute, "1m05s" above (core/log.cpp format_duration).
  sed -n 's/.*flyby: ran in \([0-9.]* s\|[0-9]*m[0-9]*s\|[0-9]*h[0-9]*m\) .*/\1/p' "$log" |
    awk '/h/ { split($0, a, /[hm]/); print a[1] * 3600 + a[2] * 60; next }
         /m/ { split($0, a, /[ms]/); print a[1] * 60 + a[2]; next }
         { print $1 }'
}

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

declare -A samples
for r in $(seq "$repeats"); do
  for load in "${loads[@]}"; do
    for mode in fixed follow; do
      s=$(flyby_seconds "$mode" "$load")
      samples["$load $mode"]+="$s "
      echo "  $load, $mode, run $r: $s s" >&2
    done
  done
done

echo "| machine | fixed, OMP_NUM_THREADS=2 (s) | following the load, threads: 2 (s) | follow / fixed |"
echo "|---|---|---|---|"
for load in "${loads[@]}"; do
  label=idle
  [ "$load" = busy ] && label="\`yes > /dev/null\` from ${start} s to ${stop} s"
  fixed=$(tr ' ' '\n' <<< "${samples["$load fixed"]}" | grep . | median)
  follow=$(tr ' ' '\n' <<< "${samples["$load follow"]}" | grep . | median)
  echo "| $label | $fixed | $follow | $(awk -v a="$fixed" -v b="$follow" 'BEGIN { printf "%.2f", b / a }') |"
done
