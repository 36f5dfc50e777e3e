#!/usr/bin/python3
"""Why the tidal energy spread of a flyby stays below the paper's estimate, measured
from a run's snapshots (docs/ejection.md, "The mechanism, measured").

    /usr/bin/python3 scripts/flyby_mechanism.py RUN_DIR [RUN_DIR ...] [--labels a,b]
        [--csv TABLE.csv] [--plot FIGURE.png]

RUN_DIR is a flyby output folder with dense snapshots (configs/flyby_mechanism.yaml
takes one every 0.05 h from -1.5 h to +1 h). For every snapshot, over all spheres:
  - the spin about the z axis (the orbit normal), omega = I^-1 L, as a fraction f of the
    orbital angular rate at periastron, Omega_p = V_p/d_p (the paper's "f");
  - the extent: the semi-axes a >= b >= c of the ellipsoid with the same inertia,
    a_i = sqrt(5 (I_j + I_k - I_i) / (2 M)), as a/R_p and c/a;
  - the lag of the long axis behind the star direction, in the orbit plane, in degrees
    (positive: the long axis trails the turning star direction; folded into (-90, 90]);
  - the mass fraction of the largest touching group.
For the fragment with the largest energy gain (fragments of the scene's minimum sphere
count, from dem.h5), at the first snapshot where it no longer touches the largest group
(its separation), the energy change Delta E = E' - E_0 of its centre of mass, in units
of |E_0|, splits exactly into
    potential       mu (1/|R_0| - 1/|R_0 + x|)        (where it sits in the star's field)
    rigid rotation  V_0 . (omega x (x - x_c))          (the whole body's spin carried it)
    streaming       V_0 . (u - u_c - omega x (x - x_c)) (motion beyond rigid rotation)
    bulk + square   V_0 . u_c + |u|^2/2                 (centre-of-mass drift; tiny)
with (R_0, V_0) the reference orbit at that time, (x, u) the fragment's offsets and
(x_c, u_c) those of all spheres. Beside it, the paper's estimate with the measured
numbers: f_E = 2 (1 + 2 f) r_f / (d_p (1 - e_0)), r_f the fragment's distance from the
centre along the anti-star direction at separation (docs/model.md section 2)."""
import argparse
import csv
import glob
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import tidalfrag  # noqa: E402  (tidalfrag.replaced: a fresh temporary renamed over the target, never a link)

try:
    import h5py
except ImportError:
    sys.exit("flyby_mechanism.py needs h5py (Debian: apt-get install python3-h5py)")


# ---- The reference orbit (core/kepler.hpp: periastron along +x, orbit in the x-y plane,
# angular momentum along +z), by universal variables so e_0 -> 1 stays exact. ----------
def stumpff_c2(z):
    if abs(z) < 1e-4:
        return 0.5 - z / 24.0 + z * z / 720.0
    if z > 0:
        return (1.0 - math.cos(math.sqrt(z))) / z
    return (math.cosh(math.sqrt(-z)) - 1.0) / (-z)


def stumpff_c3(z):
    if abs(z) < 1e-4:
        return 1.0 / 6.0 - z / 120.0 + z * z / 5040.0
    if z > 0:
        s = math.sqrt(z)
        return (s - math.sin(s)) / s ** 3
    s = math.sqrt(-z)
    return (math.sinh(s) - s) / s ** 3


def kepler_state(mu, q, e, t):
    """Position and velocity at time t since periastron (s)."""
    alpha = (1.0 - e) / q
    vp = math.sqrt(mu * (1.0 + e) / q)
    sqmu = math.sqrt(mu)
    # sqrt(mu) t = (1 - alpha q) chi^3 c3(alpha chi^2) + q chi   (radial velocity 0 at t = 0)
    chi = sqmu * t / q
    for _ in range(60):
        z = alpha * chi * chi
        c2, c3 = stumpff_c2(z), stumpff_c3(z)
        f = (1.0 - alpha * q) * chi ** 3 * c3 + q * chi - sqmu * t
        step = f / ((1.0 - alpha * q) * chi * chi * c2 + q * (1.0 - z * c3))  # dF/dchi = r
        chi -= step
        if abs(step) <= 1e-15 * max(1.0, abs(chi)):
            break
    z = alpha * chi * chi
    c2, c3 = stumpff_c2(z), stumpff_c3(z)
    r0 = np.array([q, 0.0, 0.0])
    v0 = np.array([0.0, vp, 0.0])
    fl = 1.0 - chi * chi / q * c2
    gl = t - chi ** 3 * c3 / sqmu
    R = fl * r0 + gl * v0
    rn = np.linalg.norm(R)
    fdot = sqmu / (rn * q) * (z * chi * c3 - chi)
    gdot = 1.0 - chi * chi / rn * c2
    return R, fdot * r0 + gdot * v0


# ---- Rigid-body measures of a set of spheres ------------------------------------------
def inertia_tensor(m, x):
    r2 = np.einsum("ij,ij->i", x, x)
    return np.einsum("i,i->", m, r2) * np.eye(3) - np.einsum("i,ij,ik->jk", m, x, x)


def body_measures(m, x, u):
    """Centre, spin vector, semi-axes (a >= b >= c) and long-axis direction."""
    M = m.sum()
    xc = (m[:, None] * x).sum(0) / M
    uc = (m[:, None] * u).sum(0) / M
    dx, du = x - xc, u - uc
    inertia = inertia_tensor(m, dx)
    L = (m[:, None] * np.cross(dx, du)).sum(0)
    omega = np.linalg.solve(inertia, L)
    moments, axes = np.linalg.eigh(inertia)  # ascending: the long axis has the smallest
    i1, i2, i3 = moments
    semi = np.sqrt(np.maximum(5.0 / (2.0 * M) * np.array([i2 + i3 - i1, i1 + i3 - i2, i1 + i2 - i3]), 0.0))
    return xc, uc, omega, semi, axes[:, 0]


def fold_half_turn(deg):
    """An axis has no sign: fold an angle into (-90, 90]."""
    folded = (deg + 90.0) % 180.0 - 90.0  # in [-90, 90)
    return 90.0 if folded == -90.0 else folded


def potential_term(mu, R0, x):
    """mu (1/|R0| - 1/|R0 + x|) without cancellation (as in dem/flyby/fragments.cpp)."""
    r0 = np.linalg.norm(R0)
    qq = x.dot(2.0 * R0 + x) / (r0 * r0)
    s = math.sqrt(1.0 + qq)
    return mu / r0 * qq / ((1.0 + s) * s)


def read_snapshots(run):
    files = sorted(glob.glob(os.path.join(run, "dem_snapshots", "snapshot_*.h5")))
    out = []
    for path in files:
        with h5py.File(path, "r") as f:
            out.append((float(f.attrs["time"]), f["particles/mass"][()], f["particles/position"][()],
                        f["particles/velocity"][()], f["particles/fragment"][()]))
    out.sort(key=lambda s: s[0])
    return out


def analyse(run):
    with h5py.File(os.path.join(run, "dem.h5"), "r") as f:
        a = f.attrs
        mu = float(a["reference_gravitational_parameter"])
        q, e = float(a["periastron_distance"]), float(a["eccentricity"])
        R_p, E0 = float(a["body_radius"]), float(a["reference_energy"])
        min_spheres = int(a["fragment_min_spheres"])
        fe = f["fragments/energy_change_fraction"][()]
        count = f["fragments/count"][()]
        label = f["particles/fragment"][()]
        spin0 = f["initial_spin"][()] if "initial_spin" in f else np.zeros(3)
    snaps = read_snapshots(run)
    if len(snaps) < 3:
        sys.exit("flyby_mechanism.py: %s has %d snapshots; run configs/flyby_mechanism.yaml" % (run, len(snaps)))
    omega_p = math.sqrt(mu * (1.0 + e) / q) / q
    frag = np.where(count >= min_spheres)[0]
    top = frag[np.argmax(fe[frag])]
    members = label == top

    rows, separation = [], None
    for t, m, x, u, group in snaps:
        R0, V0 = kepler_state(mu, q, e, t)
        xc, uc, omega, semi, long_axis = body_measures(m, x, u)
        star = -R0 / np.linalg.norm(R0)
        lag = fold_half_turn(math.degrees(math.atan2(star[1], star[0]) - math.atan2(long_axis[1], long_axis[0])))
        groups, sizes = np.unique(group, return_counts=True)
        masses = np.array([m[group == g].sum() for g in groups])
        largest = groups[np.argmax(masses)]
        top_groups, top_counts = np.unique(group[members], return_counts=True)
        top_group = top_groups[np.argmax(top_counts)]
        row = {"time_h": t / 3600.0, "f_spin": omega[2] / omega_p, "a_over_Rp": semi[0] / R_p,
               "c_over_a": semi[2] / semi[0], "lag_deg": lag, "largest_mass_fraction": masses.max() / m.sum(),
               "groups": len(groups)}
        mt = m[members]
        xf = (mt[:, None] * x[members]).sum(0) / mt.sum()
        uf = (mt[:, None] * u[members]).sum(0) / mt.sum()
        rigid = np.cross(omega, xf - xc)
        terms = {"potential": potential_term(mu, R0, xf), "rigid_rotation": V0.dot(rigid),
                 "streaming": V0.dot(uf - uc - rigid), "bulk_and_square": V0.dot(uc) + 0.5 * uf.dot(uf)}
        row.update({"top_" + k: v / abs(E0) for k, v in terms.items()})
        row["top_delta_E"] = sum(terms.values()) / abs(E0)
        rows.append(row)
        if separation is None and top_group != largest:
            r_f = (xf - xc).dot(-star)  # along the anti-star direction
            separation = {"time_h": t / 3600.0, "f_spin": row["f_spin"], "lag_deg": lag,
                          "r_f_over_Rp": r_f / R_p, "spheres": int(members.sum()),
                          "fE_final": float(fe[top]),
                          "fE_paper_measured": 2.0 * (1.0 + 2.0 * row["f_spin"]) * r_f / (q * (1.0 - e)),
                          "fE_paper_half_radius": 2.0 * (1.0 + 2.0 * row["f_spin"]) * 0.5 * R_p / (q * (1.0 - e))}
            separation.update({k: row["top_" + k] for k in terms})
            separation["sum"] = row["top_delta_E"]
    return {"rows": rows, "separation": separation, "spin0": spin0, "omega_p": omega_p}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--labels", default="")
    ap.add_argument("--csv", default="")
    ap.add_argument("--plot", default="")
    args = ap.parse_args()
    labels = args.labels.split(",") if args.labels else [os.path.basename(os.path.normpath(r)) for r in args.runs]
    if len(labels) != len(args.runs):
        sys.exit("flyby_mechanism.py: %d labels for %d runs" % (len(labels), len(args.runs)))
    results = [analyse(r) for r in args.runs]

    keys = ["time_h", "f_spin", "a_over_Rp", "c_over_a", "lag_deg", "largest_mass_fraction", "groups",
            "top_potential", "top_rigid_rotation", "top_streaming", "top_delta_E"]
    for label, res in zip(labels, results):
        print("== %s (Omega_p = %.3e rad/s)" % (label, res["omega_p"]))
        print("  ".join("%10s" % k for k in keys))
        for row in res["rows"]:
            if abs(row["time_h"] * 4 - round(row["time_h"] * 4)) < 1e-3:  # every 0.25 h
                print("  ".join("%10.3f" % row[k] if k != "groups" else "%10d" % row[k] for k in keys))
        s = res["separation"]
        if s is None:
            print("  the top fragment never separates within the snapshots")
            continue
        print("  top fragment (%d spheres) separates at %+.2f h: f = %.3f, lag %.1f deg, r_f = %.3f R_p"
              % (s["spheres"], s["time_h"], s["f_spin"], s["lag_deg"], s["r_f_over_Rp"]))
        print("  Delta E / |E_0| = potential %+.3f + rigid rotation %+.3f + streaming %+.3f + bulk %+.4f = %+.3f"
              " (dem.h5 f_E at the end: %.3f)" % (s["potential"], s["rigid_rotation"], s["streaming"],
                                                  s["bulk_and_square"], s["sum"], s["fE_final"]))
        print("  paper's estimate 2(1+2f) r_f/(d_p(1-e_0)) with the measured f and r_f: %.3f; with r_f = R_p/2: %.3f"
              % (s["fE_paper_measured"], s["fE_paper_half_radius"]))

    if args.csv:
        with tidalfrag.replaced(args.csv, "w", newline="") as out:
            w = csv.writer(out)
            w.writerow(["run"] + keys)
            for label, res in zip(labels, results):
                for row in res["rows"]:
                    w.writerow([label] + ["%.6g" % row[k] for k in keys])
    if args.plot:
        plot(labels, results, args.plot)


def plot(labels, results, path):
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import figure_style as style  # the shared look; writes through a fresh temporary, never a link
    fig, ax = style.subplots(style.DOUBLE, 7.8, 3, 2)
    panels = [("f_spin", "spin / orbital rate at periastron, f"), ("a_over_Rp", "long semi-axis a / R_p"),
              ("lag_deg", "long-axis lag behind the star (deg)"), ("c_over_a", "c/a of all spheres"),
              ("largest_mass_fraction", "largest group (mass fraction)")]
    styles = ["-", "--", "-.", ":"]
    for n, (label, res) in enumerate(zip(labels, results)):
        t = np.array([r["time_h"] for r in res["rows"]])
        keep = t <= 1.0 + 1e-9
        col = lambda key: np.array([r[key] for r in res["rows"]])[keep]
        s = res["separation"]
        for a, (key, _) in zip(ax.flat, panels):
            line, = a.plot(t[keep], col(key), label=label)
            if s is not None and s["time_h"] <= 1.0:
                a.axvline(s["time_h"], color=line.get_color(), ls=":", lw=0.8)
        e = ax[2, 1]
        for key, colour, name in [("top_potential", "C2", "potential"), ("top_rigid_rotation", "C3", "rigid rotation"),
                                  ("top_streaming", "C4", "streaming"), ("top_delta_E", "k", "sum")]:
            e.plot(t[keep], col(key), color=colour, ls=styles[n % 4], label=name if n == 0 else None)
    for a, (_, title) in zip(ax.flat, panels + [(None, "top fragment: Delta E / |E_0|")]):
        a.set_xlabel("time since periastron (h)")
        a.set_ylabel(title)
        a.axvline(0.0, color="0.7", lw=0.6)
    ax[0, 0].axhline(1.0, color="0.5", ls="--", lw=0.8)
    ax[0, 0].text(-1.45, 0.95, "paper: f ~ 1", color="0.4", va="top")
    ax[0, 0].legend(title="dotted: top fragment separates", loc="upper right", bbox_to_anchor=(1.0, 0.94))
    ax[2, 1].axhline(1.0, color="0.5", ls="--", lw=0.8)
    ax[2, 1].text(-1.45, 1.05, "escape at 1 - e0 = 1e-6", color="0.4")
    ax[2, 1].legend(title=" / ".join("%s %s" % (styles[n % 4], l) for n, l in enumerate(labels)))
    style.save(fig, path)


if __name__ == "__main__":
    main()
