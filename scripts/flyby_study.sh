#!/bin/bash
# The flyby's physics checks and the accuracy-versus-time study at modest N.
#
#   bash scripts/flyby_study.sh [N] [END_TIME] [JOBS]     (defaults: 300, "12 h", 2)
#   ONLY="base seed2 k50" bash scripts/flyby_study.sh ...  (just these runs)
#
# Every run starts from the paper's contact law (1% overlap), gravity every 4 steps and
# a fixed END_TIME, whatever the Figure scenes now default to; each row changes one thing.
# One settled aggregate of N spheres (R_p = 100 m) is built once and shared by every run
# (scene key inputs.aggregate); scaled copies (R_p = 1e5 m and the 2e7 m super-Earth,
# same packing, same density) test the scale-free claim. Runs go JOBS at a time, one
# thread each, into out/study/n<N>_<name>/ (a run whose dem.h5 exists is kept), and the table of
# scripts/flyby_study.py is printed and written to out/study/n<N>_table.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-300}
END=${2:-12 h}
JOBS=${3:-2}
BIN=build/tidalfrag
ROOT=out/study
AGG=$ROOT/agg_n$N
mkdir -p "$ROOT"

"$BIN" -q run configs/aggregate_small.yaml --set aggregate.count="$N" --out "$AGG"
scaled() {  # scaled copy of the aggregate: lengths x s, masses x s^3 (same density)
  local s=$1 out=$2
  [ -f "$out/aggregate.h5" ] && return
  /usr/bin/python3 scripts/scale_aggregate.py "$AGG/aggregate.h5" "$out/aggregate.h5" "$s"
}
# A second realisation of the pile (seed 2): the statistical noise of one run.
"$BIN" -q run configs/aggregate_small.yaml --set aggregate.count="$N" --set seed=2 --out "$AGG"_seed2
scaled 1000 "$ROOT/agg_n${N}_R1e5"
scaled 200000 "$ROOT/agg_n${N}_R2e7"

common=(--set "stages=[flyby]" --set "flyby.end_time=$END" --set threads=1 --set flyby.checkpoint.enabled=false
        --set "flyby.snapshots.times=[]" --set flyby.material.max_overlap_fraction=0.01
        --set flyby.integration.gravity_interval=4)
# name | scene | extra --set overrides (space separated)
runs=(
  "base|configs/fig1_dp3.5e8.yaml|"
  "dp4.5e8|configs/fig1_dp4.5e8.yaml|"
  "dp6e8|configs/fig1_dp6e8.yaml|"
  "sinter_C5.2|configs/fig2b_C5.2.yaml|"
  "R1e5|configs/fig1_dp3.5e8.yaml|inputs.aggregate=$ROOT/agg_n${N}_R1e5/aggregate.h5"
  "superearth|configs/superearth.yaml|inputs.aggregate=$ROOT/agg_n${N}_R2e7/aggregate.h5"
  "seed2|configs/fig1_dp3.5e8.yaml|inputs.aggregate=${AGG}_seed2/aggregate.h5"
  "e0_2e-7|configs/fig1_dp3.5e8.yaml|orbit.eccentricity=0.9999998"
  "overlap2|configs/fig1_dp3.5e8.yaml|flyby.material.max_overlap_fraction=0.02"
  "overlap5|configs/fig1_dp3.5e8.yaml|flyby.material.max_overlap_fraction=0.05"
  "spc15|configs/fig1_dp3.5e8.yaml|flyby.integration.steps_per_contact=15"
  "theta0.3|configs/fig1_dp3.5e8.yaml|flyby.integration.opening_angle=0.3"
  "theta0.8|configs/fig1_dp3.5e8.yaml|flyby.integration.opening_angle=0.8"
  "k20|configs/fig1_dp3.5e8.yaml|flyby.integration.gravity_interval=20"
  "k50|configs/fig1_dp3.5e8.yaml|flyby.integration.gravity_interval=50"
  "k100|configs/fig1_dp3.5e8.yaml|flyby.integration.gravity_interval=100"
)
if [ -n "${ONLY:-}" ]; then
  picked=()
  for r in "${runs[@]}"; do for o in $ONLY; do [ "${r%%|*}" = "$o" ] && picked+=("$r"); done; done
  runs=("${picked[@]}")
fi
run_one() {
  IFS='|' read -r name scene extra <<< "$1"
  local out=$ROOT/n${N}_$name
  if [ -f "$out/dem.h5" ]; then echo "study: $name already in $out (delete it to rerun)"; return; fi
  local sets=("${common[@]}")
  # A fixed END_TIME replaces a scene's `end_time: converged` and its convergence section.
  if grep -q '^ *convergence:' "$scene"; then sets+=(--unset flyby.convergence); fi
  case "$extra" in inputs.aggregate=*) ;; *) sets+=(--set "inputs.aggregate=$AGG/aggregate.h5") ;; esac
  for kv in $extra; do sets+=(--set "$kv"); done
  if "$BIN" -q run "$scene" --out "$out" "${sets[@]}" > "$out.log" 2>&1; then
    echo "study: $name done ($(grep -o 'steps in [^)]*' "$out.log" | tail -1))"
  else
    echo "study: $name FAILED (see $out.log)"; tail -3 "$out.log"
  fi
}
for r in "${runs[@]}"; do
  while (( $(jobs -rp | wc -l) >= JOBS )); do sleep 2; done
  run_one "$r" &
done
wait
dirs=()
for r in "${runs[@]}"; do dirs+=("$ROOT/n${N}_${r%%|*}"); done
/usr/bin/python3 scripts/flyby_study.py "${dirs[@]}" --csv "$ROOT/n${N}_table.csv" | tee "$ROOT/n${N}_table.txt"
