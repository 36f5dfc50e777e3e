#!/bin/bash
# The tidal failure distance measured by a bracketing sweep over the periastron
# distance, next to the closed form d_str (Holsapple & Michel 2008; core/tidal.hpp,
# docs/model.md section 2).
#
#   bash scripts/failure_distance_sweep.sh [JOBS]            (default 2 runs at a time)
#   DP_C0="4.5e8 5e8" DP_C5="3e8 3.5e8" bash scripts/failure_distance_sweep.sh
#
# Every run is the Figure 1 scene (configs/fig1_dp3.5e8.yaml: phi35, 5% overlap, tree
# gravity every 50 steps) on the settled 2,000-sphere pile of configs/aggregate_small.yaml,
# one thread, ended at +12 h, with only the periastron distance changed; the cohesive
# series switches the `cohesion` effect on from the start with the C5.2 preset (c_p
# 400 Pa), unlike Figure 2b's sintering at +3 h. Two verdicts per run: the body
# "survives whole" when its largest fragment keeps >= 90% of the mass, and it "failed"
# (deformed for good, the onset d_str describes) when the largest fragment's c/a has
# fallen below 0.9 of the pile's initial c/a. Runs go into out/dstr/<series>_dp<d>/ (a
# run whose dem.h5 exists is kept); the table is printed and written to out/dstr/table.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${1:-2}
BIN=build/tidalfrag
ROOT=out/dstr
DP_C0=${DP_C0:-4.5e8 5e8 5.5e8 6e8 7e8 8e8}
DP_C5=${DP_C5:-3.5e8 4e8 4.5e8 5e8}
mkdir -p "$ROOT"
"$BIN" -q run configs/aggregate_small.yaml
AGG=out/aggregate_small/aggregate.h5

common=(--set "stages=[flyby]" --unset flyby.convergence --set "flyby.end_time=12 h" --set threads=1 --set flyby.checkpoint.enabled=false
        --set "flyby.snapshots.times=[]" --set "inputs.aggregate=$AGG")
run_one() {  # series d_p
  local series=$1 dp=$2 out=$ROOT/$1_dp$2
  if [ -f "$out/dem.h5" ]; then echo "sweep: $series d_p = $dp already in $out (delete it to rerun)"; return; fi
  local sets=("${common[@]}" --set "orbit.periastron_distance=$dp m")
  if [ "$series" = C5.2 ]; then
    sets+=(--set "flyby.effects=[self_gravity, friction, rolling, twisting, cohesion, stellar_tide]"
           --set flyby.material.cohesion_preset=C5.2)
  fi
  if nice -n 5 "$BIN" -q run configs/fig1_dp3.5e8.yaml --out "$out" "${sets[@]}" > "$out.log" 2>&1; then
    echo "sweep: $series d_p = $dp done ($(grep -o 'steps in [^)]*' "$out.log" | tail -1))"
  else
    echo "sweep: $series d_p = $dp FAILED (see $out.log)"; tail -3 "$out.log"
  fi
}
dirs=()
for dp in $DP_C0; do dirs+=("C0|$dp"); done
for dp in $DP_C5; do dirs+=("C5.2|$dp"); done
for d in "${dirs[@]}"; do
  while (( $(jobs -rp | wc -l) >= JOBS )); do sleep 2; done
  run_one "${d%%|*}" "${d##*|}" &
done
wait
/usr/bin/python3 - "$ROOT" "$AGG" <<'PY' | tee "$ROOT/table.txt"
import glob, math, os, sys
import h5py, numpy as np
G = 6.6743e-11
def d_str(ms, rho, R, phi_deg, C):
    sp = math.sin(math.radians(phi_deg))
    s = 2 * sp / (math.sqrt(3) * (3 - sp))
    return (math.sqrt(3) / (4 * math.pi)) ** (1 / 3) * (5 * C / (4 * math.pi * G * R**2 * rho**2) + s) ** (-1 / 3) * (ms / rho) ** (1 / 3)
def c_over_a(pos, m, r):
    # The equivalent uniform ellipsoid of the spheres' inertia tensor (own inertia
    # 2/5 m r^2 included), as the flyby's fragment table computes it.
    d = pos - (m[:, None] * pos).sum(0) / m.sum()
    I = (m[:, None, None] * ((d * d).sum(1)[:, None, None] * np.eye(3) - d[:, :, None] * d[:, None, :])).sum(0)
    I += 0.4 * (m * r**2).sum() * np.eye(3)
    i1, i2, i3 = np.sort(np.linalg.eigvalsh(I))
    return math.sqrt((i1 + i2 - i3) / (i2 + i3 - i1))
with h5py.File(sys.argv[2], "r") as f:
    ca0 = c_over_a(f["particles/position"][()], f["particles/mass"][()], f["particles/radius"][()])
rows = []
for path in glob.glob(os.path.join(sys.argv[1], "*_dp*/dem.h5")):
    series = os.path.basename(os.path.dirname(path)).split("_dp")[0]
    with h5py.File(path, "r") as f:
        a = f.attrs
        mass, count = f["fragments/mass"][()], f["fragments/count"][()]
        big = int(np.argmax(mass))
        rows.append((series, float(a["periastron_distance"]), float(mass[big] / a["body_mass"]),
                     float(f["fragments/c_over_a"][big]), int(np.sum(count >= 2)), float(a["wall_time"]),
                     float(a["body_mass"]), float(a["star_mass"])))
if not rows:
    sys.exit("sweep: no runs found")
rows.sort()
# The closed form at the paper's phi = 35 deg with the series' bulk cohesion C
# (C5.2: 5.2 Pa; C0: 0). R_p from the pile's mass at rho_p = 2000 kg/m^3.
C_of = {"C0": 0.0, "C5.2": 5.2}
print("Initial pile c/a %.3f; failed = largest fragment's c/a < %.3f" % (ca0, 0.9 * ca0))
print("| series | d_p (m) | largest fragment (mass) | its c/a | fragments (>= 2 spheres) | survives whole (>= 90%) | failed (deformed) | wall (s) |")
print("|---|---|---|---|---|---|---|---|")
for s, dp, big, ca, n, wall, _, _ in rows:
    print("| %s | %.2e | %.3f | %.2f | %d | %s | %s | %.0f |" % (s, dp, big, ca, n, "yes" if big >= 0.9 else "no",
                                                           "yes" if ca < 0.9 * ca0 else "no", wall))
def bracket(sr, broke):
    lo = max((r[1] for r in sr if broke(r)), default=float("nan"))
    hi = min((r[1] for r in sr if not broke(r) and not r[1] < lo), default=float("nan"))
    return lo, hi
for s in sorted({r[0] for r in rows}):
    sr = [r for r in rows if r[0] == s]
    ms, M, rho = sr[0][7], sr[0][6], 2000.0
    R = (3 * M / (4 * math.pi * rho)) ** (1 / 3)
    d0, d1 = bracket(sr, lambda r: r[2] < 0.9)
    f0, f1 = bracket(sr, lambda r: r[3] < 0.9 * ca0)
    print("%s: loses >= 10%% at d_p <= %.2e m, whole at >= %.2e m; deforms at <= %.2e m, keeps its shape at >= %.2e m; "
          "closed form d_str(phi 35 deg, C %.1f Pa) = %.2e m" % (s, d0, d1, f0, f1, C_of.get(s, float("nan")),
                                                               d_str(ms, rho, R, 35.0, C_of.get(s, float("nan")))))
PY
