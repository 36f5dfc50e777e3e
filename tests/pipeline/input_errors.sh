#!/bin/bash
# Input errors in one family (core/input_error.hpp): every error the scene causes exits
# 2 and says where: a --set value as that --set, a file value at file:line:col with the
# line and a caret, an error a stage finds while running at its key's line; `validate`
# on a sweep file validates every point and writes nothing.
#   input_errors.sh TIDALFRAG SOURCE_DIR
set -uo pipefail
tf=$1
src=$2
work=$(mktemp -d /tmp/tidalfrag_input_errors.XXXX)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*"; exit 1; }
expect_exit_2() {  # expect_exit_2 NAME PATTERN... -- COMMAND...
  local name=$1; shift
  local patterns=()
  while [ "$1" != "--" ]; do patterns+=("$1"); shift; done
  shift
  "$@" > "$work/out.txt" 2>&1
  local rc=$?
  [ $rc -eq 2 ] || { cat "$work/out.txt"; fail "$name: exit $rc, expected 2"; }
  for p in "${patterns[@]}"; do
    grep -qF -- "$p" "$work/out.txt" || { cat "$work/out.txt"; fail "$name: no '$p' in the message"; }
  done
  echo "ok: $name"
}

expect_exit_2 "--set value" "error: --set aggregate.count=abc: key 'aggregate.count': expected an integer" -- \
  "$tf" validate "$src/configs/quickstart.yaml" --set aggregate.count=abc

# A Figure scene ends on convergence; a fixed end time from the command line needs its
# convergence section taken out, and the message says how.
expect_exit_2 "fixed end time over a convergence section" "key 'flyby.convergence'" "--unset flyby.convergence" -- \
  "$tf" validate "$src/configs/fig1_dp3.5e8.yaml" --set "flyby.end_time=12 h"
resolved=$("$tf" validate "$src/configs/fig1_dp3.5e8.yaml" --resolved --unset flyby.convergence --set "flyby.end_time=12 h") ||
  fail "--unset flyby.convergence with a fixed end time: exit $?"
grep -q "end_time: 43200" <<< "$resolved" || fail "--unset: the end time is not 12 h: $resolved"
! grep -q "convergence" <<< "$resolved" || fail "--unset: a convergence section is left: $resolved"
echo "ok: --unset flyby.convergence with --set flyby.end_time"
expect_exit_2 "--unset of a key the scene lacks" "--unset flyby.no_such_key" "no such key" -- \
  "$tf" validate "$src/configs/fig1_dp3.5e8.yaml" --unset flyby.no_such_key

sed 's/^  count: 400.*/  count: 400\n  time_limit: -5/' "$src/configs/quickstart.yaml" > bad_value.yaml
line=$(grep -n "time_limit: -5" bad_value.yaml | cut -d: -f1)
expect_exit_2 "file value with caret" "bad_value.yaml:$line:15: key 'aggregate.time_limit'" "|   time_limit: -5" "|               ^" -- \
  "$tf" validate bad_value.yaml

sed 's/source: scene/source: fragments/' "$src/configs/fig3b_fragment.yaml" > stage_error.yaml
line=$(grep -n "source: fragments" stage_error.yaml | cut -d: -f1)
expect_exit_2 "error found inside a stage" "stage_error.yaml:$line:5: key 'thermal.formation.source'" "no dem.h5 artifact" -- \
  "$tf" -q run stage_error.yaml --out "$work/stage_out" --no-report

out=$("$tf" validate "$src/configs/sweep_fig2a.yaml") || fail "validate on a sweep file: exit $?"
grep -q "sweep of 4 scenes" <<< "$out" || fail "validate on a sweep file: $out"
[ ! -e out ] || fail "validate on a sweep file wrote $(ls out)"
echo "ok: validate on a sweep file"

sed 's/phi38\]/phi99]/' "$src/configs/sweep_fig2a.yaml" | sed "s|base: |base: $src/configs/|" > bad_sweep.yaml
expect_exit_2 "bad sweep value" "bad_sweep.yaml:5:3: key 'grid.flyby.material.preset'" "phi99" -- \
  "$tf" validate bad_sweep.yaml
