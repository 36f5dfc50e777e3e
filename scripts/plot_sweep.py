#!/usr/bin/python3
"""A sweep's combined table drawn: each headline figure that varies against a grid axis.

    /usr/bin/python3 scripts/plot_sweep.py OUT/sweep_x/sweep_table.h5 OUT/sweep_x/plots

The x axis is the first grid key whose values are all numbers (drawn in SI units, on a
log scale where they span more than a decade), or else the first key, its values as
categories; each combination of the other keys' values is one line. Headlines that are
the same at every point, or NaN everywhere, are left out; at most nine panels are
drawn (the table, sweep_table.csv, has them all). Writes sweep_headlines.png.
"""
import argparse
import math
import os

import numpy as np

import figure_style as style  # also puts python/ (tidalfrag) on sys.path
import tidalfrag

MAX_PANELS = 9


def varying_columns(table):
    out = []
    for column in table["columns"]:
        name = f"headlines/{column}"
        v = np.asarray(table[name], dtype=float)
        finite = v[np.isfinite(v)]
        if finite.size and (finite.size < v.size or np.ptp(finite) > 0):
            out.append(name)
    return out


def x_axis(table, keys):
    """(key, x values, tick labels or None): the first all-numeric axis, else the first."""
    for key in keys:
        if f"axes_si/{key}" in table:
            return key, np.asarray(table[f"axes_si/{key}"], dtype=float), None
    key = keys[0]
    labels = [str(v) for v in table[f"axes/{key}"]]
    order = list(dict.fromkeys(labels))
    return key, np.array([order.index(v) for v in labels], dtype=float), order


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("table", help="sweep_table.h5 (tidalfrag sweep writes it beside the points)")
    parser.add_argument("plots", help="folder the PNG goes to")
    args = parser.parse_args()
    table = tidalfrag.load(args.table)
    keys = [name[len("axes/"):] for name in table.names() if name.startswith("axes/")]
    if not keys:
        raise SystemExit(f"{args.table}: no grid axes (axes/<key>): not a sweep table")
    columns = varying_columns(table)[:MAX_PANELS]
    if not columns:
        print(f"{args.table}: no headline varies over the grid; nothing to draw")
        return
    key, x, categories = x_axis(table, keys)
    others = [k for k in keys if k != key]
    groups = [" ".join(f"{k.split('.')[-1]}={v}" for k, v in zip(others, values))
              for values in zip(*[[str(v) for v in table[f"axes/{k}"]] for k in others])] if others else [""] * len(x)
    ncols = min(3, len(columns))
    nrows = math.ceil(len(columns) / ncols)
    fig, axes = style.subplots(style.DOUBLE * ncols / 3, 1.9 * nrows, nrows, ncols, squeeze=False)
    log_x = categories is None and np.all(x > 0) and x.max() > 10 * x.min()
    for panel, name in enumerate(columns):
        ax = axes[panel // ncols][panel % ncols]
        y = np.asarray(table[name], dtype=float)
        for group in dict.fromkeys(groups):
            rows = [i for i, g in enumerate(groups) if g == group]
            rows.sort(key=lambda i: x[i])
            ax.plot(x[rows], y[rows], "o-", ms=3, label=group or None)
        unit = table.units(name)
        ax.set_ylabel(name[len("headlines/"):].replace(".", "\n", 1) + ("" if unit == "1" else f" [{unit}]"))
        if log_x:
            ax.set_xscale("log")
        if categories is not None:
            ax.set_xticks(range(len(categories)))
            ax.set_xticklabels(categories, rotation=30, ha="right")
        else:  # "3.5e+08", not a "1e8" offset on top of the axis label
            ax.xaxis.set_major_formatter(style.FuncFormatter(lambda v, _: f"{v:.3g}"))
            ax.xaxis.set_major_locator(style.MaxNLocator(4))
        x_unit = "" if categories is not None else table.units(f"axes_si/{key}")
        ax.set_xlabel(key + ("" if x_unit in ("", "1") else f" [{x_unit}]"))
        if panel == 0 and others:
            ax.legend(loc="best")
    for panel in range(len(columns), nrows * ncols):
        axes[panel // ncols][panel % ncols].set_visible(False)
    fig.suptitle(f"sweep {os.path.basename(str(table.attrs.get('sweep_file', '')))}: "
                 f"{len(x)} points, headline figures against {key}")
    style.save(fig, os.path.join(args.plots, "sweep_headlines.png"))


if __name__ == "__main__":
    main()
