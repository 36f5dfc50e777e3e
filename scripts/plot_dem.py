#!/usr/bin/python3
"""Plots of a flyby's dem.h5 (paper Fig. 1 insets and Fig. 2 a, b).

    /usr/bin/python3 scripts/plot_dem.py out/fig1_dp3.5e8/dem.h5 [more dem.h5 ...] [-o DIR] [--largest 12]

For each file, named after the folder that holds it (out/fig1_dp3.5e8 -> fig1_dp3.5e8_*):

<name>_fragments.png: the --largest most massive fragments at the final time, one small
  panel each, like the fragment insets of the paper's Fig. 1. Each fragment's spheres
  are drawn at their true radius on the fragment's own a-c principal plane (long axis
  horizontal, short axis vertical, seen along the intermediate axis), with a scale bar;
  red escaping, blue bound; the dashed outline is the equivalent ellipse (a, c).
<name>_spin_vs_shape.png: effective spin period against c/a for the fragments of at
  least flyby.fragments.min_spheres spheres (dem.h5 fragment_min_spheres) and >= 1e6 kg,
  colour = rotation index lambda, marker area proportional to a (a size key beside the
  colour bar); the title counts what was left out.
<name>_mass_histogram.png: fragment masses on log bins over the data, escaping and bound
  stacked, whole-number counts, the 1e6 kg cut drawn where it falls among the data.

With several files the scatter panels are also put side by side in
spin_vs_shape_panels.png (Fig. 2 style). The whole debris stream (Fig. 1's main
panel) is drawn by scripts/plot_flyby_figures.py. Reads the artifact through the tidalfrag
Python package (python/tidalfrag, h5py underneath); numpy and matplotlib (Agg), in the
shared print-size style of scripts/figure_style.py.
"""
import argparse
import os
import sys

import numpy as np
from matplotlib.collections import PatchCollection
from matplotlib.patches import Circle, Ellipse

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # figure_style, when imported from elsewhere
import figure_style as style  # noqa: E402  (also puts python/, the tidalfrag package, on sys.path)
import tidalfrag  # noqa: E402  (python/tidalfrag: artifacts as numpy arrays, strings as str)

MIN_MASS = 1e6  # kg, the paper's threshold for Figs. 1-2
DEFAULT_MIN_SPHERES = 2  # core/fragment_rule.hpp: kDefaultFragmentMinSpheres


def fragment_mask(d):
    """Rows that are fragments under the rule recorded in dem.h5 (core/fragment_rule.hpp:
    at least flyby.fragments.min_spheres spheres); single spheres stay in the file."""
    return d["count"] >= d["min_spheres"]


def load(path):
    art = tidalfrag.load(path)
    # dem.h5, or `tidalfrag fragments` of a snapshot or checkpoint (the same particles/
    # and fragments/ layout, the state's time in `time`).
    if art.schema not in ("tidalfrag.dem", "tidalfrag.dem_fragments"):
        raise SystemExit(f"{path}: expected schema tidalfrag.dem or tidalfrag.dem_fragments, found {art.schema!r}")
    d = {name.split("/", 1)[1]: art[name] for name in art.names("fragments")}
    d["position"] = art["particles/position"]
    d["radius"] = art["particles/radius"]
    d["particle_mass"] = art["particles/mass"]
    d["fragment"] = art["particles/fragment"]
    d["end_time"] = float(art.attrs["end_time"] if "end_time" in art.attrs else art.attrs["time"])
    d["periastron_distance"] = float(art.attrs["periastron_distance"])
    d["eccentricity"] = float(art.attrs["eccentricity"])
    d["min_spheres"] = int(art.attrs.get("fragment_min_spheres", DEFAULT_MIN_SPHERES))
    d["is_fragment"] = fragment_mask(d)
    return d


# The per-fragment columns a Fig. 2 panel and the statistics table need, SI units.
TABLE_COLUMNS = ("count", "mass", "a", "b_over_a", "c_over_a", "effective_spin_period",
                 "rotation_index", "escaping", "energy_change_fraction")
TABLE_SETTINGS = ("min_spheres", "end_time", "periastron_distance", "eccentricity")


def write_table(d, path, label):
    """The fragment table (every row, single spheres included, and the rule that tells
    them apart) as a small CSV. The artifacts of an N = 20,000 run do not outlive the
    machine it ran on; committed tables (docs/data/) let a later run's Fig. 2 panel be
    drawn beside that one."""
    with tidalfrag.replaced(path) as f:  # never through a planted link
        f.write(f"# tidalfrag fragment table: {label}; kg, m, s (scripts/plot_dem.py write_table)\n")
        for key in TABLE_SETTINGS:
            f.write(f"# {key} = {d[key]!r}\n")
        f.write(",".join(TABLE_COLUMNS) + "\n")
        for row in zip(*(d[c] for c in TABLE_COLUMNS)):
            f.write(",".join(repr(int(v)) if c in ("count", "escaping") else repr(float(v))
                             for c, v in zip(TABLE_COLUMNS, row)) + "\n")


def load_table(path):
    """A table written by write_table, as the dict load() gives (no particles)."""
    settings, lines = {}, []
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, start=1):
            if line.startswith("#"):
                key, eq, value = line[1:].partition("=")
                if eq and key.strip() in TABLE_SETTINGS:
                    settings[key.strip()] = float(value)
            elif line.strip():
                lines.append((number, line.strip().split(",")))
    missing = [k for k in TABLE_SETTINGS if k not in settings]
    if not lines or tuple(lines[0][1]) != TABLE_COLUMNS or missing:
        raise SystemExit(f"{path}: not a fragment table (expected the header {','.join(TABLE_COLUMNS)} "
                         f"and the settings {', '.join(TABLE_SETTINGS)}; missing {missing or 'the header'})")
    rows = []
    for number, cells in lines[1:]:
        if len(cells) != len(TABLE_COLUMNS):
            raise SystemExit(f"{path}:{number}: {len(cells)} values, expected {len(TABLE_COLUMNS)}")
        try:
            rows.append([float(v) for v in cells])
        except ValueError as e:
            raise SystemExit(f"{path}:{number}: {e}") from None
    values = np.array(rows, dtype=float).reshape(len(rows), len(TABLE_COLUMNS))
    d = {c: values[:, k] for k, c in enumerate(TABLE_COLUMNS)}
    d["count"] = d["count"].astype(int)
    d["escaping"] = d["escaping"].astype(int)
    d["min_spheres"] = int(settings["min_spheres"])
    d["end_time"] = settings["end_time"]
    d["periastron_distance"] = settings["periastron_distance"]
    d["eccentricity"] = settings["eccentricity"]
    d["is_fragment"] = fragment_mask(d)
    return d


def load_any(path):
    """dem.h5 / `tidalfrag fragments` output (load) or a committed .csv table (load_table)."""
    return load_table(path) if path.endswith(".csv") else load(path)


def left_out_counts(d):
    """How many rows a spin-vs-shape panel does not draw: groups below the fragment rule,
    fragments below 1e6 kg."""
    return f"{int((~d['is_fragment']).sum())}, {int((d['is_fragment'] & (d['mass'] < MIN_MASS)).sum())}"


def left_out(d):
    """What a spin-vs-shape panel does not draw, in words."""
    small = "single spheres" if d["min_spheres"] == 2 else f"groups < {d['min_spheres']} spheres"
    n_small, n_light = left_out_counts(d).split(", ")
    return f"{n_small} {small}, {n_light} < 1e6 kg"


def spin_vs_shape(ax, d, title, say_left_out=True):
    """Only fragments under the recorded rule: a single sphere has c/a = 1 by
    construction and would stack up as a column at the right edge. Marker area is
    proportional to the semi-major axis a (style.marker_area, explained by the size
    legend of spin_vs_shape_figure). say_left_out: the title says what is not drawn
    (side-by-side panels say it once, below)."""
    keep = d["is_fragment"] & (d["mass"] >= MIN_MASS)
    period_h = d["effective_spin_period"][keep] / 3600.0
    sc = ax.scatter(d["c_over_a"][keep], period_h, c=d["rotation_index"][keep], cmap=style.ROTATION_CMAP,
                    vmin=-1, vmax=1, s=style.marker_area(d["a"][keep]), edgecolors="k", linewidths=0.3)
    ax.set_xlabel("axis ratio c/a")
    ax.set_ylabel("effective spin period T (h)")
    ax.set_yscale("log")
    style.plain_log_axis(ax, "y")  # hours as plain numbers at 1, 2, 3, 5 x 10^k
    ax.set_xlim(0, 1)
    n_kept = int(keep.sum())
    ax.set_title(f"{title}\n{n_kept} fragment{'' if n_kept == 1 else 's'}"
                 + (f" >= 1e6 kg\nnot shown: {left_out(d)}" if say_left_out else ""), loc="left")
    return sc


def heavy_a(d):
    """Semi-major axes (m) of the fragments a spin-vs-shape panel draws."""
    return d["a"][d["is_fragment"] & (d["mass"] >= MIN_MASS)]


def spin_vs_shape_figure(loaded, path, dpi=style.DPI):
    """Spin-vs-shape panels of one or more runs side by side (the paper's Fig. 2 a, b):
    one period axis, one colour bar, one size legend in a column of its own (it covers no
    data); with several panels one line below says what each leaves out."""
    n = len(loaded)
    fig = style.plt.figure(figsize=(min(style.DOUBLE, style.SINGLE * (0.75 + 0.5 * n)), 3.0))
    grid = fig.add_gridspec(1, n + 1, width_ratios=[1.0] * n + [0.3])
    axes = [fig.add_subplot(grid[0, 0])]
    axes += [fig.add_subplot(grid[0, k], sharey=axes[0]) for k in range(1, n)]
    sc = None
    for ax, (label, d) in zip(axes, loaded):
        sc = spin_vs_shape(ax, d, label, say_left_out=n == 1)
    for ax in axes[1:]:
        ax.set_ylabel("")
        ax.tick_params(labelleft=False)
    fig.colorbar(sc, ax=axes, label=style.ROTATION_LABEL, aspect=30)
    key = fig.add_subplot(grid[0, n])
    key.set_axis_off()
    style.size_legend(key, np.concatenate([heavy_a(d) for _, d in loaded]), loc="center left",
                      title="size:\na (m)", frameon=False)
    if n > 1:
        fig.supxlabel("fragments of >= 1e6 kg; not shown: groups below the fragment rule (single spheres), "
                      "fragments < 1e6 kg\n" + ";   ".join(f"{label}: {left_out_counts(d)}" for label, d in loaded),
                      fontsize=style.plt.rcParams["font.size"])
    style.save(fig, path, dpi=dpi)


def mass_histogram(ax, d, title):
    """Fragment masses on log bins over the data, escaping and bound stacked; whole-number
    counts; the 1e6 kg threshold of Figs. 1-2 drawn only where it falls among the data."""
    frag = d["is_fragment"]
    m = d["mass"][frag]
    if m.size == 0:
        ax.set_title(f"{title}: no fragment of >= {d['min_spheres']} spheres", loc="left")
        return
    lo, hi = m.min(), m.max()
    bins = np.logspace(np.log10(lo) - 0.05, np.log10(hi) + 0.05, 21)
    esc = d["escaping"][frag] == 1
    ax.hist([m[esc], m[~esc]], bins=bins, stacked=True, color=[style.ESCAPING, style.BOUND], edgecolor="k",
            linewidth=0.4, label=[f"escaping ({int(esc.sum())})", f"bound ({int((~esc).sum())})"])
    ax.set_xscale("log")
    ax.set_xlim(bins[0] / 1.3, bins[-1] * 1.3)
    if bins[0] / 1.3 <= MIN_MASS <= bins[-1] * 1.3:
        ax.axvline(MIN_MASS, color="k", ls="--", lw=0.8, label="1e6 kg (Figs. 1-2 cut)")
        note = ""
    else:
        note = "; all >= 1e6 kg" if lo >= MIN_MASS else "; all < 1e6 kg"
    style.integer_axis(ax, "y")
    ax.set_xlabel("fragment mass (kg)")
    ax.set_ylabel("fragments (count)")
    ax.set_title(f"{title}: {m.size} fragments of >= {d['min_spheres']} spheres{note}", loc="left")
    ax.legend(loc="upper left")


def principal_frame(x, r, m):
    """Centre of mass, principal axes and semi-axes (a >= b >= c) of a group of spheres.

    Inertia tensor about the centre of mass, each sphere's own 2/5 m r^2 included:
        I = sum_i m_i [(|e_i|^2 + 2/5 r_i^2) 1 - e_i e_i^T],  e_i = x_i - centre.
    Its eigenvalues A <= B <= C (numpy's eigh returns them ascending) belong to the long,
    intermediate and short axes; the equivalent uniform ellipsoid has
    a = sqrt(5 (B + C - A) / (2 M)), b = sqrt(5 (A + C - B) / (2 M)), c = sqrt(5 (A + B - C) / (2 M)),
    the definition of the fragment table's a, b, c."""
    M = m.sum()
    centre = (m[:, None] * x).sum(axis=0) / M
    e = x - centre
    own = (m * (e * e).sum(axis=1) + 0.4 * m * r ** 2).sum()
    inertia = own * np.eye(3) - (m[:, None, None] * e[:, :, None] * e[:, None, :]).sum(axis=0)
    (A, B, C), axes = np.linalg.eigh(inertia)
    semi = np.sqrt(np.clip(5.0 / (2.0 * M) * np.array([B + C - A, A + C - B, A + B - C]), 0.0, None))
    return centre, axes, semi


def nice_length(x):
    """The largest 1, 2 or 5 x 10^k not above x (a scale bar length)."""
    k = 10.0 ** np.floor(np.log10(x))
    return max(s * k for s in (1, 2, 5) if s * k <= x)


kg = style.sci  # 1.2e9 rather than 1.2e+09


def fragment_view(d, row):
    """One fragment's spheres on its a-c principal plane.

    Each member sphere is projected orthogonally onto the plane spanned by the long
    axis a (horizontal) and the short axis c (vertical): u = (x - centre) . e_a,
    w = (x - centre) . e_c. This is the view along the intermediate axis b, the one that
    shows both the elongation (a) and the flattening (c), so c/a reads off the panel.
    A sphere projects onto a disc of its own radius, so the circles are true to scale.
    Returns u, w, the coordinate along e_b (depth, towards the viewer), the radii and a, c."""
    members = np.nonzero(d["fragment"] == row)[0]
    x, r = d["position"][members], d["radius"][members]
    centre, axes, (a, _, c) = principal_frame(x, r, d["particle_mass"][members])
    local = (x - centre) @ axes          # columns: coordinates along e_a, e_b, e_c
    return local[:, 0], local[:, 2], local[:, 1], r, a, c


def view_extent(view):
    """Half-width that holds the spheres and the equivalent ellipse in a 2:1 panel."""
    u, w, _, r, a, c = view
    return 1.05 * max(np.abs(u).max() + r.max(), a, 2 * (np.abs(w).max() + r.max()), 2 * c)


def fragment_panel(ax, d, row, view, half):
    """Draws view (fragment_view) in a 2:1 panel of half-width half metres at equal aspect.
    Spheres are drawn from the far side (most negative b coordinate) to the near side
    and shaded lighter towards the viewer, so overlapping discs keep some depth."""
    u, w, depth, r, a, c = view
    base = np.array(style.ESCAPING if d["escaping"][row] == 1 else style.BOUND)
    span = np.ptp(depth)
    near = (depth - depth.min()) / span if span > 0 else np.zeros_like(depth)
    colours = base + (1.0 - base) * 0.55 * near[:, None]   # lighter = nearer the viewer
    order = np.argsort(depth)
    ax.add_collection(PatchCollection([Circle((u[i], w[i]), r[i]) for i in order],
                                      facecolor=colours[order], edgecolor="k", linewidth=0.25))
    ax.add_patch(Ellipse((0, 0), 2 * a, 2 * c, fill=False, ls="--", lw=0.6, color="0.3"))
    # A strip below the fragment holds the scale bar; no ticks, so no labels collide.
    ax.set_xlim(-half, half)
    ax.set_ylim(-0.68 * half, 0.5 * half)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    bar = nice_length(0.4 * half)
    y0 = -0.6 * half
    ax.plot([-0.95 * half, -0.95 * half + bar], [y0, y0], color="k", lw=1.5)
    ax.text(-0.95 * half + bar + 0.04 * half, y0, f"{bar:g} m", va="center")
    state = "escaping" if d["escaping"][row] == 1 else "bound"
    ax.set_title(f"#{row}: {len(u)} spheres, {kg(d['mass'][row])} kg\n"
                 f"c/a {d['c_over_a'][row]:.2f}, b/a {d['b_over_a'][row]:.2f}, {state}")


def fragments_figure(d, name, largest):
    """The largest fragments (rows sorted by mass), one panel each, all at one scale so
    their sizes compare as in the paper's Fig. 1 insets."""
    rows = np.nonzero(d["is_fragment"])[0]
    rows = rows[np.argsort(-d["mass"][rows], kind="stable")][:largest]
    views = [fragment_view(d, row) for row in rows]
    half = max((view_extent(v) for v in views), default=1.0)
    # Always four columns (unused panels blank), so the panels keep their size when
    # there are few fragments.
    ncol, nrow = 4, max(1, -(-len(rows) // 4))
    fig, axes = style.subplots(style.DOUBLE, 1.45 * nrow + 0.55, nrow, ncol, squeeze=False)
    for ax in axes.flat:
        ax.set_axis_off()
    for ax, row, view in zip(axes.flat, rows, views):
        ax.set_axis_on()
        fragment_panel(ax, d, row, view, half)
    n = int(d["is_fragment"].sum())
    if len(rows) == 0:
        axes[0, 0].text(0.5, 0.5, f"no fragment of >= {d['min_spheres']} spheres", ha="center",
                        transform=axes[0, 0].transAxes)
    fig.suptitle(f"{name}: the {len(rows)} most massive of {n} fragments (>= {d['min_spheres']} spheres), "
                 f"t = {d['end_time'] / 3600:.1f} h after periastron\n"
                 "each on its a-c principal plane, long axis horizontal; spheres and panels to one scale\n"
                 "red escaping, blue bound; dashed: the equivalent ellipse")
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("files", nargs="+")
    ap.add_argument("-o", "--output", default=None, help="output directory (default: beside each file)")
    ap.add_argument("--largest", type=int, default=12, help="fragments drawn in <name>_fragments.png")
    args = ap.parse_args()
    loaded = []
    for path in args.files:
        d = load(path)
        name = os.path.basename(os.path.dirname(os.path.abspath(path))) or "dem"
        out = args.output or os.path.dirname(os.path.abspath(path))
        os.makedirs(out, exist_ok=True)
        loaded.append((name, d))
        spin_vs_shape_figure([(name, d)], os.path.join(out, f"{name}_spin_vs_shape.png"))
        fig, ax = style.subplots(style.SINGLE, 2.6)
        mass_histogram(ax, d, name)
        style.save(fig, os.path.join(out, f"{name}_mass_histogram.png"))
        style.save(fragments_figure(d, name, args.largest), os.path.join(out, f"{name}_fragments.png"))
        frag = d["is_fragment"]
        print(f"{path}: {int(frag.sum())} fragments of >= {d['min_spheres']} spheres "
              f"({len(d['mass']) - int(frag.sum())} smaller groups), "
              f"{int((frag & (d['mass'] >= MIN_MASS)).sum())} >= 1e6 kg, "
              f"largest {d['mass'][0] / d['mass'].sum():.3f} of the mass, "
              f"{int(d['escaping'][frag].sum())} escaping")
    if len(loaded) > 1:
        out = args.output or os.path.dirname(os.path.abspath(args.files[0]))
        spin_vs_shape_figure(loaded, os.path.join(out, "spin_vs_shape_panels.png"))


if __name__ == "__main__":
    main()
