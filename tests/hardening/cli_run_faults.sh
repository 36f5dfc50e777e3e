#!/usr/bin/env bash
# `tidalfrag run` when the output directory misbehaves:
#   unwritable_output_dir  output_dir below a regular file: exit 2, clear message
#   disk_full              a rerun that hits the file-size limit (ulimit -f, SIGXFSZ
#                          ignored: EFBIG like ENOSPC): exit 1, old artifact byte-identical,
#                          no temporary file left
#   locked_output_dir      another process holds the lock: exit 2 at once, naming its PID
#   concurrent_runs        two real runs into one directory: the second refuses (exit 2),
#                          the first finishes and its artifact verifies
#   memory_budget          an aggregate whose memory estimate is above limits.memory_gib:
#                          exit 2 at once with the estimate and the key, nothing written
#   work_budget            an aggregate (time_limit 1e9) and a flyby whose estimated work is absurd (1e-12 overlap, so k_N and the
#                          step count explode): exit 2 with the estimate,
#                          the keys and limits.max_cpu_hours, no dem.h5; a sane one runs
#   validate_on_pile       `validate` of a flyby scene that reads an existing pile (inputs:):
#                          a time step above half the pile's contact time and an absurd
#                          work estimate are exit 2 at validate time; a sane scene is ok
#   absurd_derived         expected_max_speed 1e300 m/s, k_N 1e308 N/m: the derived stiffness or
#                          contact time is not finite: exit 2 naming the key, no dem.h5
#   crafted_arrays         aggregate.h5 with a short, empty or scalar column, float16 or bool
#                          values, a NaN position, a subnormal mass, a radius of 1e-300 or
#                          1e300, a position of 1e200: info/validate/run exit 2 naming the dataset
#   crafted_thermal        thermal.h5 with an empty or two-valued peak_surface_temperature:
#                          info/report exit 2 naming the dataset
#   crafted_lightcurve     lightcurve.h5 with per-body columns of unequal length: info exits 2
#   disk_completely_full   a filesystem with no free block: "the disk is full", exit 1, no
#                          empty temporaries (skipped, 77, where tmpfs cannot be mounted)
#   cli_run_faults.sh TIDALFRAG SOURCE_DIR CASE
set -u
tidalfrag=$1
source_dir=$2
case_name=$3
dir=$(mktemp -d "${TMPDIR:-/tmp}/tidalfrag_run_faults.XXXXXX")
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL ($case_name): $*"; exit 1; }
drift_scene=$source_dir/configs/drift_oumuamua.yaml
slow_scene=$source_dir/tests/hardening/scenes/thermal_few_seconds.yaml

# A 60-sphere pile in $dir/pile (a second or two).
build_small_pile() {
  "$tidalfrag" -q run "$source_dir/configs/tiny_flyby.yaml" --set "output_dir=$dir/pile" --set aggregate.count=60 \
    --only aggregate --no-report > "$dir/agg.txt" 2>&1 || { cat "$dir/agg.txt"; fail "the small pile did not build"; }
}
# flyby_scene_on FILE NAME PILE OUTPUT_DIR: a 6-minute flyby of PILE, written to FILE.
flyby_scene_on() {
  cat > "$1" <<YAML
name: $2
stages: [flyby]
output_dir: $4
inputs: {aggregate: $3}
star: {mass: 0.5 M_sun, radius: 0.5 R_sun}
orbit: {periastron_distance: 3.5e8 m, eccentricity: 0.999999}
flyby:
  start_time: -1 h
  end_time: -0.9 h
  material: {preset: phi35, max_overlap_fraction: 0.05, expected_max_speed: 0.05}
  integration: {gravity_solver: direct}
YAML
}

case $case_name in
  unwritable_output_dir)
    echo "a regular file" > "$dir/not_a_dir"
    out=$("$tidalfrag" -q run "$drift_scene" --out "$dir/not_a_dir/out" --no-report 2>&1); rc=$?
    echo "$out"
    [ $rc -eq 2 ] || fail "exit code $rc, expected 2"
    echo "$out" | grep -qF "cannot create output directory $dir/not_a_dir/out" || fail "message"
    ;;
  disk_full)
    "$tidalfrag" -q run "$drift_scene" --out "$dir/out" --no-report > /dev/null 2>&1 || fail "first run failed"
    sum_before=$(cd "$dir/out" && sha256sum drift.h5 scene.resolved.yaml)
    size=$(stat -c %s "$dir/out/drift.h5")
    # A limit below the artifact's size: the rerun cannot finish writing it.
    limit_kb=$(( size / 2048 ))
    [ $limit_kb -ge 4 ] || fail "drift.h5 ($size bytes) too small for the test"
    out=$(bash -c "trap '' XFSZ; ulimit -f $limit_kb; exec \"$tidalfrag\" -q run \"$drift_scene\" --out \"$dir/out\" --no-report --force" 2>&1); rc=$?
    echo "$out"
    [ $rc -eq 1 ] || fail "exit code $rc, expected 1 (runtime failure)"
    echo "$out" | grep -qE "cannot write .*drift.h5.tmp~tidalfrag-[0-9]+.*File too large" || fail "message does not name the file and the cause"
    sum_after=$(cd "$dir/out" && sha256sum drift.h5 scene.resolved.yaml)
    [ "$sum_before" = "$sum_after" ] || fail "existing files changed: $sum_before / $sum_after"
    ls -a "$dir/out" | grep -q "tmp" && fail "temporary file left: $(ls -a "$dir/out")"
    "$tidalfrag" info "$dir/out/drift.h5" > /dev/null || fail "old artifact no longer verifies"
    ;;
  locked_output_dir)
    mkdir -p "$dir/out"
    # flock(1) takes the same flock(2) lock tidalfrag does, and holds it while sleep runs.
    # The holder writes its PID (exec keeps it for sleep) as tidalfrag does.
    flock "$dir/out/.tidalfrag.lock" bash -c "echo \$\$ > $dir/out/.tidalfrag.lock; exec sleep 30" > /dev/null 2>&1 &
    holder=$!
    for _ in $(seq 100); do [ -s "$dir/out/.tidalfrag.lock" ] && break; sleep 0.05; done
    holder_pid=$(cat "$dir/out/.tidalfrag.lock")
    start=$(date +%s.%N)
    out=$("$tidalfrag" -q run "$drift_scene" --out "$dir/out" --no-report 2>&1); rc=$?
    elapsed=$(echo "$(date +%s.%N) - $start" | bc)
    kill "$holder_pid" 2>/dev/null; wait $holder 2>/dev/null
    echo "$out (after $elapsed s)"
    [ $rc -eq 2 ] || fail "exit code $rc, expected 2"
    echo "$out" | grep -qF "in use by another tidalfrag run (pid $holder_pid)" || fail "message does not name pid $holder_pid"
    [ -e "$dir/out/drift.h5" ] && fail "the refused run wrote an artifact"
    (( $(echo "$elapsed < 5" | bc) )) || fail "refusal took $elapsed s, expected at once"
    ;;
  concurrent_runs)
    "$tidalfrag" -q run "$slow_scene" --out "$dir/out" --no-report > "$dir/first.log" 2>&1 &
    first=$!
    for _ in $(seq 200); do [ -s "$dir/out/.tidalfrag.lock" ] && break; sleep 0.05; done
    out=$("$tidalfrag" -q run "$slow_scene" --out "$dir/out" --no-report 2>&1); rc=$?
    still_running=no; kill -0 $first 2>/dev/null && still_running=yes
    wait $first; first_rc=$?
    echo "second run: $out"
    echo "first run: $(cat "$dir/first.log")"
    [ $still_running = yes ] || fail "the first run ended before the second started; the scene is too fast for this test"
    [ $rc -eq 2 ] || fail "second run: exit code $rc, expected 2"
    echo "$out" | grep -qF "in use by another tidalfrag run (pid $first)" || fail "message does not name pid $first"
    [ $first_rc -eq 0 ] || fail "first run failed ($first_rc)"
    "$tidalfrag" info "$dir/out/thermal.h5" > /dev/null || fail "the first run's artifact does not verify"
    ;;
  memory_budget)
    cat > "$dir/big.yaml" <<YAML
name: big
stages: [aggregate]
output_dir: $dir/out
star: {mass: 0.5 M_sun}
orbit: {periastron_distance: 3.5e8 m}
aggregate: {count: 5000000}
limits: {memory_gib: 1}
YAML
    start=$(date +%s.%N)
    out=$("$tidalfrag" -q run "$dir/big.yaml" --no-report 2>&1); rc=$?
    elapsed=$(echo "$(date +%s.%N) - $start" | bc)
    echo "$out (after $elapsed s)"
    [ $rc -eq 2 ] || fail "exit code $rc, expected 2"
    echo "$out" | grep -qF "stage 'aggregate' would need about 3.5 GiB" || fail "no estimate in the message"
    echo "$out" | grep -qF "lower aggregate.count" || fail "message does not name the key"
    echo "$out" | grep -qF "limits.memory_gib" || fail "message does not name the budget"
    (( $(echo "$elapsed < 5" | bc) )) || fail "refusal took $elapsed s, expected at once"
    [ -z "$(ls -A "$dir/out" | grep -vE '^(\.tidalfrag\.(lock|temporaries)|run\.log)$')" ] || fail "files written: $(ls -A "$dir/out")"
    grep -qF "[error] stage 'aggregate' would need about 3.5 GiB" "$dir/out/run.log" || fail "run.log does not say why the run stopped"
    ;;
  work_budget)
    tiny=$source_dir/configs/tiny_flyby.yaml
    sets=(--set "output_dir=$dir/out" --set aggregate.count=60 --set "flyby.end_time=-0.9 h" --set "flyby.snapshots.times=[-0.95 h]" --set "flyby.relax.enabled=false")
    # An aggregate whose settling limit is absurd: refused on its step bound, nothing built.
    out=$("$tidalfrag" -q run "$tiny" "${sets[@]}" --set aggregate.time_limit=1e9 --only aggregate --no-report 2>&1); rc=$?
    [ $rc -eq 2 ] || { echo "$out"; fail "aggregate time_limit 1e9: exit code $rc, expected 2"; }
    echo "$out" | grep -qF "stage 'aggregate' would take about" || { echo "$out"; fail "no aggregate work estimate"; }
    echo "$out" | grep -qF "aggregate.time_limit" || fail "message does not name aggregate.time_limit"
    [ ! -e "$dir/out/aggregate.h5" ] || fail "aggregate.h5 written"
    "$tidalfrag" -q run "$tiny" "${sets[@]}" --only aggregate --no-report > "$dir/agg.txt" 2>&1 ||
      { cat "$dir/agg.txt"; fail "the small pile did not build"; }
    out=$("$tidalfrag" -q run "$tiny" "${sets[@]}" --set flyby.material.max_overlap_fraction=1e-12 --no-report 2>&1); rc=$?
    echo "$out"
    [ $rc -eq 2 ] || fail "1e-12 overlap: exit code $rc, expected 2"
    echo "$out" | grep -qF "stage 'flyby' would take about" || fail "no work estimate in the message"
    echo "$out" | grep -qF "flyby.material.max_overlap_fraction" || fail "message does not name the key"
    echo "$out" | grep -qF "limits.max_cpu_hours" || fail "message does not name the budget"
    [ ! -e "$dir/out/dem.h5" ] || fail "dem.h5 written"
    # The same budget set below a sane run's estimate refuses it; above, the run goes on.
    out=$("$tidalfrag" -q run "$tiny" "${sets[@]}" --set limits.max_cpu_hours=1e-7 --no-report 2>&1); rc=$?
    [ $rc -eq 2 ] || { echo "$out"; fail "a budget below the estimate did not refuse (exit $rc)"; }
    "$tidalfrag" -q run "$tiny" "${sets[@]}" --no-report > "$dir/ok.txt" 2>&1 || { cat "$dir/ok.txt"; fail "a sane flyby was refused"; }
    [ -e "$dir/out/dem.h5" ] || fail "the sane flyby wrote no dem.h5"
    ;;
  validate_on_pile)
    build_small_pile
    flyby_scene_on "$dir/flyby.yaml" on_pile "$dir/pile/aggregate.h5" "$dir/out"
    "$tidalfrag" validate "$dir/flyby.yaml" > "$dir/ok.txt" 2>&1 || { cat "$dir/ok.txt"; fail "a sane scene on the pile did not validate"; }
    out=$("$tidalfrag" validate "$dir/flyby.yaml" --set "flyby.integration.time_step=100 s" 2>&1); rc=$?
    echo "$out"
    [ $rc -eq 2 ] || fail "time_step 100 s: validate exited $rc, expected 2"
    echo "$out" | grep -qF "flyby.integration.time_step" || fail "message does not name the key"
    echo "$out" | grep -qF "contact time" || fail "message does not give the contact time"
    out=$("$tidalfrag" validate "$dir/flyby.yaml" --set flyby.material.max_overlap_fraction=1e-12 2>&1); rc=$?
    echo "$out"
    [ $rc -eq 2 ] || fail "1e-12 overlap: validate exited $rc, expected 2"
    echo "$out" | grep -qF "limits.max_cpu_hours" || fail "message does not name the budget"
    [ ! -e "$dir/out/dem.h5" ] || fail "validate wrote dem.h5"
    ;;
  absurd_derived)
    # An absurd value whose derived stiffness and step overflow (issue 32 item 3): exit 2
    # at the key, from validate and from run, and no dem.h5 (it used to hold NaN energies).
    build_small_pile
    flyby_scene_on "$dir/flyby.yaml" on_pile "$dir/pile/aggregate.h5" "$dir/out"
    for command in validate run; do
      out=$("$tidalfrag" $command "$dir/flyby.yaml" --set "flyby.material.expected_max_speed=1e300 m/s" 2>&1); rc=$?
      echo "$out"
      [ $rc -eq 2 ] || fail "$command: exit $rc, expected 2"
      grep -qF "flyby.material.expected_max_speed" <<< "$out" || fail "$command: message does not name the key"
      [ ! -e "$dir/out/dem.h5" ] || fail "$command wrote dem.h5"
    done
    out=$("$tidalfrag" run "$dir/flyby.yaml" --set "flyby.material.k_N=1e308 N/m" 2>&1); rc=$?
    echo "$out"
    [ $rc -eq 2 ] || fail "k_N 1e308: exit $rc, expected 2"
    grep -qF "flyby.material.k_N" <<< "$out" || fail "k_N: message does not name the key"
    [ ! -e "$dir/out/dem.h5" ] || fail "k_N 1e308 wrote dem.h5"
    ;;
  crafted_arrays)
    # aggregate.h5 rewritten by h5py with one dataset of the wrong shape or type (issue 32
    # item 4): info, validate and run exit 2 naming the dataset; none crashes.
    build_small_pile
    /usr/bin/python3 - "$dir/pile/aggregate.h5" "$dir" <<'PY' || fail "could not craft the files"
import sys, h5py, numpy as np
src, out = sys.argv[1], sys.argv[2]
def craft(name, dataset, make):
    with h5py.File(src, "r") as a, h5py.File(f"{out}/{name}.h5", "w") as b:
        for k, v in a.attrs.items():
            b.attrs[k] = v
        for path in ("particles/position", "particles/velocity", "particles/spin", "particles/radius", "particles/mass"):
            data = make(a[path][()]) if path == dataset else a[path][()]
            d = b.create_dataset(path, data=data)
            for k, v in a[path].attrs.items():
                d.attrs[k] = v
craft("short_velocity", "particles/velocity", lambda v: v[:-7])
craft("empty_velocity", "particles/velocity", lambda v: np.zeros((0, 3)))
craft("scalar_radius", "particles/radius", lambda r: np.float64(r[0]))
craft("short_mass", "particles/mass", lambda m: m[:5])
craft("float16_mass", "particles/mass", lambda m: m.astype(np.float16))
craft("bool_spin", "particles/spin", lambda w: np.zeros(w.shape, dtype=bool))
craft("nan_position", "particles/position", lambda x: np.where(np.arange(x.size).reshape(x.shape) == 4, np.nan, x))
craft("subnormal_mass", "particles/mass", lambda m: np.where(np.arange(m.size) == 3, 5e-324, m))
craft("tiny_radius", "particles/radius", lambda r: np.where(np.arange(r.size) == 3, 1e-300, r))
craft("huge_radius", "particles/radius", lambda r: np.where(np.arange(r.size) == 3, 1e300, r))
craft("far_position", "particles/position", lambda x: np.where(np.arange(x.size).reshape(x.shape) == 4, 1e200, x))
PY
    for crafted in short_velocity empty_velocity scalar_radius short_mass float16_mass bool_spin nan_position \
                   subnormal_mass tiny_radius huge_radius far_position; do
      flyby_scene_on "$dir/$crafted.yaml" "$crafted" "$dir/$crafted.h5" "$dir/out_$crafted"
      for command in info validate run; do
        case $command in
          info) args=("$dir/$crafted.h5") ;;
          validate) args=("$dir/$crafted.yaml") ;;
          run) args=("$dir/$crafted.yaml" --no-report) ;;
        esac
        out=$("$tidalfrag" $command "${args[@]}" 2>&1); rc=$?
        echo "$crafted $command: rc $rc: $(tail -1 <<< "$out")"
        [ $rc -eq 2 ] || fail "$crafted: $command exited $rc, expected 2: $out"
        grep -qF "particles/" <<< "$out" || fail "$crafted: $command does not name the dataset: $out"
      done
      [ ! -e "$dir/out_$crafted/dem.h5" ] || fail "$crafted: a dem.h5 was written"
    done
    ;;
  crafted_thermal)
    # thermal.h5 rewritten by h5py with a per-run dataset of the wrong size (issue 32
    # item 4): info and report exit 2 naming the dataset; neither indexes past the end.
    "$tidalfrag" -q run "$slow_scene" --out "$dir/th" --no-report > "$dir/th.txt" 2>&1 ||
      { cat "$dir/th.txt"; fail "the thermal scene did not run"; }
    /usr/bin/python3 - "$dir/th/thermal.h5" "$dir" <<'PY' || fail "could not craft the files"
import sys, h5py, numpy as np, os
src, out = sys.argv[1], sys.argv[2]
def craft(name, make):
    os.makedirs(f"{out}/{name}", exist_ok=True)
    with h5py.File(src, "r") as a, h5py.File(f"{out}/{name}/thermal.h5", "w") as b:
        for k, v in a.attrs.items():
            b.attrs[k] = v
        def copy(path, obj):
            if isinstance(obj, h5py.Dataset):
                data = make(obj[()]) if path.endswith("peak_surface_temperature") else obj[()]
                d = b.create_dataset(path, data=data)
                for k, v in obj.attrs.items():
                    d.attrs[k] = v
            else:
                g = b.require_group(path)
                for k, v in obj.attrs.items():
                    g.attrs[k] = v
        a.visititems(copy)
craft("empty_peak", lambda p: np.zeros(0))
craft("two_peaks", lambda p: np.array([300.0, 310.0]))
PY
    for crafted in empty_peak two_peaks; do
      for command in info report; do
        out=$("$tidalfrag" $command "$dir/$crafted$([ $command = info ] && echo /thermal.h5)" 2>&1); rc=$?
        echo "$crafted $command: rc $rc: $(tail -1 <<< "$out")"
        [ $rc -eq 2 ] || fail "$crafted: $command exited $rc, expected 2: $out"
        grep -qF "peak_surface_temperature" <<< "$out" || fail "$crafted: $command does not name the dataset: $out"
      done
    done
    ;;
  crafted_lightcurve)
    # A lightcurve.h5 (schema tidalfrag.lightcurve, written by h5py) whose per-body
    # columns disagree in length: info exits 2 naming the short column, reading nothing
    # past its end.
    /usr/bin/python3 - "$dir/lightcurve.h5" <<'PY' || fail "could not craft the file"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "w") as f:
    f.attrs["software_name"] = "tidalfrag"
    f.attrs["schema_name"] = "tidalfrag.lightcurve"
    f.attrs["schema_version"] = np.int64(1)
    f["bodies/name"] = np.array(["a", "b", "c"], dtype=h5py.string_dtype())
    f["bodies/fraction_match"] = np.array([0.1, 0.9, 0.2])
    f["bodies/fraction_amplitude"] = np.array([0.5])
    f["bodies/amplitude_p50"] = np.array([1.0, 2.0, 3.0])
    for d in f["bodies"].values():
        d.attrs["units"] = "1"
PY
    out=$("$tidalfrag" info "$dir/lightcurve.h5" 2>&1); rc=$?
    echo "info: rc $rc: $(tail -1 <<< "$out")"
    [ $rc -eq 2 ] || fail "info exited $rc, expected 2: $out"
    grep -qF "bodies/fraction_amplitude" <<< "$out" || fail "info does not name the short column: $out"
    ;;
  disk_completely_full)
    # A filesystem with no free block (a 64 KiB tmpfs, filled): the run says the disk is
    # full, exits 1, and leaves no empty temporary. Skipped (77) where tmpfs cannot be
    # mounted (no root, or a container without the capability).
    mkdir -p "$dir/full"
    mount -t tmpfs -o size=64k tmpfs "$dir/full" 2> /dev/null || { echo "skipped: cannot mount a tmpfs"; exit 77; }
    trap 'umount "$dir/full" 2> /dev/null; rm -rf "$dir"' EXIT
    dd if=/dev/zero of="$dir/full/fill" bs=4k 2> /dev/null || true
    out=$("$tidalfrag" -q run "$drift_scene" --out "$dir/full/out" --no-report 2>&1); rc=$?
    echo "$out"
    [ $rc -eq 1 ] || fail "exit code $rc, expected 1 (runtime failure)"
    grep -q "the disk is full" <<< "$out" || fail "the message does not say the disk is full"
    grep -q "writable" <<< "$out" && fail "a full disk is reported as an unwritable directory"
    leftovers=$(find "$dir/full/out" -name '*.tmp~tidalfrag-*')
    [ -z "$leftovers" ] || fail "temporaries left: $leftovers"
    ;;
  *) fail "unknown case" ;;
esac
echo "ok ($case_name)"
