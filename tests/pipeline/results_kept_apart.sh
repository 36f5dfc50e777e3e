#!/bin/bash
# No run silently replaces another setting's result: a run with --set writes into a
# folder of those settings' own below output_dir (listed in its overrides.txt), so the
# plain run's artifacts stay and are reused; --out is taken as given; settings that
# cannot change a result (threads) stay in the scene's folder; another scene file with
# the same output_dir is refused (exit 2, naming the first) unless --force.
#   results_kept_apart.sh TIDALFRAG SOURCE_DIR
set -euo pipefail
tf=$(realpath "$1")
source "$(dirname "$0")/shell_test_lib.sh" apart

tiny_pile_scene "$dir/a.yaml" scene_a "$dir/out"
run() { "$tf" run "$dir/a.yaml" --no-report "$@" 2>&1; }

out=$(run)
grep -q "aggregate: ran" <<< "$out" || fail "plain run: $out"
plain=$(stat -c %Y.%i "$dir/out/aggregate.h5")

# Overrides: a folder of their own, said at the start; the plain result stays.
out=$(run --set aggregate.count=70 --set seed=6)
folder=$(sed -n 's/.*a folder of their own, \([^ ]*\) (listed.*/\1/p' <<< "$out")
[ -n "$folder" ] && [ -f "$folder/aggregate.h5" ] || fail "no settings folder said or written: $out"
[ "$(dirname "$folder")" = "$dir/out" ] || fail "settings folder not below output_dir: $folder"
grep -q "^--set aggregate.count=70$" "$folder/overrides.txt" || fail "overrides.txt: $(cat "$folder/overrides.txt")"
grep -q "^--set seed=6$" "$folder/overrides.txt" || fail "overrides.txt lacks seed"
[ "$(stat -c %Y.%i "$dir/out/aggregate.h5")" = "$plain" ] || fail "the plain run's aggregate.h5 was replaced"

# Back to the plain settings, and the same overrides in another order: both reused.
grep -q "aggregate: reused" <<< "$(run)" || fail "plain rerun did not reuse"
out=$(run --set seed=6 --set aggregate.count=70)
grep -q "aggregate: reused  -> $folder/aggregate.h5" <<< "$out" || fail "same overrides, other order: $out"
# A setting no result depends on stays in the scene's folder.
grep -q "aggregate: reused  -> $dir/out/aggregate.h5" <<< "$(run --set threads=2)" || fail "--set threads moved the run"
# --out is taken as given; so is --set output_dir.
grep -q "aggregate: ran in .* -> $dir/given/aggregate.h5" <<< "$(run --out "$dir/given" --set aggregate.count=70)" ||
  fail "--out with --set did not write to --out"
grep -q "aggregate: ran in .* -> $dir/given2/aggregate.h5" <<< "$(run --set "output_dir=$dir/given2" --set seed=6)" ||
  fail "--set output_dir was not taken as given"
# --only in a settings folder reads that folder's artifacts.
grep -q "aggregate: ran in .* -> $folder/aggregate.h5" <<< "$(run --set aggregate.count=70 --set seed=6 --only aggregate)" ||
  fail "--only with the same overrides did not rerun in the settings folder"

# Another scene file with the same output_dir: refused, naming the first; --force takes over.
tiny_pile_scene "$dir/b.yaml" scene_b "$dir/out"
set +e
out=$("$tf" run "$dir/b.yaml" --no-report 2>&1); rc=$?
set -e
[ $rc -eq 2 ] || fail "a second scene into the same output_dir exited $rc: $out"
grep -q "holds the results of scene 'scene_a' ($dir/a.yaml)" <<< "$out" || fail "the refusal does not name scene_a: $out"
[ "$(stat -c %Y.%i "$dir/out/aggregate.h5")" = "$plain" ] || fail "the refused run touched aggregate.h5"
grep -q "file: $dir/a.yaml" "$dir/out/scene.owner" || fail "scene.owner: $(cat "$dir/out/scene.owner")"
out=$("$tf" run "$dir/b.yaml" --no-report --force 2>&1)
grep -q "aggregate: ran" <<< "$out" || fail "--force did not take the folder over: $out"
grep -q "name: scene_b" "$dir/out/scene.owner" || fail "scene.owner after --force: $(cat "$dir/out/scene.owner")"
# The same scene from another working directory is still the same scene.
(cd "$dir" && "$tf" run b.yaml --no-report > /dev/null 2>&1) || fail "the owning scene, by a relative path, was refused"
echo "results kept apart: ok"
