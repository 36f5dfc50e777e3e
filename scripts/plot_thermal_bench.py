#!/usr/bin/env python3
"""Error versus time of T at 0.01/0.1/0.5 m for the thermal benchmark (scene 3a).

usage: plot_thermal_bench.py error_vs_time.csv error_vs_time.png
"""
import sys

import numpy as np

import figure_style as style  # the shared look and writer (a link at the target is replaced, not followed)


def main():
    src, dst = sys.argv[1], sys.argv[2]
    d = np.genfromtxt(src, delimiter=",", names=True)
    fig, axes = style.subplots(style.DOUBLE, 3.0, 1, 3, sharey=True)
    for ax, col, depth in zip(axes, ["errT_001", "errT_01", "errT_05"], ["0.01", "0.1", "0.5"]):
        for g in np.unique(d["growth"]):
            for rt in (1e-3, 1e-5, 1e-7):
                m = (d["growth"] == g) & np.isclose(d["rtol"], rt)
                if not m.any():
                    continue
                t = d["time_d"][m]
                e = np.maximum(d[col][m], 1e-12)
                ax.plot(t, e, lw=0.8, label=f"growth {g:g}, rtol {rt:.0e}")
        ax.set_yscale("log")
        style.symlog_axis(ax, float(d["time_d"].min()), float(d["time_d"].max()))
        ax.set_title(f"at {depth} m depth", loc="left")
        ax.set_xlabel("time since periastron (d)")
    axes[0].set_ylabel("|T - T(finest setting)| (K)")
    axes[0].legend()
    style.save(fig, dst)


if __name__ == "__main__":
    main()
