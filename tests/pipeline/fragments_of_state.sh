#!/bin/bash
# `tidalfrag fragments SCENE STATE`: applied to dem.h5 it reproduces dem.h5's own
# fragment table (the same state, time and settings); applied to a snapshot it gives
# that snapshot's time; a scene without a flyby section is exit 2; --print prints the
# table, and without -o it is written beside the state.
#   fragments_of_state.sh TIDALFRAG SOURCE_DIR
set -euo pipefail
tf=$1
src=$2
out=$(mktemp -d /tmp/tidalfrag_fragments.XXXX)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$tf" -q run "$src/configs/tiny_flyby.yaml" --out "$out/run" --no-report \
  --set "flyby.end_time=1 h" --set "flyby.snapshots.times=[0 h]"
"$tf" fragments "$src/configs/tiny_flyby.yaml" "$out/run/dem.h5" -o "$out/final.h5" \
  --set "flyby.end_time=1 h" --set "flyby.snapshots.times=[0 h]" | tee "$out/final.txt"
grep -q "fragments (>= " "$out/final.txt" || fail "no fragment summary printed"
"$tf" fragments "$src/configs/tiny_flyby.yaml" "$out/run/dem_snapshots/snapshot_0000.h5" -o "$out/at0.h5" \
  --set "flyby.end_time=1 h" --set "flyby.snapshots.times=[0 h]" > /dev/null
"$tf" info "$out/at0.h5" > /dev/null || fail "info cannot read the fragments file"
# Without -o the table goes beside the state, never into the working directory; --print
# prints its rows.
mkdir "$out/cwd"
table=$(cd "$out/cwd" && "$tf" fragments "$src/configs/tiny_flyby.yaml" "$out/run/dem.h5" --print \
          --set "flyby.end_time=1 h" --set "flyby.snapshots.times=[0 h]")
[ -f "$out/run/dem_fragments.h5" ] || fail "fragments without -o did not write dem_fragments.h5 beside dem.h5"
[ -z "$(ls -A "$out/cwd")" ] || fail "fragments wrote into the working directory: $(ls "$out/cwd")"
grep -q "^# row  spheres  mass_kg" <<< "$table" || fail "--print printed no table header: $table"
grep -q "^0  [0-9]*  " <<< "$table" || fail "--print printed no first row: $table"
# A run's own resolved scene (no initial spin: `initial_spin: {}` in it) validates and
# gives the same fragment table.
"$tf" -q validate "$out/run/scene.resolved.yaml" > /dev/null || fail "the run's scene.resolved.yaml does not validate"
"$tf" fragments "$out/run/scene.resolved.yaml" "$out/run/dem.h5" -o "$out/resolved.h5" > /dev/null \
  || fail "fragments on the run's scene.resolved.yaml failed"

/usr/bin/python3 - "$out" <<'PY'
import sys, h5py, numpy as np
out = sys.argv[1]
dem, final, at0, resolved = (h5py.File(f"{out}/{n}", "r") for n in ("run/dem.h5", "final.h5", "at0.h5", "resolved.h5"))
assert np.array_equal(final["fragments/mass"][:], resolved["fragments/mass"][:]), "resolved scene: another table"
assert final.attrs["schema_name"] == "tidalfrag.dem_fragments"
for column in ("mass", "count", "c_over_a", "b_over_a", "escaping", "energy_change_fraction", "rotation_index"):
    a, b = dem[f"fragments/{column}"][:], final[f"fragments/{column}"][:]
    assert a.shape == b.shape and np.array_equal(a, b), (column, a[:5], b[:5])
assert np.array_equal(dem["particles/fragment"][:], final["particles/fragment"][:])
# A single state holds no exposure history: no exposure column of zeros beside dem.h5's.
assert "fragments/exposure_time" in dem and "fragments/exposure_time" not in final, list(final["fragments"])
assert final.attrs["time"] == dem.attrs["end_time"], (final.attrs["time"], dem.attrs["end_time"])
assert abs(at0.attrs["time"]) < 60.0, at0.attrs["time"]  # the step that reached t = 0
assert at0.attrs["time_units"] == "s"
print("fragments of dem.h5 = dem.h5's table; snapshot at", at0.attrs["time"], "s")
PY

# The committed-table path of the figure script: --tables writes the fragment table as
# CSV, which reads back to the artifact's values and draws a Fig. 2 panel on its own.
/usr/bin/python3 "$src/scripts/plot_flyby_figures.py" "$out/final.h5" -o "$out/fig" --labels run \
  --tables "$out/tables" --dpi 40 > /dev/null
/usr/bin/python3 "$src/scripts/plot_flyby_figures.py" "$out/tables/run_fragments.csv" "$out/final.h5" \
  -o "$out/fig_csv" --labels from_csv,from_h5 --dpi 40 > /dev/null
[ -s "$out/fig_csv/fig2_spin_vs_shape.png" ] || fail "no Fig. 2 panel drawn from the CSV table"
[ ! -e "$out/fig_csv/fig1_from_csv.png" ] || fail "a Fig. 1 picture drawn from a table without particles"
/usr/bin/python3 - "$out" "$src/scripts" <<'PY'
import sys
sys.path.insert(0, sys.argv[2])
import numpy as np
import plot_dem
out = sys.argv[1]
h5, csv = plot_dem.load(f"{out}/final.h5"), plot_dem.load_table(f"{out}/tables/run_fragments.csv")
for column in plot_dem.TABLE_COLUMNS + ("is_fragment",):
    assert np.array_equal(h5[column], csv[column]), (column, h5[column][:5], csv[column][:5])
for key in plot_dem.TABLE_SETTINGS:
    assert h5[key] == csv[key], (key, h5[key], csv[key])
print("CSV table = dem fragments table,", len(csv["mass"]), "rows")
PY
# flyby_study.py reads the table to the artifact's statistics (crit 1 - e_0 from f_E there).
/usr/bin/python3 "$src/scripts/flyby_study.py" "$out/final.h5" --csv "$out/study_h5.csv" > /dev/null
/usr/bin/python3 "$src/scripts/flyby_study.py" "$out/tables/run_fragments.csv" --csv "$out/study_csv.csv" > /dev/null
/usr/bin/python3 - "$out" <<'PY'
import csv, math, sys
out = sys.argv[1]
h5, tab = (next(csv.DictReader(open(f"{out}/study_{n}.csv"))) for n in ("h5", "csv"))
assert tab["run"] == "run", tab["run"]
for key in h5:
    if key == "run":
        continue
    if key == "crit_1-e0":
        assert math.isclose(float(h5[key]), float(tab[key]), rel_tol=0.011), (key, h5[key], tab[key])
    else:
        assert h5[key] == tab[key], (key, h5[key], tab[key])
print("flyby_study of the table = of the artifact; crit 1-e0", h5["crit_1-e0"], tab["crit_1-e0"])
PY
printf 'count,mass\n1,2\n' > "$out/bad.csv"
set +e
/usr/bin/python3 "$src/scripts/plot_flyby_figures.py" "$out/bad.csv" -o "$out/fig_bad" 2> "$out/bad.txt"
rc=$?
set -e
[ $rc -ne 0 ] && grep -q "not a fragment table" "$out/bad.txt" || { cat "$out/bad.txt"; fail "a bad table was not refused"; }
sed '8s/^[0-9]*,/many,/' "$out/tables/run_fragments.csv" > "$out/bad_value.csv"
set +e
/usr/bin/python3 "$src/scripts/plot_flyby_figures.py" "$out/bad_value.csv" -o "$out/fig_bad" 2> "$out/bad.txt"
rc=$?
set -e
[ $rc -ne 0 ] && grep -q "bad_value.csv:8: could not convert" "$out/bad.txt" || { cat "$out/bad.txt"; fail "a bad value was not refused with its line"; }

set +e
"$tf" fragments "$src/configs/fig3b_fragment.yaml" "$out/run/dem.h5" -o "$out/x.h5" 2> "$out/err.txt"
rc=$?
set -e
[ $rc -eq 2 ] || { cat "$out/err.txt"; fail "a scene without a flyby section should exit 2, got $rc"; }
grep -q "no flyby section" "$out/err.txt" || { cat "$out/err.txt"; fail "the error does not say why"; }
echo "ok"
