#!/usr/bin/env bash
# Symlinks, hard links and leftovers planted in an output directory, as another user of a
# shared or world-writable folder could: each attempt must fail harmlessly (the victim
# file keeps its bytes, every artifact is a regular file of its own).
#   lock_symlink          .tidalfrag.lock -> victim: exit 2, victim unchanged
#   lock_hardlink         .tidalfrag.lock a hard link to victim: exit 2, victim unchanged
#   lock_not_truncated    an existing lock file keeps its length and its bytes after the PID field
#   planted_temporaries   symlinks under every guessable temporary name (NAME.tmp-PID for
#                         the next 2000 PIDs) -> victim: the run succeeds, victim unchanged,
#                         drift.h5 and scene.resolved.yaml are regular files
#   artifact_symlink      drift.h5 -> victim before a --force run: the link is replaced, not followed
#   report_symlinks       report.md, plots/drift.log -> victim: replaced (an empty log removed), victim unchanged;
#                         plots -> a directory elsewhere: refused, nothing written there
#   stale_temporaries     the recorded temporary of a SIGKILLed run is removed by the next run;
#                         users' files of any name (thesis draft.docx.tmp-4194305) are kept
#   plot_symlinks         every PNG of a report -> victim, then `report --force`: each link is
#                         replaced by the new PNG, the victim is untouched (issue 32 item 1)
#   sigterm_aggregate     SIGTERM while the aggregate stage runs: exit 143, a message naming
#                         the stage, no temporary left, no artifact
#   readonly_report       `report` into a directory it cannot write: exit 2 with the reason
#   sigterm_report        SIGTERM while `report` runs a plot script: the script and its helper
#   sigint_report         die with the report, its half-written PNG temporary is removed, no PNG
#                         appears; the same with the real scripts (no Python process left)
#   long_output_path      an output_dir too long for the temporaries below it: exit 2 before
#                         anything is written; one at the limit runs, and SIGTERM leaves nothing
#   sigint_validate_sweep an interrupted `validate` of a sweep removes its scratch folder
#   sigterm_validate_sweep  (in $TMPDIR) with every scene it had written
#   cli_symlinks.sh TIDALFRAG SOURCE_DIR CASE
set -u
tidalfrag=$1
source_dir=$2
case_name=$3
dir=$(mktemp -d "${TMPDIR:-/tmp}/tidalfrag_symlinks.XXXXXX")
trap 'chmod -R u+w "$dir" 2>/dev/null; rm -rf "$dir"' EXIT
fail() { echo "FAIL ($case_name): $*"; exit 1; }
scene=$dir/scene.yaml
cat > "$scene" <<YAML
name: links
stages: [drift]
output_dir: $dir/out
star: {mass: 0.5 M_sun}
orbit: {periastron_distance: 3.5e8 m, eccentricity: 1.0}
drift: {age: 1 Myr, output_points: 11}
YAML
victim=$dir/victim.txt
printf 'precious thesis text\n' > "$victim"
victim_sum=$(sha256sum < "$victim")
victim_intact() { [ "$(sha256sum < "$victim")" = "$victim_sum" ] || fail "the victim file was changed: $(head -c 200 "$victim")"; }
regular() { [ -f "$1" ] && [ ! -L "$1" ] || fail "$1 is not a regular file"; [ "$(stat -c %h "$1")" = 1 ] || fail "$1 has other links"; }
# An aggregate run of a few seconds in the background ($pid, its output in $dir/log.txt)
# into OUTPUT_DIR (default $dir/out), returning once its artifact's temporary exists.
start_aggregate_run() {
  local out=${1:-$dir/out}
  cat > "$dir/agg.yaml" <<YAML
name: agg
stages: [aggregate]
output_dir: $out
star: {mass: 0.5 M_sun}
orbit: {periastron_distance: 3.5e8 m}
aggregate: {count: 3000, time_limit: 600}
YAML
  "$tidalfrag" -q run "$dir/agg.yaml" --no-report > "$dir/log.txt" 2>&1 &
  pid=$!
  for _ in $(seq 200); do ls "$out" 2>/dev/null | grep -q 'aggregate.h5.tmp~tidalfrag-' && break; sleep 0.05; done
}
mkdir -p "$dir/out"
case $case_name in
  lock_symlink)
    ln -s "$victim" "$dir/out/.tidalfrag.lock"
    out=$("$tidalfrag" -q run "$scene" --no-report 2>&1); rc=$?
    echo "$out"
    [ $rc -eq 2 ] || fail "exit code $rc, expected 2"
    echo "$out" | grep -qF "symbolic link" || fail "message does not say why"
    victim_intact
    [ -e "$dir/out/drift.h5" ] && fail "ran without the lock"
    ;;
  lock_hardlink)
    ln "$victim" "$dir/out/.tidalfrag.lock"
    out=$("$tidalfrag" -q run "$scene" --no-report 2>&1); rc=$?
    echo "$out"
    [ $rc -eq 2 ] || fail "exit code $rc, expected 2"
    echo "$out" | grep -qF "hard links" || fail "message does not say why"
    victim_intact
    ;;
  lock_not_truncated)
    /usr/bin/python3 -c "import sys; sys.stdout.write('x' * 100)" > "$dir/out/.tidalfrag.lock"
    "$tidalfrag" -q run "$scene" --no-report > /dev/null 2>&1 || fail "the run failed"
    [ "$(stat -c %s "$dir/out/.tidalfrag.lock")" = 100 ] || fail "the lock file was truncated or grown: $(stat -c %s "$dir/out/.tidalfrag.lock") bytes"
    [ "$(tail -c 88 "$dir/out/.tidalfrag.lock")" = "$(printf 'x%.0s' $(seq 88))" ] || fail "bytes after the PID field changed"
    head -c 12 "$dir/out/.tidalfrag.lock" | grep -qE '^[0-9]+ *$' || fail "no PID field: $(head -c 12 "$dir/out/.tidalfrag.lock")"
    ;;
  planted_temporaries)
    # One process plants links for the next 3000 PIDs, so the run's own PID is among them
    # (the old names were <name>.tmp-<pid> and dem_snapshots.xdmf.tmp).
    /usr/bin/python3 - "$dir/out" "$victim" <<'PY'
import os, sys
out, victim = sys.argv[1], sys.argv[2]
last = int(open("/proc/sys/kernel/ns_last_pid").read())
for pid in range(last + 1, last + 3001):
    for name in ("drift.h5", "scene.resolved.yaml", "report.md"):
        os.symlink(victim, f"{out}/{name}.tmp-{pid}")
os.symlink(victim, f"{out}/dem_snapshots.xdmf.tmp")
PY
    out=$("$tidalfrag" -q run "$scene" 2>&1); rc=$?
    echo "$out" | tail -3
    [ $rc -eq 0 ] || fail "exit code $rc"
    victim_intact
    regular "$dir/out/report.md"
    regular "$dir/out/drift.h5"
    regular "$dir/out/scene.resolved.yaml"
    "$tidalfrag" info "$dir/out/drift.h5" > /dev/null || fail "drift.h5 does not verify"
    ;;
  artifact_symlink)
    "$tidalfrag" -q run "$scene" --no-report > /dev/null 2>&1 || fail "first run failed"
    rm "$dir/out/drift.h5"; ln -s "$victim" "$dir/out/drift.h5"
    rm "$dir/out/scene.resolved.yaml"; ln -s "$victim" "$dir/out/scene.resolved.yaml"
    "$tidalfrag" -q run "$scene" --no-report --force > /dev/null 2>&1 || fail "forced run failed"
    victim_intact
    regular "$dir/out/drift.h5"
    regular "$dir/out/scene.resolved.yaml"
    ;;
  report_symlinks)
    "$tidalfrag" -q run "$scene" --no-report > /dev/null 2>&1 || fail "run failed"
    ln -s "$victim" "$dir/out/report.md"
    mkdir -p "$dir/out/plots"; ln -s "$victim" "$dir/out/plots/drift.log"
    out=$("$tidalfrag" report "$dir/out" 2>&1); rc=$?
    echo "$out"
    [ $rc -eq 0 ] || fail "report exit code $rc"
    victim_intact
    regular "$dir/out/report.md"
    # The planted log link is replaced by the script's log (kept only when non-empty),
    # never written through.
    [ ! -L "$dir/out/plots/drift.log" ] || fail "plots/drift.log is still a symbolic link"
    [ ! -e "$dir/out/plots/drift.log" ] || regular "$dir/out/plots/drift.log"
    # A plots folder that is a link to elsewhere: refused, nothing written there.
    mkdir "$dir/elsewhere"; rm -rf "$dir/out/plots"; ln -s "$dir/elsewhere" "$dir/out/plots"
    out=$("$tidalfrag" report "$dir/out" 2>&1); rc=$?
    echo "$out"
    [ $rc -ne 0 ] || fail "wrote through a linked plots folder"
    echo "$out" | grep -qF "symbolic link" || fail "message does not say why"
    [ -z "$(ls -A "$dir/elsewhere")" ] || fail "files appeared elsewhere: $(ls -A "$dir/elsewhere")"
    victim_intact
    ;;
  stale_temporaries)
    # A run killed by SIGKILL leaves its recorded temporary; the next run removes that one
    # only. Look-alike names (the older <name>.tmp-<pid> forms, the issue's examples, an
    # unrecorded name of the new form, a record entry planted for a user's file) stay.
    start_aggregate_run
    kill -KILL $pid; wait $pid 2>/dev/null
    left=$(ls "$dir/out" | grep 'aggregate.h5.tmp~tidalfrag-') || fail "the killed run left no temporary to clean up"
    sleep 0 & dead=$!; wait $dead   # a PID that has just exited
    users=("thesis draft.docx.tmp-4194305" "results.tmp-20241221" "drift.h5.tmp-$dead-0123456789ab"
           "scene.resolved.yaml.tmp-$dead" "notes.tmp-draft")
    unrecorded="drift.h5.tmp~tidalfrag-$dead-0123456789abcdef"
    for f in "${users[@]}" "$unrecorded"; do printf 'mine' > "$dir/out/$f"; done
    mkdir -p "$dir/out/plots" "$dir/out/dem_snapshots"
    printf 'mine' > "$dir/out/plots/fig.png.tmp-$dead"; printf 'mine' > "$dir/out/dem_snapshots/s.h5.tmp-$dead"
    printf '%s\n' "${users[@]}" "plots/fig.png.tmp-$dead" "../victim.txt" >> "$dir/out/.tidalfrag.temporaries"
    out=$("$tidalfrag" run "$scene" --no-report 2>&1); rc=$?
    echo "$out"
    [ $rc -eq 0 ] || fail "exit code $rc"
    [ -e "$dir/out/$left" ] && fail "the killed run's temporary $left was not removed"
    for f in "${users[@]}" "$unrecorded" "plots/fig.png.tmp-$dead" "dem_snapshots/s.h5.tmp-$dead"; do
      [ "$(cat "$dir/out/$f" 2>/dev/null)" = mine ] || fail "a file of the user's was removed: $f"
    done
    grep -qF "removed 1 temporary file(s) left by a killed run" <<< "$out" || fail "no message about the removal"
    victim_intact
    ;;
  plot_symlinks)
    "$tidalfrag" -q run "$scene" > /dev/null 2>&1 || fail "run failed"
    pngs=$(cd "$dir/out/plots" && ls *.png) || fail "the report drew no plot"
    for png in $pngs; do rm "$dir/out/plots/$png"; ln -s "$victim" "$dir/out/plots/$png"; done
    out=$("$tidalfrag" report --force "$dir/out" 2>&1); rc=$?
    echo "$out"
    [ $rc -eq 0 ] || fail "report exit code $rc"
    victim_intact
    for png in $pngs; do
      regular "$dir/out/plots/$png"
      [ "$(head -c 4 "$dir/out/plots/$png" | od -An -c | tr -d ' ')" = '211PNG' ] || fail "$png is not a PNG"
    done
    ls -a "$dir/out/plots" | grep -qF 'tmp~' && fail "temporary left: $(ls -a "$dir/out/plots")"
    true
    ;;
  sigterm_aggregate)
    start_aggregate_run
    ls "$dir/out" | grep -q 'aggregate.h5.tmp~tidalfrag-' || fail "the aggregate stage never started its artifact"
    sleep 0.5
    kill -TERM $pid; wait $pid; rc=$?
    cat "$dir/log.txt"
    [ $rc -eq 143 ] || fail "exit code $rc, expected 143 (killed by SIGTERM)"
    grep -qF "terminated (SIGTERM) during stage 'aggregate'" "$dir/log.txt" || fail "no message naming the stage"
    ls -a "$dir/out" | grep -q 'tmp' && fail "temporary left: $(ls -a "$dir/out")"
    [ -e "$dir/out/aggregate.h5" ] && fail "an artifact was committed"
    [ -e "$dir/out/scene.resolved.yaml" ] && fail "scene.resolved.yaml written for a run that produced nothing"
    true
    ;;
  sigterm_report|sigint_report)
    # A signal while `report` runs a plot script: the script and what it started end with
    # the report (its process group is signalled, then killed), nothing it half-wrote is
    # left (its recorded temporary is removed), and no PNG appears.
    if [ "$case_name" = sigterm_report ]; then sig=TERM; expected=143; else sig=INT; expected=130; fi
    "$tidalfrag" -q run "$scene" --no-report > /dev/null 2>&1 || fail "run failed"
    alive() { local s; s=$(ps -o stat= -p "$1" 2>/dev/null) && [[ $s != Z* ]]; }
    # 1. A stand-in for the drift plot script that writes its PNG the way every plot
    #    script does (tidalfrag.replaced: a recorded temporary, renamed when complete),
    #    starts a helper process, and hangs half-way.
    mkdir -p "$dir/scripts"
    cp "$source_dir/scripts/plot_thermal.py" "$dir/scripts/"
    cat > "$dir/scripts/plot_dynamics.py" <<PY
import os, subprocess, sys, time
sys.path.insert(0, "$source_dir/python")
from tidalfrag.safe_write import replaced
helper = subprocess.Popen(["sleep", "300"])
with replaced(os.path.join(sys.argv[2], "drift_speed.png"), "wb") as f:
    f.write(b"\\x89PNG half of it")
    f.flush()
    with open("$dir/pids.part", "w") as p:
        p.write("%d %d\\n" % (os.getpid(), helper.pid))
    os.rename("$dir/pids.part", "$dir/pids")
    time.sleep(300)
PY
    TIDALFRAG_SCRIPTS_DIR="$dir/scripts" "$tidalfrag" report "$dir/out" > "$dir/log.txt" 2>&1 &
    pid=$!
    for _ in $(seq 400); do [ -e "$dir/pids" ] && break; sleep 0.05; done
    [ -e "$dir/pids" ] || { cat "$dir/log.txt"; fail "the plot script never started"; }
    read -r script helper < "$dir/pids"
    ls "$dir/out/plots" | grep -q 'drift_speed.png.tmp~tidalfrag-' || fail "the script's temporary is not there"
    start=$(date +%s%N)
    kill -$sig $pid; wait $pid; rc=$?
    took=$(( ($(date +%s%N) - start) / 1000000 ))
    cat "$dir/log.txt"
    echo "report ended $took ms after SIG$sig"
    [ $rc -eq $expected ] || fail "exit code $rc, expected $expected"
    for _ in $(seq 100); do alive "$helper" || break; sleep 0.02; done
    alive "$script" && fail "the plot script (pid $script) survived the report"
    alive "$helper" && fail "the plot script's helper (pid $helper) survived the report"
    [ -z "$(pgrep -f "$dir/scripts")" ] || fail "a plot process survived: $(pgrep -af "$dir/scripts")"
    ls -a "$dir/out/plots" | grep -q 'tmp~' && fail "temporary left: $(ls -a "$dir/out/plots")"
    ls "$dir/out/plots" | grep -q '\.png$' && fail "a PNG appeared: $(ls "$dir/out/plots")"
    [ "$took" -lt 5000 ] || fail "the report took $took ms to end"
    # 2. The real plot scripts: a signal while one runs leaves no Python process.
    rm -f "$dir/out/report.md"
    "$tidalfrag" report --force "$dir/out" > "$dir/log2.txt" 2>&1 &
    pid=$!
    child=
    for _ in $(seq 400); do child=$(pgrep -P $pid) && break; sleep 0.01; done
    [ -n "$child" ] || { cat "$dir/log2.txt"; fail "no plot script seen running"; }
    kill -$sig $pid; wait $pid; rc=$?
    cat "$dir/log2.txt"
    [ $rc -eq $expected ] || fail "exit code $rc, expected $expected (real scripts)"
    for c in $child; do alive "$c" && fail "the plot script (pid $c) survived the report"; done
    ls -a "$dir/out/plots" | grep -q 'tmp~' && fail "temporary left: $(ls -a "$dir/out/plots")"
    true
    ;;
  long_output_path)
    # An output folder so long a path that a temporary below it would pass PATH_MAX: a
    # clear error (exit 2) before anything is written. One just within the limit runs,
    # and a SIGTERM there leaves no temporary (the handler covers paths up to PATH_MAX).
    limit=$(( $(getconf PATH_MAX /) - 1 - (1 + 16 + 1 + $(getconf NAME_MAX /)) ))  # core/safe_file.hpp
    deep() {  # a path of exactly $1 bytes below $dir/deep
      local p=$dir/deep
      while [ $(( ${#p} + 201 )) -lt "$1" ]; do p=$p/$(printf 'd%.0s' $(seq 200)); done
      printf '%s/%s' "$p" "$(printf 'e%.0s' $(seq $(( $1 - ${#p} - 1 ))))"
    }
    long=$(deep $(( limit + 1 )))
    [ ${#long} -eq $(( limit + 1 )) ] || fail "test setup: ${#long} bytes"
    sed "s|^output_dir: .*|output_dir: $long|" "$scene" > "$dir/long.yaml"
    out=$("$tidalfrag" run "$dir/long.yaml" 2>&1); rc=$?
    echo "$out" | cut -c1-300
    [ $rc -eq 2 ] || fail "exit code $rc, expected 2"
    grep -qF "too long a path" <<< "$out" || fail "no message saying the path is too long"
    grep -qF "nothing was written" <<< "$out" || fail "the message does not say nothing was written"
    [ -e "$dir/deep" ] && fail "something was created: $(find "$dir/deep" | tail -1 | cut -c1-200)"
    ok=$(deep "$limit")
    start_aggregate_run "$ok"
    ls "$ok" | grep -q 'aggregate.h5.tmp~tidalfrag-' || { cat "$dir/log.txt"; fail "the run at the limit never started its artifact"; }
    sleep 0.3
    kill -TERM $pid; wait $pid; rc=$?
    cut -c1-300 "$dir/log.txt"
    [ $rc -eq 143 ] || fail "exit code $rc, expected 143"
    grep -qF "its temporary files removed" "$dir/log.txt" || fail "the message does not say the temporaries were removed"
    ls -a "$ok" | grep -q 'tmp~' && fail "temporary left: $(ls -a "$ok")"
    true
    ;;
  sigint_validate_sweep|sigterm_validate_sweep)
    # `validate` of a sweep writes every point's scene into a scratch folder ($TMPDIR):
    # an interrupt removes it.
    if [ "$case_name" = sigterm_validate_sweep ]; then sig=TERM; expected=143; else sig=INT; expected=130; fi
    mkdir -p "$dir/tmp"
    temps=$(seq -s ', ' 10 129 | sed 's/\([0-9][0-9]*\)/\1 K/g')
    cat > "$dir/sweep.yaml" <<YAML
base: $source_dir/configs/fig3b_fragment.yaml
output_dir: $dir/sweep_out
grid:
  thermal.formation.initial_temperature: [$temps]
  thermal.formation.end_time: [$(seq -s ', ' 30 79 | sed 's/\([0-9][0-9]*\)/\1 d/g')]
YAML
    TMPDIR=$dir/tmp "$tidalfrag" validate "$dir/sweep.yaml" > "$dir/log.txt" 2>&1 &
    pid=$!
    for _ in $(seq 400); do
      scratch=$(ls -d "$dir"/tmp/tidalfrag_validate.* 2>/dev/null) && [ -n "$(ls "$scratch" 2>/dev/null)" ] && break
      sleep 0.02
    done
    [ -n "$scratch" ] || { cat "$dir/log.txt"; fail "validate made no scratch folder in \$TMPDIR"; }
    kill -$sig $pid; wait $pid; rc=$?
    cat "$dir/log.txt"
    [ $rc -eq $expected ] || fail "exit code $rc, expected $expected (did validate finish first?)"
    [ -e "$scratch" ] && fail "the scratch folder $scratch is left ($(ls "$scratch" | wc -l) files)"
    [ -z "$(ls -A "$dir/tmp")" ] || fail "left in \$TMPDIR: $(ls -A "$dir/tmp")"
    [ -e "$dir/sweep_out" ] && fail "validate wrote into the sweep's output folder"
    true
    ;;
  readonly_report)
    "$tidalfrag" -q run "$scene" --no-report > /dev/null 2>&1 || fail "run failed"
    chmod a-w "$dir/out"
    if touch "$dir/out/probe" 2>/dev/null; then
      rm -f "$dir/out/probe"
      # root ignores permissions; a read-only bind mount needs privileges this runner may lack
      if unshare -rm true 2>/dev/null; then
        out=$(unshare -rm bash -c "mount --bind '$dir/out' '$dir/out' && mount -o remount,ro,bind '$dir/out' && '$tidalfrag' report '$dir/out'" 2>&1); rc=$?
      else
        echo "SKIP: cannot make a read-only directory here (running as root without namespaces)"; exit 77
      fi
    else
      out=$("$tidalfrag" report "$dir/out" 2>&1); rc=$?
    fi
    echo "$out"
    [ $rc -eq 2 ] || fail "exit code $rc, expected 2"
    echo "$out" | grep -qF "cannot write the report into" || fail "message does not say what failed"
    echo "$out" | grep -qiE "filesystem_error|std::" && fail "raw filesystem error"
    true
    ;;
  *) fail "unknown case" ;;
esac
echo "ok ($case_name)"
