#!/bin/bash
# End to end: a reduced quickstart through the command line; every artifact opens
# with h5py; an unchanged rerun recomputes nothing; a thermal change reruns thermal
# and what follows but not the DEM; --only thermal without dem.h5 names it.
#   quickstart_e2e.sh TIDALFRAG SOURCE_DIR
set -euo pipefail
tf=$1
src=$2
out=$(mktemp -d /tmp/tidalfrag_e2e.XXXX)
trap 'rm -rf "$out"' EXIT
small=(--out "$out" --set aggregate.count=150 --set aggregate.time_limit=10 --set "flyby.end_time=2 h")
fail() { echo "FAIL: $*"; exit 1; }

# The artifacts of every stage, as the program lists them (quickstart runs them all).
artifacts=$("$tf" stages --json | /usr/bin/python3 -c 'import json, sys; print(" ".join(s["artifact"][:-3] for s in json.load(sys.stdin)))')
"$tf" -q run "$src/configs/quickstart.yaml" "${small[@]}" > "$out/run1.txt"
cat "$out/run1.txt"
for a in $artifacts; do
  [ -f "$out/$a.h5" ] || fail "$a.h5 was not written"
done
[ -f "$out/report.md" ] || fail "report.md was not written"
[ -f "$out/summary.json" ] || fail "summary.json was not written"

/usr/bin/python3 - "$out" "$src/docs/artifacts.md" $artifacts <<'PY'
import json, re, sys, h5py
out, doc_path, artifacts = sys.argv[1], sys.argv[2], sys.argv[3:]
doc = open(doc_path).read()
documented = set(re.findall(r"`([A-Za-z0-9_/|]+)`", doc))
# The root attributes every artifact carries (core/artifact.hpp), described in prose.
provenance = {"software_name", "software_version", "git_commit", "created", "schema_name", "schema_version",
              "resolved_scene", "config_hash", "input_hashes", "artifact_hash", "stage_config", "warnings"}
def doc_tables(kind):
    """(label, [first-column names]) of every '<!-- KIND of LABEL -->' table."""
    for m in re.finditer(r"<!-- %s of (.*?) -->\n(.*?)<!-- end of %s of \1 -->" % (kind, kind), doc, re.S):
        yield m.group(1), re.findall(r"^\| `([^`]+)` \|", m.group(2), re.M)
problems = []
for name in artifacts:
    with h5py.File(f"{out}/{name}.h5", "r") as f:
        assert f.attrs["schema_name"] == f"tidalfrag.{name}", (name, f.attrs["schema_name"])
        assert f.attrs["artifact_hash"], name
        def check(key, obj):
            if isinstance(obj, h5py.Dataset):
                for attr in ("units", "description"):
                    if not obj.attrs.get(attr, ""):
                        problems.append(f"{name}.h5 {key}: no {attr}")
            for attr, value in obj.attrs.items():  # numeric attributes carry <name>_units
                if not isinstance(value, (str, bytes)) and f"{attr}_units" not in obj.attrs:
                    problems.append(f"{name}.h5 {key}: attribute {attr} has no {attr}_units")
        check("/", f)
        f.visititems(check)
        for attr in f.attrs:  # every root attribute is in docs/artifacts.md
            if not attr.endswith("_units") and attr not in documented:
                problems.append(f"{name}.h5: root attribute {attr} is not in docs/artifacts.md")
        # Where the reference holds a file's tables (held to its schema header by
        # ArtifactReference.*), every dataset and root attribute written is a row of them,
        # so a write the header does not list fails here. A group's table is labelled
        # "<schema> <group>/"; a repeated group's datasets (thermal.h5's runs) are listed
        # by their name inside it.
        schema = f.attrs["schema_name"]
        for kind in ("datasets", "attributes"):
            listed = {(label[len(schema) + 1:] if label != schema else "") + row
                      for label, rows in doc_tables(kind) if label == schema or label.startswith(schema + " ")
                      for row in rows}
            if not listed:
                continue
            if kind == "datasets":
                written = []
                f.visititems(lambda key, obj: written.append(key) if isinstance(obj, h5py.Dataset) else None)
            else:
                written = [a for a in f.attrs if not a.endswith("_units") and a not in provenance]
            for w in written:
                if w not in listed and re.sub(r"^(?:[^/]+/)*run_\d+/", "", w) not in listed:
                    problems.append(f"{name}.h5: {kind[:-1]} {w} is not a row of its table in docs/artifacts.md")
assert not problems, "\n".join(problems)
summary = json.load(open(f"{out}/summary.json"))
k_N = summary["artifacts"]["dem"]["attributes"]["k_N"]
assert k_N["units"] == "N/m" and k_N["value"] > 0, k_N
assert summary["artifacts"]["dem"]["summary"][0].startswith("fragments"), summary["artifacts"]["dem"]["summary"]
# Each stage's warnings travel with its artifact: the pile's "not at rest" exactly when it did not settle.
assert all(isinstance(a["warnings"], list) for a in summary["artifacts"].values()), summary["artifacts"].keys()
with h5py.File(f"{out}/aggregate.h5", "r") as f:
    settled = int(f.attrs["settled"])
unsettled_warned = any("not at rest" in w for w in summary["artifacts"]["aggregate"]["warnings"])
assert unsettled_warned == (settled == 0), (settled, summary["artifacts"]["aggregate"]["warnings"])
if not settled:
    assert "not at rest" in open(f"{out}/report.md").read(), "report.md does not show the pile's warning"
print("h5py: all six artifacts open, carry provenance, units and descriptions, every root attribute documented; "
      "summary.json reads")
PY
"$tf" info --json "$out/dem.h5" | /usr/bin/python3 -c '
import json, sys
info = json.load(sys.stdin)
names = {d["name"]: d for d in info["datasets"]}
assert names["fragments/mass"]["units"] == "kg" and names["fragments/mass"]["description"], names["fragments/mass"]
assert info["attributes"]["time_step"]["units"] == "s", info["attributes"]["time_step"]
print("info --json: parses, datasets and attributes with units")' || fail "info --json"

stamp() { stat -c %Y.%N "$out"/*.h5 | tr '\n' ' '; }
before=$(stamp)
"$tf" -q run "$src/configs/quickstart.yaml" "${small[@]}" --no-report > "$out/run2.txt"
[ "$(grep -c ': reused' "$out/run2.txt")" -eq 6 ] || { cat "$out/run2.txt"; fail "unchanged rerun recomputed something"; }
[ "$(stamp)" = "$before" ] || fail "unchanged rerun touched an artifact"
# run.log keeps both runs, each from its header, with the stages' lines (-q or not).
[ "$(grep -c '\[run\] tidalfrag' "$out/run.log")" -eq 2 ] || fail "run.log does not hold two runs: $(head "$out/run.log")"
grep -q "\[info\] stage flyby: running on" "$out/run.log" || fail "run.log lacks the flyby's lines"
grep -q "\[info\] stage flyby: up to date" "$out/run.log" || fail "run.log lacks the rerun's lines"
# A report of unchanged artifacts redraws nothing; --force redraws every plot.
"$tf" report "$out" > "$out/report2.txt"
grep -q "unchanged, not redrawn" "$out/report2.txt" || { cat "$out/report2.txt"; fail "report redrew plots of unchanged artifacts"; }
"$tf" report "$out" --force > "$out/report3.txt"
if grep -q "not redrawn" "$out/report3.txt"; then cat "$out/report3.txt"; fail "report --force reused plots"; fi

"$tf" -q run "$src/configs/quickstart.yaml" "${small[@]}" --no-report \
  --set "thermal.formation.initial_temperature=25 K" > "$out/run3.txt"
for expect in "aggregate: reused" "flyby: reused" "thermal: ran" "drift: reused" "outgassing: ran" "lightcurve: reused"; do
  grep -q "$expect" "$out/run3.txt" || { cat "$out/run3.txt"; fail "expected '$expect' after a thermal change"; }
done

mv "$out/dem.h5" "$out/dem.h5.moved"
set +e
"$tf" -q run "$src/configs/quickstart.yaml" "${small[@]}" --no-report --only thermal 2> "$out/err.txt"
rc=$?
set -e
[ $rc -eq 2 ] || fail "--only thermal without dem.h5 should exit 2, got $rc"
grep -q "dem.h5" "$out/err.txt" || { cat "$out/err.txt"; fail "the error does not name dem.h5"; }
mv "$out/dem.h5.moved" "$out/dem.h5"

info_text=$("$tf" info "$out/dem.h5")  # not piped into grep -q: SIGPIPE under pipefail
grep -q "fragments" <<< "$info_text" || fail "info dem.h5 shows no fragments"
# Plain info shows the root attributes with their units (issue 33 item 3).
info_text=$("$tf" info "$out/aggregate.h5")
grep -q "^  body_radius: 100 m$" <<< "$info_text" || fail "info aggregate.h5 shows no body_radius in m: $info_text"
grep -q "^  settled: [01]$" <<< "$info_text" || fail "info aggregate.h5 does not say whether it settled: $info_text"
grep -q "^  resolved_scene: ([0-9]* characters" <<< "$info_text" || fail "info prints the resolved scene inline"
echo "quickstart end to end: ok"
