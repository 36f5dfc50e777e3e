#!/usr/bin/python3
"""The ejection map (docs/ejection.md): the critical 1 - e_0 of the first escaper and the
escaping mass fraction as a function of 1 - e_0, per sweep point over its piles.

    /usr/bin/python3 scripts/ejection_map.py SWEEP_DIR ... [--csv FILE] [--plot PNG]

Each SWEEP_DIR holds one point folder per run (`tidalfrag sweep configs/sweep_ejection_*.yaml`);
a point's pile is the `seedN` in its name, and the rest of the name is the point. For
each run, from dem.h5 (docs/model.md section 2, paper Methods "Ejection condition"): a
fragment's energy change Delta E = f_E |E_0| is set at separation and hardly depends on
e_0 when 1 - e_0 << 1, with |E_0| = G M_s (1 - e_0)/(2 d_p); so at another 1 - e_0 = x
a fragment escapes when f_E (1 - e_0,run) > x. Fragments follow the run's rule
(`fragment_min_spheres`); single spheres are counted apart. Columns: the point, the piles,
the critical 1 - e_0 (mean and range over the piles), the paper's (1 + 2f) R_p/d_p with
f = 1, and the escaping mass fraction at x = 1e-6, 1e-7, 1e-8 and in the limit x -> 0
(every fragment that gained energy).
"""
import argparse
import collections
import csv
import glob
import os
import re
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flyby_study  # noqa: E402
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import tidalfrag  # noqa: E402  (tidalfrag.replaced: a fresh temporary renamed over the target, never a link)

XS = (1e-6, 1e-7, 1e-8)


def run_row(dem_path):
    path, a, fr, n = flyby_study.load(dem_path)
    frag = flyby_study.fragment_rows(a, fr)
    one_minus_e0 = 1.0 - a["eccentricity"]
    f_e = fr["energy_change_fraction"]
    threshold = f_e * one_minus_e0  # escapes at x when threshold > x
    mass = fr["mass"] / a["body_mass"]
    r = {"crit": flyby_study.critical_one_minus_e0(a, fr),
         "paper": 3.0 * a.get("body_radius", float("nan")) / a["periastron_distance"],
         "max_fE": float(np.nanmax(f_e[frag])) if np.any(frag) else float("nan"),
         "max_fE_singles": float(np.nanmax(f_e[~frag])) if np.any(~frag) else float("nan"),
         "limit": float(np.sum(mass[frag & (f_e > 0)]))}
    for x in XS:
        r[x] = float(np.sum(mass[frag & (threshold > x)]))
    with h5py.File(path, "r") as f:
        w = np.asarray(f["initial_spin"][()]) if "initial_spin" in f else None
    if w is not None and np.linalg.norm(w) > 0:  # about the orbit normal +z: prograde
        r["spin"] = "%s P = %.3g h" % ("prograde" if w[2] > 0 else "retrograde", 2 * np.pi / np.linalg.norm(w) / 3600)
    r["curve_x"] = np.logspace(-10, -5, 101)
    r["curve"] = np.array([np.sum(mass[frag & (threshold > x)]) for x in r["curve_x"]])
    return r


def point_name(folder):
    """(point, pile) of a sweep point folder: the point is its name less the base and the
    aggregate key (either naming of the points); the pile is the `seedN` of the aggregate
    the run read (its scene.resolved.yaml, else the folder name)."""
    name = os.path.basename(folder.rstrip("/"))
    parts = [p for p in name.split("__")[1:] if not re.match(r"(inputs\.)?aggregate=", p)]
    point = "__".join(parts) or "base"
    source = name
    resolved = os.path.join(folder, "scene.resolved.yaml")
    if os.path.exists(resolved):
        with open(resolved) as f:
            source = " ".join(line for line in f if "aggregate" in line) or name
    pile = re.search(r"seed(\d+)", source)
    return point, int(pile.group(1)) if pile else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweeps", nargs="+")
    ap.add_argument("--csv")
    ap.add_argument("--plot")
    a = ap.parse_args()
    points = collections.OrderedDict()
    for sweep in a.sweeps:
        for dem in sorted(glob.glob(os.path.join(sweep, "*", "dem.h5"))):
            point, pile = point_name(os.path.dirname(dem))
            r = run_row(dem)
            if "spin" in r and point.startswith(("initial_spin", "flyby.initial_spin")):
                point = "initial spin " + r["spin"]
            points.setdefault((os.path.basename(sweep.rstrip("/")), point), {})[pile] = r
    if not points:
        print("ejection_map: no finished runs (dem.h5) under " + " ".join(a.sweeps), file=sys.stderr)
        return 1
    header = ["sweep", "point", "piles", "crit_1-e0_mean", "crit_1-e0_min", "crit_1-e0_max", "paper_3Rp/dp",
              "max_fE_fragments", "max_fE_singles"] + [f"esc_mass_at_{x:g}" for x in XS] + ["esc_mass_limit"]
    rows = []
    for (sweep, point), piles in points.items():
        runs = [piles[k] for k in sorted(piles)]
        crit = np.array([r["crit"] for r in runs])
        rows.append([sweep.replace("sweep_ejection_", ""), point, ",".join(map(str, sorted(piles))),
                     np.mean(crit), np.min(crit), np.max(crit), runs[0]["paper"],
                     max(r["max_fE"] for r in runs), max(r["max_fE_singles"] for r in runs)]
                    + [np.mean([r[x] for r in runs]) for x in XS] + [np.mean([r["limit"] for r in runs])])
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for r in rows:
        print("| " + " | ".join(f"{v:.3g}" if isinstance(v, float) else str(v) for v in r) + " |")
    if a.csv:
        os.makedirs(os.path.dirname(os.path.abspath(a.csv)), exist_ok=True)
        with tidalfrag.replaced(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(header)
            w.writerows(rows)
    if a.plot:
        import figure_style as style  # the shared look; writes through a fresh temporary, never a link
        fig, ax = style.subplots(style.DOUBLE, 3.4)
        styles = ["-", "--", "-.", ":"]
        for n, ((sweep, point), piles) in enumerate(points.items()):
            runs = [piles[k] for k in sorted(piles)]
            curve = np.mean([r["curve"] for r in runs], axis=0)
            # 10 colours, then the next line style: no two curves alike
            ax.plot(runs[0]["curve_x"], curve, ls=styles[(n // 10) % 4], label=f"{point} ({len(runs)} piles)")
        ax.set_xscale("log")
        ax.set_xlabel("1 - e$_0$ (eccentricity of the parent's orbit)")
        ax.set_ylabel("escaping mass fraction (fragments)")
        ax.axvline(1e-6, color="0.6", lw=0.8, ls=":")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
        style.save(fig, a.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
