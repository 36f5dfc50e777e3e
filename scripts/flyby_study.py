#!/usr/bin/python3
"""Fragment statistics of flyby runs side by side (the flyby's physics checks and the
accuracy-versus-time study).

    /usr/bin/python3 scripts/flyby_study.py RUN_DIR_OR_DEM_H5_OR_TABLE_CSV ... [--min-count 5] [--csv FILE]

For each dem.h5: particles, steps, time step, wall time; number of fragments (>= 2
particles), the largest fragment's mass fraction, fragments with >= --min-count
particles and their median / minimum c/a and effective spin periods; escaping
fragments (count, mass fraction, and the largest escaping fragment's mass fraction,
largest_esc) and the largest f_E. Fragments follow the run's rule
(dem.h5 `fragment_min_spheres`); every f_E statistic is over them, and the single
spheres' largest f_E is reported apart (max_fE_singles).

Ejection check (docs/model.md, paper Methods "Ejection condition"): a fragment's
energy change Delta E = E' - E_0 is set by its offset at periastron and hardly depends
on e_0 when 1 - e_0 << 1, so it escapes when Delta E > |E_0| = G M_s (1 - e_0) / (2 d_p).
The run's largest Delta E gives the critical (1 - e_0) below which some fragment
escapes; the paper's estimate is (1 + 2f) R_p / d_p with f ~ 1. Both are printed.

A committed fragment table (docs/data/*_fragments.csv) gives the same fragment
columns; it has no particles' radius (so no paper estimate), steps or wall time.

--shapes adds a second table, the Fig. 2 shape statistics of docs/flyby_results.md: over
the paper's fragments (fragments of >= --minimum-mass kg, default 1e6) their number, c/a
quartiles and minimum, how many have c/a < 0.3 and < 0.2; over fragments of >=
--min-count spheres the share that tumbles (|lambda| < 0.9) and the median spin period;
the fragments of >= 100 spheres, their share of the mass and median c/a; the five
largest fragments' mass fractions.
"""
import argparse
import math
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import tidalfrag  # noqa: E402  (python/tidalfrag: savefig/replaced never write through a link)

G = 6.6743e-11


def load(path):
    if os.path.isdir(path):
        path = os.path.join(path, "dem.h5")
    with h5py.File(path, "r") as f:
        a = dict(f.attrs)
        fr = {k: f["fragments/" + k][()] for k in f["fragments"].keys()
              if f["fragments/" + k].ndim == 1}
        n = f["particles/radius"].shape[0]
    return path, a, fr, n


def load_table(path):
    """A committed fragment table (docs/data/*.csv, scripts/plot_dem.py write_table): the
    fragment columns and the orbit, no particles, steps or wall time. Every sphere is in
    one row, so the rows' masses sum to the body's."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import plot_dem
    d = plot_dem.load_table(path)
    fr = {c: d[c] for c in plot_dem.TABLE_COLUMNS}
    a = {"body_mass": float(np.sum(d["mass"])), "eccentricity": d["eccentricity"],
         "periastron_distance": d["periastron_distance"], "fragment_min_spheres": d["min_spheres"]}
    return path, a, fr, int(np.sum(d["count"]))


def fragment_rows(a, fr):
    """Rows that are fragments by the run's rule (dem.h5 `fragment_min_spheres`, default 2):
    every f_E statistic is over these; single spheres are reported apart."""
    return fr["count"] >= int(a.get("fragment_min_spheres", 2))


def critical_one_minus_e0(a, fr, rows=None):
    """The (1 - e_0) below which the run's most energised fragment escapes (over `rows`,
    default the fragments by the run's rule)."""
    rows = fragment_rows(a, fr) if rows is None else rows
    if not np.any(rows):
        return float("nan")
    if "reference_energy" not in a:  # a table: f_E = Delta E / |E_0|, |E_0| prop. to (1 - e_0)
        return float(np.nanmax(fr["energy_change_fraction"][rows])) * (1.0 - a["eccentricity"])
    # Delta E per unit mass (J/kg) = f_E |E_0|; for a parabolic reference use E' itself.
    delta_e = fr["orbital_energy"][rows] - a["reference_energy"]
    return 2.0 * a["periastron_distance"] * np.max(delta_e) / (G * a["star_mass"])


def row_name(path):
    """A table's label (docs/data/LABEL_fragments.csv) or the run's directory."""
    if path.endswith("_fragments.csv"):
        return os.path.basename(path)[:-len("_fragments.csv")]
    return os.path.basename(os.path.dirname(os.path.abspath(path)))


def load_any(path):
    """A dem.h5 (or its run directory) or a committed .csv table: (path, attrs, fragments, N)."""
    return load_table(path) if path.endswith(".csv") else load(path)


def row(path, min_count):
    return row_of(load_any(path), min_count)


def row_of(loaded, min_count):
    """The main table's row of one loaded run (load_any)."""
    path, a, fr, n = loaded
    mass, count = fr["mass"], fr["count"]
    total = a["body_mass"]
    multi = fragment_rows(a, fr)
    big = multi & (count >= min_count)
    ca = fr["c_over_a"][big]
    period_h = fr["effective_spin_period"][big] / 3600.0
    esc = fr["escaping"] > 0.5
    f_e = fr["energy_change_fraction"]
    e0 = a["eccentricity"]
    dp = a["periastron_distance"]
    crit = critical_one_minus_e0(a, fr)
    # (1 + 2f) R_p / d_p, f = 1; a `tidalfrag fragments` file of a snapshot has no R_p,
    # steps or wall time (NaN in the table).
    nan = float("nan")
    paper = 3.0 * a.get("body_radius", nan) / dp
    return {
        "run": row_name(path),
        "N": n,
        "steps": int(a["steps"]) if "steps" in a else -1,
        "dt_s": a.get("time_step", nan),
        "wall_s": a.get("wall_time", nan),
        "fragments": int(np.sum(multi)),
        "largest": float(np.max(mass) / total),
        "n_big": int(np.sum(big)),
        "median_ca": float(np.median(ca)) if ca.size else float("nan"),
        "min_ca": float(np.min(ca)) if ca.size else float("nan"),
        "n_ca_lt_0.3": int(np.sum(ca < 0.3)),
        "P_h_range": "%.1f-%.1f" % (np.min(period_h), np.max(period_h)) if period_h.size else "-",
        "escaping": int(np.sum(esc & multi)),
        "esc_mass": float(np.sum(mass[esc]) / total),
        "largest_esc": float(np.max(mass[esc & multi]) / total) if np.any(esc & multi) else 0.0,
        "max_fE": float(np.nanmax(f_e[multi])) if np.any(np.isfinite(f_e[multi])) else float("nan"),
        "max_fE_singles": float(np.nanmax(f_e[~multi])) if np.any(np.isfinite(f_e[~multi])) else float("nan"),
        "1-e0": 1.0 - e0,
        "crit_1-e0": crit,
        "paper_crit": paper,
    }


def shape_row(loaded, min_count, minimum_mass):
    """The Fig. 2 shape statistics of one loaded run (load_any; --shapes)."""
    path, a, fr, _ = loaded
    multi = fragment_rows(a, fr)
    count, mass, ca = fr["count"], fr["mass"], fr["c_over_a"]
    total = a["body_mass"]
    paper = multi & (mass >= minimum_mass)
    shaped = multi & (count >= min_count)
    hundred = multi & (count >= 100)
    nan = float("nan")
    q25, q50, q75 = np.percentile(ca[paper], [25, 50, 75]) if np.any(paper) else (nan, nan, nan)
    largest = np.sort(mass[multi])[::-1][:5] / total
    return {
        "run": row_name(path),
        "paper_fragments": int(np.sum(paper)),
        "ca_q25": float(q25), "ca_median": float(q50), "ca_q75": float(q75),
        "ca_min": float(np.min(ca[paper])) if np.any(paper) else nan,
        "n_ca_lt_0.3": int(np.sum(ca[paper] < 0.3)),
        "n_ca_lt_0.2": int(np.sum(ca[paper] < 0.2)),
        "tumbling": float(np.mean(np.abs(fr["rotation_index"][shaped]) < 0.9)) if np.any(shaped) else nan,
        "P_median_h": float(np.median(fr["effective_spin_period"][shaped]) / 3600.0) if np.any(shaped) else nan,
        "n_100": int(np.sum(hundred)),
        "mass_100": float(np.sum(mass[hundred]) / total),
        "median_ca_100": float(np.median(ca[hundred])) if np.any(hundred) else nan,
        "largest_5": "/".join("%.3f" % x for x in largest),
    }


def print_table(rows, fmt, csv_path=None):
    keys = list(rows[0].keys())
    cells = [[(fmt.get(k, "%s") % r[k]) for k in keys] for r in rows]
    widths = [max(len(k), *(len(c[i]) for c in cells)) for i, k in enumerate(keys)]
    print("  ".join(k.rjust(w) for k, w in zip(keys, widths)))
    for c in cells:
        print("  ".join(v.rjust(w) for v, w in zip(c, widths)))
    if csv_path:
        with tidalfrag.replaced(csv_path) as out:  # never through a planted link
            out.write(",".join(keys) + "\n")
            for c in cells:
                out.write(",".join(c) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--min-count", type=int, default=5, help="particles a fragment needs for shape statistics")
    ap.add_argument("--csv", help="also write the table as CSV")
    ap.add_argument("--shapes", action="store_true", help="also print the Fig. 2 shape statistics")
    ap.add_argument("--shapes-csv", help="also write the shape table as CSV (implies --shapes)")
    ap.add_argument("--minimum-mass", type=float, default=1e6,
                    help="kg a fragment needs to count among the paper's fragments (--shapes; default 1e6)")
    args = ap.parse_args()
    rows, shapes = [], []
    for r in args.runs:
        try:
            loaded = load_any(r)
            rows.append(row_of(loaded, args.min_count))
            if args.shapes or args.shapes_csv:
                shapes.append(shape_row(loaded, args.min_count, args.minimum_mass))
        except (OSError, KeyError) as e:
            print("flyby_study: %s: %s" % (r, e), file=sys.stderr)
    if not rows:
        return 2
    fmt = {"dt_s": "%.2e", "wall_s": "%.0f", "largest": "%.3f", "median_ca": "%.2f", "min_ca": "%.2f",
           "esc_mass": "%.3f", "largest_esc": "%.3f", "max_fE": "%.2f", "max_fE_singles": "%.2f", "1-e0": "%.1e", "crit_1-e0": "%.2e", "paper_crit": "%.2e"}
    print_table(rows, fmt, args.csv)
    if shapes:
        print()
        shape_fmt = {k: "%.3f" for k in ("ca_q25", "ca_median", "ca_q75", "ca_min", "tumbling", "mass_100",
                                          "median_ca_100")}
        shape_fmt["P_median_h"] = "%.1f"
        print_table(shapes, shape_fmt, args.shapes_csv)
    return 0


if __name__ == "__main__":
    sys.exit(main())
