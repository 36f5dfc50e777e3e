#!/usr/bin/python3
"""Flyby snapshots side by side, in the centre-of-mass frame, the largest groups coloured.

    /usr/bin/python3 scripts/plot_flyby_snapshots.py OUT_DIR PNG [--title TEXT] [--largest 8]

OUT_DIR is a flyby's output directory (its dem_snapshots/snapshot_*.h5, schema
tidalfrag.dem_snapshot); every snapshot found is drawn, x-y plane, equal aspect.
"""
import argparse
import glob
import os

import numpy as np

import figure_style as style  # also puts python/ (tidalfrag) on sys.path
import tidalfrag  # noqa: E402  (python/tidalfrag: artifacts as numpy arrays, strings as str)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("png")
    ap.add_argument("--title", default="")
    ap.add_argument("--largest", type=int, default=8, help="groups coloured (the rest in one colour)")
    a = ap.parse_args()
    files = sorted(glob.glob(os.path.join(a.out_dir, "dem_snapshots", "snapshot_*.h5")))
    if not files:
        raise SystemExit(f"plot_flyby_snapshots: no dem_snapshots/snapshot_*.h5 under {a.out_dir}")
    width = min(style.DOUBLE, 2.0 * len(files) + 0.4)
    fig, axes = style.subplots(width, width / len(files) + 0.6, 1, len(files), squeeze=False)
    for ax, path in zip(axes[0], files):
        f = tidalfrag.load(path)
        x = f["particles/position"]
        m = f["particles/mass"]
        g = f["particles/fragment"]
        t = f.attrs["time"] / 3600.0
        x = x - np.average(x, axis=0, weights=m)
        ids, counts = np.unique(g, return_counts=True)
        colour = np.full(len(g), a.largest)
        for i, b in enumerate(ids[np.argsort(counts)[::-1][: a.largest]]):
            colour[g == b] = i
        ax.scatter(x[:, 0] / 1e3, x[:, 1] / 1e3, s=0.3, c=colour, cmap="tab10", vmin=0, vmax=9)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"t = {t:+.1f} h\n{np.sum(counts >= 2)} groups of >= 2 spheres")
        ax.set_xlabel("x (km)")
        ax.set_ylabel("y (km)")
    if a.title:
        fig.suptitle(a.title)
    style.save(fig, a.png)


if __name__ == "__main__":
    main()
