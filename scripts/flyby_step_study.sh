#!/bin/bash
# The flyby's time step at N = 2,000 (docs/flyby_results.md, "Step, refresh and end"):
# the Figure 1 scene (configs/fig1_dp3.5e8.yaml) on the two settled 2,000-sphere piles
# (configs/aggregate_small.yaml, seeds 1 and 2), one thread, ended at +12 h, with only
# the step changed: 15 and 10 steps per contact, and the paper's fixed 0.01 s. The
# default (30 steps per contact) rows are s1_k50 / s2_k50 of the gravity-refresh study.
#
#   bash scripts/flyby_step_study.sh [JOBS]     (default 1 run at a time)
#
# Runs go into out/step2k/<name>/ (a run whose dem.h5 exists is kept) and the table is
# printed by scripts/flyby_study.py.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${1:-1}
BIN=${BIN:-build/tidalfrag}
ROOT=out/step2k
mkdir -p "$ROOT"
"$BIN" -q run configs/aggregate_small.yaml
"$BIN" -q run configs/aggregate_small.yaml --set seed=2 --out out/aggregate_small_seed2
P1=out/aggregate_small/aggregate.h5
P2=out/aggregate_small_seed2/aggregate.h5

run() {  # NAME PILE EXTRA...
  local name=$1 pile=$2
  shift 2
  [ -f "$ROOT/$name/dem.h5" ] && return 0
  "$BIN" run configs/fig1_dp3.5e8.yaml --out "$ROOT/$name" --set "stages=[flyby]" \
    --unset flyby.convergence --set "flyby.end_time=12 h" --set threads=1 \
    --set "inputs.aggregate=$pile" "$@" > "$ROOT/$name.log" 2>&1
}
runs=(
  "s1_k50 $P1"
  "s2_k50 $P2"
  "s1_spc15 $P1 --set flyby.integration.steps_per_contact=15"
  "s2_spc15 $P2 --set flyby.integration.steps_per_contact=15"
  "s1_spc10 $P1 --set flyby.integration.steps_per_contact=10"
  "s2_spc10 $P2 --set flyby.integration.steps_per_contact=10"
  "s1_dt0.01 $P1 --set flyby.integration.time_step=0.01@s"
  "s2_dt0.01 $P2 --set flyby.integration.time_step=0.01@s"
)
for r in "${runs[@]}"; do
  read -r -a a <<< "$r"
  a=("${a[@]//@/ }")  # 0.01@s -> "0.01 s"
  run "${a[@]}" &
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n; done
done
wait
/usr/bin/python3 scripts/flyby_study.py "$ROOT"/s1_k50 "$ROOT"/s2_k50 "$ROOT"/s1_spc15 "$ROOT"/s2_spc15 \
  "$ROOT"/s1_spc10 "$ROOT"/s2_spc10 "$ROOT"/s1_dt0.01 "$ROOT"/s2_dt0.01
