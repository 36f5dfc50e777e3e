#!/bin/bash
# How many threads a run takes: OMP_NUM_THREADS exactly (a cluster job's allocation),
# over the scene's own count; without it the scene's count, at most the free CPUs; a
# run says how many it runs on.
#   threads_as_asked.sh TIDALFRAG SOURCE_DIR
set -euo pipefail
tf=$1
source "$(dirname "$0")/shell_test_lib.sh" threads
tiny_pile_scene "$dir/s0.yaml" threads_0 "$dir/out0" 0
tiny_pile_scene "$dir/s1.yaml" threads_1 "$dir/out1" 1
out=$(OMP_NUM_THREADS=3 "$tf" run "$dir/s0.yaml" --no-report 2>&1)
grep -q "stage aggregate: running on 3 thread(s)" <<< "$out" || fail "threads: 0 with OMP_NUM_THREADS=3: $out"
out=$(OMP_NUM_THREADS=3 "$tf" run "$dir/s1.yaml" --no-report 2>&1)
grep -q "stage aggregate: running on 3 thread(s)" <<< "$out" || fail "threads: 1 with OMP_NUM_THREADS=3: $out"
out=$(env -u OMP_NUM_THREADS "$tf" run "$dir/s1.yaml" --no-report --force 2>&1)
grep -q "stage aggregate: running on 1 thread(s)" <<< "$out" || fail "threads: 1: $out"
out=$(env -u OMP_NUM_THREADS "$tf" run "$dir/s0.yaml" --no-report --force 2>&1)
grep -q "stage aggregate: running on [1-9][0-9]* thread(s)" <<< "$out" || fail "threads: 0 alone: $out"
echo "threads as asked: ok"
