#!/bin/bash
# Material calibration by spin-up to failure (bench/dem/spin_failure.cpp): the four
# friction presets without cohesion and with c_p (default 400 Pa, the C5.2 preset),
# two runs at a time, then a table preset -> paper phi -> measured phi and
# c_p -> paper C -> measured C (docs/flyby_results.md).
#   scripts/spin_calibration.sh AGGREGATE.h5 OUTDIR [c_p] [extra spin_failure options]
set -euo pipefail
agg=$1
out=$2
cp_=${3:-400}
shift $(( $# >= 3 ? 3 : $# ))
bin=$(dirname "$0")/../build/bench/dem/spin_failure
mkdir -p "$out"
run() { local p=$1 c=$2; shift 2; nice -n 15 "$bin" "$agg" "$p" --cohesion "$c" "$@" > "$out/${p}_c$c.txt"; }
(run phi35 0 "$@"; run phi27 0 "$@"; run phi35 "$cp_" "$@"; run phi27 "$cp_" "$@") &
(run phi38 0 "$@"; run phi32 0 "$@"; run phi38 "$cp_" "$@"; run phi32 "$cp_" "$@") &
wait
/usr/bin/python3 - "$out" "$cp_" <<'PY'
import re, sys, glob
out, cp = sys.argv[1], sys.argv[2]
paper_C = {"400": 5.2}
rows = {}
for f in sorted(glob.glob(f"{out}/*_c*.txt")):
    for line in open(f):
        if line.startswith("RESULT"):
            m = re.search(r"preset (\S+) c_p (\S+) Pa N (\d+): failure w/w_orb (\S+).*?W (\S+),.*?period (\S+) h.*?at paper phi (\S+) deg.*?W (\S+) \(", line)
            meas = re.search(r"measured (phi|C) (\S+)", line)
            rows[(m.group(1), m.group(2))] = (m.group(3), m.group(4), m.group(5), m.group(6), m.group(7), m.group(8), meas.group(2))
print("| preset | c_p (Pa) | N | failure w/w_orb | W = w^2/(pi G rho) | period (h) | paper phi (deg) | DP W at paper phi, C=0 | measured |")
print("|---|---|---|---|---|---|---|---|---|")
for (p, c), (n, w, W, per, phi, wdp, meas) in sorted(rows.items(), key=lambda kv: (float(kv[0][1]), kv[0][0])):
    what = f"phi {meas} deg" if c == "0" else f"C {meas} Pa at the paper's phi (paper {paper_C.get(c, '?')} Pa)"
    print(f"| {p} | {c} | {n} | {w} | {W} | {per} | {phi} | {wdp} | {what} |")
PY
