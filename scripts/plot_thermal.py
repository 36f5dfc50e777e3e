#!/usr/bin/env python3
"""Figure 3 of Zhang & Lin from thermal.h5 artifacts (docs/artifacts.md, thermal.h5).

Pipeline mode (called by `tidalfrag run` for the report):
    plot_thermal.py thermal.h5 PLOTS_DIR
  draws, per run, thermal_<phase>_<run>.png: temperature versus time at the stored depths
  with the sublimation and melt temperatures, and the depth of every front the run
  computed (each species of the artifact's species_names), titled with the scene, the
  body and the orbit.

Figure 3 mode:
    plot_thermal.py --fig3a out/fig3a_parent/thermal.h5 --fig3b out/fig3b_fragment/thermal.h5 \
                    --fig3c out/fig3c_oumuamua/thermal.h5 -o fig3.png
  the paper's one-column layout, panels stacked: a, b temperature versus time at several
  depths with the sublimation and melt lines (dashed), each from its run's start; c the
  depth of every front during the Solar System passage, with the observation span shaded,
  the depths left dry by formation (a dashed, b dotted) and, bold, where the front is below
  one of them (residual ice sublimating).
"""
import argparse
import os
import sys

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

import figure_style as style  # also puts python/ (tidalfrag) on sys.path
import tidalfrag  # noqa: E402  (python/tidalfrag: artifacts as numpy arrays, strings as str)

DAY = 86400.0
M_SUN = 1.98847e30
AU = 1.495978707e11
DEPTH_TICKS = (0, 0.01, 0.1, 0.2, 0.5, 1, 1.5, 2, 3, 5, 10, 20)


def runs(art):
    for phase in ("formation", "passage"):
        for name in art.groups(phase):
            yield phase, name, art.group(f"{phase}/{name}")


def first_run(path, phase):
    art = tidalfrag.load(path)
    if not art.groups(phase):
        sys.exit(f"{path}: no '{phase}' runs (schema {art.schema})")
    return art, art.group(f"{phase}/{art.groups(phase)[0]}")


def strings(values):
    return [str(s) for s in values]


def describe(art, phase, g):
    """The physical description of a run: scene, body, star and orbit."""
    s = style.resolved_scene(art)
    name = s.get("name", os.path.basename(os.path.dirname(os.path.abspath(art.path))))
    if phase == "passage":
        p = s.get("thermal", {}).get("passage", {})
        star, orbit = p.get("star", {}), p.get("orbit", {})
        where = "Solar System passage"
        if star and orbit:
            where += (f", {star['mass'] / M_SUN:.3g} M$_\\odot$, q = {orbit['periastron_distance'] / AU:.3g} AU, "
                      f"e = {orbit['eccentricity']:.4g}")
        return f"{name}: {where}"
    star, orbit = s.get("star", {}), s.get("orbit", {})
    index = int(g.attrs.get("fragment_index", -1))
    body = f"fragment {index} on its own orbit" if index >= 0 else "the scene's body"
    start = float(g.attrs.get("start_time", g["time"][0]))
    formation_start = s.get("thermal", {}).get("formation", {}).get("start_time", start)
    exposed = (f"surface exposed at t = {style.duration(start)}" if start > formation_start + 1.0
               else f"surface lit from t = {style.duration(start)}")
    where = ""
    if star and orbit:
        where = (f" past a {star['mass'] / M_SUN:.3g} M$_\\odot$ star ($d_p$ = {style.sci(orbit['periastron_distance'])} m, "
                 f"e = {orbit['eccentricity']:.4g})")
    return (f"{name}: {body}{where}\n{exposed}, initial temperature "
            f"{float(g.attrs.get('initial_temperature', 0)):g} K")


def temperature_panel(ax, g, xlabel="time since periastron (d)"):
    """Temperature at each stored depth from the run's own start (a run that starts at its
    exposure has no empty negative times), the species lines dashed. Returns the depth
    legend's handles and labels."""
    t = g["time"] / DAY
    depths = g["depths"]
    T = g["temperature"]
    cmap = style.plt.get_cmap("viridis")
    if 0.0 not in depths:
        ax.plot(t, g["surface_temperature"], color="k", lw=1.0, label="surface")
    for j, z in enumerate(depths):
        label = "surface" if z == 0 else f"{z:g} m"
        ax.plot(t, T[:, j], color="k" if z == 0 else cmap(j / max(1, len(depths) - 1)), lw=1.0, label=label)
    for name, Tsub in zip(strings(g["species_names"]), g["species_temperature"]):
        colour = style.SPECIES_COLOURS.get(name, "grey")
        ax.axhline(Tsub, ls="--", lw=0.8, color=colour)
        ax.annotate(style.SPECIES_LABELS.get(name, name), (0.995, Tsub), xycoords=("axes fraction", "data"),
                    color=colour, ha="right", va="bottom")
    style.symlog_axis(ax, t[0], t[-1])
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("temperature (K)")
    return ax.get_legend_handles_labels()


def depth_axis(ax, deepest):
    """Depth downwards on a square-root scale: the melt front's millimetres, the H2O and
    CO2 fronts' decimetres and the CO front's metres all readable on one axis."""
    ax.set_yscale("function", functions=(lambda z: np.sqrt(np.clip(z, 0, None)), lambda s: np.square(s)))
    bottom = 1.1 * max(deepest, 0.05)
    ax.set_ylim(bottom, 0)
    ticks = []
    for z in DEPTH_TICKS:  # no two labels closer than 6% of the axis
        if z <= bottom and (not ticks or np.sqrt(z) - np.sqrt(ticks[-1]) >= 0.06 * np.sqrt(bottom)):
            ticks.append(z)
    ax.set_yticks(ticks)
    ax.yaxis.set_major_formatter(style.FuncFormatter(lambda z, _: f"{z:g}"))
    ax.set_ylabel("front depth (m, square-root scale)")


def front_panel(ax, g, formation=(), xlabel="time since perihelion (d)", window=None):
    """The depth of every front the run computed (all of species_names), against time.

    formation: (run group, line style, tag) of formation runs whose depths left dry
    (deepest_front_depth) are drawn as horizontal lines; the front is bold where it is
    below one of them, i.e. reaches ice the formation left. window: (t0, t1) in days
    on a linear axis; None: the run's whole span on a symmetric-log axis. Returns the
    legend's handles and labels."""
    t = g["time"] / DAY
    names = strings(g["species_names"])
    fronts = g["front_depth"]
    deepest = float(np.nanmax(fronts)) if fronts.size else 0.0
    m = np.ones_like(t, dtype=bool) if window is None else (t >= window[0]) & (t <= window[1])
    handles, labels = [], []
    for k, name in enumerate(names):
        colour = style.SPECIES_COLOURS.get(name, "grey")
        z = fronts[:, k]
        ax.plot(t[m], z[m], lw=1.0, color=colour)
        handles.append(Line2D([], [], color=colour, lw=1.6))
        labels.append(style.SPECIES_LABELS.get(name, name) + ("" if np.nanmax(z) > 0 else " (not reached)"))
        dry = []
        for src, ls, _ in formation:
            fn = strings(src["species_names"])
            if name in fn:
                d = float(src["deepest_front_depth"][fn.index(name)])
                ax.axhline(d, ls=ls, lw=1.0, color=colour)
                dry.append(d)
                deepest = max(deepest, d)
        if dry:
            below = np.where(z > min(dry), z, np.nan)
            ax.plot(t[m], below[m], lw=2.6, color=colour, solid_capstyle="butt")
    if formation:
        handles += [Line2D([], [], color="k", lw=2.6)] + [Line2D([], [], color="k", ls=ls, lw=1.0)
                                                          for _, ls, _ in formation]
        labels += ["front below a dry depth"] + [f"dry after formation ({tag})" for _, _, tag in formation]
    if "observation_span" in g:
        a, b = g["observation_span"] / DAY
        if b > a:
            ax.axvspan(a, b, color="lightblue", alpha=0.5, lw=0)
            handles.append(Patch(color="lightblue", alpha=0.5))
            labels.append("observation span")
    if window is None:
        style.symlog_axis(ax, t[0], t[-1])
    else:
        ax.set_xlim(max(window[0], t[0]), min(window[1], t[-1]))
    depth_axis(ax, deepest)
    ax.set_xlabel(xlabel)
    return handles, labels


def figure3(args):
    """The paper's Figure 3: one column (9 cm), a over b over c, legends in rows of their own."""
    given = [(k, p) for k, p in zip("abc", (args.fig3a, args.fig3b, args.fig3c)) if p]
    rows = [("legend_T", 0.42)] if any(k in "ab" for k, _ in given) else []
    rows += [(k, 2.0 if k != "c" else 2.5) for k, _ in given]
    rows += [("legend_c", 0.75)] if args.fig3c else []
    fig = style.plt.figure(figsize=(style.SINGLE, sum(h for _, h in rows)))
    grid = fig.add_gridspec(len(rows), 1, height_ratios=[h for _, h in rows])
    spec = {name: grid[i, 0] for i, (name, _) in enumerate(rows)}
    formation, depth_key = [], None
    for letter, path, text, ls in (("a", args.fig3a, "parent body, surface lit throughout", "--"),
                                   ("b", args.fig3b, "fragment surface exposed at periastron", ":")):
        if not path:
            continue
        art, g = first_run(path, "formation")
        s = style.resolved_scene(art)
        orbit, star = s.get("orbit", {}), s.get("star", {})
        if orbit and star:
            text += (f"\n{star['mass'] / M_SUN:.3g} M$_\\odot$, $d_p$ = {style.sci(orbit['periastron_distance'])} m, "
                     f"e = {orbit['eccentricity']:.4g}, $T_0$ = {float(g.attrs.get('initial_temperature', 0)):g} K")
        ax = fig.add_subplot(spec[letter])
        depth_key = temperature_panel(ax, g)
        style.panel_title(ax, letter, text)
        formation.append((g, ls, letter))
    if depth_key:
        style.legend_axes(fig, spec["legend_T"], *depth_key, ncol=4, title="temperature at depth",
                          columnspacing=1.0, handlelength=1.4)
    if args.fig3c:
        _, g = first_run(args.fig3c, "passage")
        ax = fig.add_subplot(spec["c"])
        key = front_panel(ax, g, formation, window=(-400.0, np.inf))
        style.panel_title(ax, "c", "fronts in 'Oumuamua's Solar System passage")
        style.legend_axes(fig, spec["legend_c"], *key, ncol=2, columnspacing=1.0, handlelength=1.8)
    style.save(fig, args.output, dpi=args.dpi)


def pipeline(path, outdir, dpi):
    os.makedirs(outdir, exist_ok=True)
    art = tidalfrag.load(path)
    for phase, name, g in runs(art):
        fig = style.plt.figure(figsize=(style.DOUBLE, 3.6))
        grid = fig.add_gridspec(2, 2, height_ratios=[0.55, 2.6])
        # The host star's closest approach is its periastron; the Sun's is perihelion.
        xlabel = "time since periastron (d)" if phase == "formation" else "time since perihelion (d)"
        ax = fig.add_subplot(grid[1, 0])
        depth_key = temperature_panel(ax, g, xlabel=xlabel)
        ax.set_title("temperature at depth (dashed: species' temperatures)", loc="left")
        ax = fig.add_subplot(grid[1, 1])
        key = front_panel(ax, g, xlabel=xlabel, window=None if phase == "formation" else (-400.0, np.inf))
        ax.set_title("front depths (T = species temperature)", loc="left")
        style.legend_axes(fig, grid[0, 0], *depth_key, ncol=4, columnspacing=1.0, handlelength=1.4)
        style.legend_axes(fig, grid[0, 1], *key, ncol=3, columnspacing=1.0)
        fig.suptitle(describe(art, phase, g))
        style.save(fig, os.path.join(outdir, f"thermal_{phase}_{name}.png"), dpi=dpi)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("artifact", nargs="?")
    p.add_argument("plots_dir", nargs="?")
    p.add_argument("--fig3a")
    p.add_argument("--fig3b")
    p.add_argument("--fig3c")
    p.add_argument("-o", "--output", default="fig3.png")
    p.add_argument("--dpi", type=int, default=style.DPI)
    args = p.parse_args()
    if args.fig3a or args.fig3b or args.fig3c:
        figure3(args)
    elif args.artifact:
        pipeline(args.artifact, args.plots_dir or os.path.dirname(os.path.abspath(args.artifact)), args.dpi)
    else:
        p.error("give an artifact and plots dir, or --fig3a/--fig3b/--fig3c")


if __name__ == "__main__":
    main()
