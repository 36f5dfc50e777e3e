#!/usr/bin/python3
"""Figure 1- and Figure 2-style pictures of flyby runs, from their dem.h5 artifacts.

    /usr/bin/python3 scripts/plot_flyby_figures.py out/A/dem.h5 [out/B/dem.h5 | docs/data/B_fragments.csv ...] \\
        [-o docs/figures] [--labels A,B] [--titles "A title;B title"] [--fig2 NAME.png] [--dpi 150] [--zoom 3] \\
        [--tables docs/data]

fig1_<label>.png, one per file (paper Fig. 1): the particles at the end of the flyby
projected on the orbital plane and turned so that the stream's long axis is horizontal,
each fragment coloured escaping (red) or bound (blue),
single spheres and groups below flyby.fragments.min_spheres in grey, marker area
proportional to the sphere's radius squared (not to the km scale of the axes). The main panel
keeps an equal aspect by widening the data limits to the panel (matplotlib
adjustable="datalim"), so a long debris stream is not squashed into a sliver; the row
below zooms on the `--zoom` largest elongated fragments (lowest c/a among those of at
least 10 spheres), each on its own a-c principal plane (long axis horizontal, as in
plot_dem.py's <name>_fragments.png), spheres drawn at their true radius at one scale
with a scale bar, with their c/a, mass and spin period.

fig2_spin_vs_shape.png (paper Fig. 2): effective spin period against c/a for the
fragments of >= 1e6 kg under the recorded fragment rule, coloured by rotation index
lambda, marker area proportional to the semi-major axis a, one panel per file
(plot_dem.spin_vs_shape_figure); --fig2 names it otherwise. --titles gives the panels'
titles (default: the labels, which also name the files).

--tables DIR writes each artifact's fragment table as DIR/<label>_fragments.csv
(plot_dem.write_table); such a .csv given as an input draws its Fig. 2 panel (no Fig. 1:
it has no particles). The N = 20,000 runs' tables are committed under docs/data/, so a
Fig. 2a panel of all four friction angles can be drawn although each ran at a
different time on a different machine.

Uses numpy and matplotlib (Agg); the artifacts are read through plot_dem.py's loader
(the tidalfrag Python package) and its fragment rule (core/fragment_rule.hpp).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figure_style as style  # noqa: E402
import plot_dem  # noqa: E402

ZOOM_MIN_SPHERES = 10


def particle_colours(d):
    frag = d["fragment"]
    is_frag = d["is_fragment"][frag]
    esc = d["escaping"][frag] == 1
    c = np.tile(np.array(style.DEBRIS), (len(frag), 1))
    c[is_frag & esc] = style.ESCAPING
    c[is_frag & ~esc] = style.BOUND
    return c


def elongated(d, how_many):
    """Rows of the largest elongated fragments: lowest c/a among fragments of >= 10 spheres."""
    rows = np.nonzero(d["is_fragment"] & (d["count"] >= ZOOM_MIN_SPHERES))[0]
    rows = rows[np.argsort(d["c_over_a"][rows])][:how_many]
    return rows


def along_stream(d):
    """Rotation of the orbital plane that puts the debris stream's long axis (the
    mass-weighted principal axis of x, y) along the horizontal."""
    m = d["particle_mass"]
    xy = d["position"][:, :2]
    c = (m[:, None] * xy).sum(axis=0) / m.sum()
    e = xy - c
    cov = (m[:, None, None] * e[:, :, None] * e[:, None, :]).sum(axis=0)
    w, v = np.linalg.eigh(cov)
    axis = v[:, np.argmax(w)]
    if axis[0] < 0:
        axis = -axis
    rot = np.array([[axis[0], axis[1]], [-axis[1], axis[0]]])
    return lambda q: (q[:, :2] - c) @ rot.T


def figure1(d, label, path, dpi, zoom, title=None):
    rotate = along_stream(d)
    pos, r = rotate(d["position"]), d["radius"]
    com = rotate(d["centre_of_mass"])
    colours = particle_colours(d)
    rows = elongated(d, zoom)
    # Equal aspect: the main panel is as tall as the stream is wide at the figure's width
    # (between 1.1 and 2.7 in), so a long thin stream does not leave the panel empty.
    span = np.ptp(pos, axis=0) + 2 * r.max()
    main = float(np.clip(0.9 * style.DOUBLE * span[1] / max(span[0], 1e-9), 1.1, 2.7)) + 0.9
    fig = style.plt.figure(figsize=(style.DOUBLE, main + (1.75 if len(rows) else 0)))
    grid = fig.add_gridspec(2 if len(rows) else 1, max(len(rows), 1), height_ratios=[main, 1.75] if len(rows) else [1])
    ax = fig.add_subplot(grid[0, :])
    order = np.argsort(-r)
    ax.scatter(pos[order, 0] / 1e3, pos[order, 1] / 1e3, s=(r[order] / r.max()) ** 2 * 14, c=colours[order],
               edgecolors="none")
    ax.set_aspect("equal", adjustable="datalim")
    frag = d["is_fragment"]
    n_esc = int((frag & (d["escaping"] == 1)).sum())
    n_frag = int(frag.sum())
    ax.set_title(f"{title or label}\nt = {d['end_time'] / 3600:.1f} h after periastron\n{n_frag} "
                 f"fragment{'' if n_frag == 1 else 's'} of >= {d['min_spheres']} spheres, {n_esc} escaping",
                 loc="left")
    ax.set_xlabel("along the stream (km; orbital plane, from the centre of mass)")
    ax.set_ylabel("across (km)")
    style.colour_key(ax, [(style.ESCAPING, "escaping fragment"), (style.BOUND, "bound fragment"),
                          (style.DEBRIS, f"groups of < {d['min_spheres']} spheres")],
                     loc="lower right", bbox_to_anchor=(1.0, 1.0), borderaxespad=0.2,
                     title="marker area ~ sphere radius$^2$ (not to scale)")
    # The zooms use plot_dem's view: each fragment on its own a-c principal plane (long
    # axis horizontal, short axis vertical, seen along the intermediate axis), one scale
    # for all, so the c/a in the title is the shape on the panel. The orbital-plane
    # projection of the main panel would show an edge-on or tilted fragment as rounder.
    views = [plot_dem.fragment_view(d, row) for row in rows]
    half = max((plot_dem.view_extent(v) for v in views), default=1.0)
    for k, (row, view) in enumerate(zip(rows, views)):
        sub = fig.add_subplot(grid[1, k])
        plot_dem.fragment_panel(sub, d, row, view, half)
        period = d["effective_spin_period"][row] / 3600
        sub.set_title(f"#{row}: {d['count'][row]} spheres, c/a {d['c_over_a'][row]:.2f}\n"
                      f"{plot_dem.kg(d['mass'][row])} kg, T {period:.1f} h")
        ax.annotate(f"#{row}", (com[row, 0] / 1e3, com[row, 1] / 1e3), xytext=(3, 3), textcoords="offset points")
    style.save(fig, path, dpi=dpi)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("files", nargs="+")
    ap.add_argument("-o", "--output", default=".", help="output directory")
    ap.add_argument("--labels", default=None, help="comma-separated labels, in file names (default: folder names)")
    ap.add_argument("--titles", default=None, help="semicolon-separated panel titles (default: the labels)")
    ap.add_argument("--fig2", default="fig2_spin_vs_shape.png", help="file name of the Fig. 2 picture in -o")
    ap.add_argument("--dpi", type=int, default=style.DPI)
    ap.add_argument("--zoom", type=int, default=3, help="number of elongated fragments to zoom on")
    ap.add_argument("--tables", default=None, metavar="DIR",
                    help="also write each artifact's fragment table as DIR/<label>_fragments.csv")
    args = ap.parse_args()
    labels = args.labels.split(",") if args.labels else [
        os.path.basename(os.path.dirname(os.path.abspath(f))) or "dem" for f in args.files]
    if len(labels) != len(args.files):
        raise SystemExit("--labels must name every file")
    titles = args.titles.split(";") if args.titles else labels
    if len(titles) != len(args.files):
        raise SystemExit("--titles must give a title for every file")
    os.makedirs(args.output, exist_ok=True)
    if args.tables:
        os.makedirs(args.tables, exist_ok=True)
    loaded = []
    for label, title, path in zip(labels, titles, args.files):
        d = plot_dem.load_any(path)
        loaded.append((title, d))
        if "position" not in d:  # a .csv table: the Fig. 2 panel only
            print(f"{path}: a fragment table, no particles: no fig1_{label}.png")
            continue
        if "centre_of_mass" not in d:
            raise SystemExit(f"{path}: no fragments/centre_of_mass")
        out = os.path.join(args.output, f"fig1_{label}.png")
        figure1(d, label, out, args.dpi, args.zoom, title)
        if args.tables:
            out = os.path.join(args.tables, f"{label}_fragments.csv")
            plot_dem.write_table(d, out, label)
            print(out)
    plot_dem.spin_vs_shape_figure(loaded, os.path.join(args.output, args.fig2), args.dpi)


if __name__ == "__main__":
    main()
