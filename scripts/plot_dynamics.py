#!/usr/bin/python3
"""Plots for the dynamics artifacts (drift.h5, outgassing.h5).

Usage: plot_dynamics.py ARTIFACT.h5 OUTPUT_DIR
drift.h5      -> drift_speed.png (v(t) per body with terminal and stellar v_d(t)),
                 drift_population.png (final speed vs size, binned median and 16-84 %,
                 v_d(age) and 'Oumuamua's ~10 km/s) when a population was run.
outgassing.h5 -> outgassing_rates.png (Q_req and Q_max along the observed span).
"""
import os
import sys

import matplotlib
import numpy as np

import figure_style as style  # also puts python/ (tidalfrag) on sys.path
import tidalfrag  # noqa: E402  (python/tidalfrag: artifacts as numpy arrays, strings as str)

plt = style.plt

GYR = 3.15576e16
DAY = 86400.0
AU = 1.495978707e11


def plot_drift(f, out):
    t = f["time"][()] / GYR
    speed = np.atleast_2d(f["bodies/speed"][()]) / 1e3
    vterm = f["bodies/terminal_speed"][()] / 1e3
    v_d0 = float(f["stellar_dispersion_speed"][()])
    tau = float(f["heating_time"][()]) / GYR
    fig, ax = style.subplots(style.DOUBLE * 0.75, 3.3)
    n = len(speed)
    # Every body is drawn; with more than a handful a legend cannot name them, so the
    # colour is the body's semi-minor axis c (the size that sets its drag) on a colour bar.
    size = f["bodies/c"][()] if "bodies/c" in f else np.arange(n, dtype=float)
    many = n > 6
    if many:
        norm = matplotlib.colors.LogNorm(vmin=max(size.min(), 1e-3), vmax=max(size.max(), size.min() * 1.01, 1e-3))
        cmap = plt.get_cmap("viridis")
    for i in range(n):
        colour = cmap(norm(max(size[i], 1e-3))) if many else None
        label = None if many else (f"body {i} (c = {size[i]:.3g} m)" if n > 1 else "ISO")
        line, = ax.plot(t, speed[i], lw=1.2, color=colour, label=label, alpha=0.85 if many else 1.0)
        if np.isfinite(vterm[i]):
            ax.axhline(vterm[i], color=line.get_color(), ls=":", lw=0.9)
    if many:
        sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
        bar = fig.colorbar(sm, ax=ax, label=f"semi-minor axis c (m), {n} bodies")
        style.plain_log_axis(bar.ax, "y")
    ax.plot([], [], color="grey", ls=":", lw=0.9, label="terminal speed (dotted, per body)")
    ax.plot(t, v_d0 / 1e3 * np.sqrt(t / tau), "k--", lw=1, label="stars $v_d(\\tau)$")
    ax.axhline(10.0, color="tab:red", lw=0.8, alpha=0.6, label="'Oumuamua ~10 km/s")
    ax.set_xlabel("time since ejection (Gyr)")
    ax.set_ylabel("speed relative to the LSR (km/s)")
    effects = str(f.attrs.get("effects", "")).replace("_", " ").replace(",", ", ")
    ax.set_title(f"drift through the ISM: {effects}; ISM history {f.attrs.get('ism_history', '')}", loc="left")
    ax.legend(loc="best")
    style.save(fig, os.path.join(out, "drift_speed.png"))

    if not f.names("population"):  # no population datasets: none was run
        return
    p = f.group("population")
    c = p["c"][()]
    v = p["final_speed"][()] / 1e3
    edges = p["bin_edges"][()]
    mid = np.sqrt(edges[1:] * edges[:-1])
    fig, ax = style.subplots(style.DOUBLE * 0.75, 3.3)
    ax.scatter(c, v, s=4, alpha=0.35, color="tab:blue", label="ISOs")
    ok = np.isfinite(p["bin_median_speed"][()])
    ax.errorbar(mid[ok], p["bin_median_speed"][()][ok] / 1e3,
                yerr=[(p["bin_median_speed"][()] - p["bin_p16_speed"][()])[ok] / 1e3,
                      (p["bin_p84_speed"][()] - p["bin_median_speed"][()])[ok] / 1e3],
                fmt="o-", color="k", ms=4, label="median, 16-84 %")
    vd = float(p["stellar_dispersion_at_age"][()]) / 1e3
    age = float(p["age"][()]) / GYR
    ax.axhline(vd, color="k", ls="--", lw=1, label=f"stars $v_d$({age:.3g} Gyr) = {vd:.1f} km/s")
    ax.axhline(float(p["reference_speed"][()]) / 1e3, color="tab:red", lw=1,
               label="'Oumuamua ~10 km/s")
    ax.set_xscale("log")
    ax.set_xlabel("semi-minor axis c (m)")
    ax.set_ylabel(f"speed at {age:.3g} Gyr (km/s)")
    ax.set_title(f"ISO population ({len(c)} bodies)", loc="left")
    ax.legend()
    style.save(fig, os.path.join(out, "drift_population.png"))


def plot_outgassing(f, out):
    t = f["span/time"][()] / DAY
    r = f["span/distance"][()] / AU
    q_req = np.atleast_2d(f["span/required_rate"][()])
    q_max = np.atleast_2d(f["span/maximum_rate"][()])
    fig, ax = style.subplots(style.DOUBLE * 0.75, 3.3)
    ax.plot(t, q_req[0], "tab:red", label="required $Q = m a_{ng}/v_{th}$")
    ax.plot(t, q_max[0], "tab:blue",
            label=f"sublimation limit ({f.attrs.get('rate_area', '')} area)")
    if "span/model_rate" in f:  # the thermal model's receding ice table (ice_retreat)
        q_model = np.atleast_2d(f["span/model_rate"][()])
        ax.plot(t, q_model[0], "tab:green",
                label=f"thermal model, receding ice ({f['bodies/matched_area'][0]:.3g} m$^2$)")
    ax.set_yscale("log")
    ax.set_xlabel("time since perihelion (d)")
    ax.set_ylabel("H$_2$O production rate (kg/s)")
    verdict = f["bodies/verdict"][()][0]
    verdict = verdict.decode() if isinstance(verdict, bytes) else str(verdict)
    ax.set_title(verdict.split(":")[0].split(" by ")[0] + f" (needed {f['bodies/required_mass_span'][0]:.3g} kg, "
                 f"ice {f['bodies/inventory'][0]:.3g} kg)", loc="left")
    top = ax.secondary_xaxis("top", functions=(lambda d: np.interp(d, t, r),
                                               lambda x: np.interp(x, r, t)))
    ticks = matplotlib.ticker.MaxNLocator(7).tick_values(r.min(), r.max())
    top.set_xticks([x for x in ticks if r.min() <= x <= r.max()])  # none piled up at the clamped ends
    top.set_xlabel("heliocentric distance (AU)")
    ax.legend()
    style.save(fig, os.path.join(out, "outgassing_rates.png"))


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    path, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    f = tidalfrag.load(path)  # datasets as numpy arrays, strings as str
    if f.schema == "tidalfrag.drift":
        plot_drift(f, out)
    elif f.schema == "tidalfrag.outgassing":
        plot_outgassing(f, out)
    else:
        sys.exit(f"{path}: schema '{f.schema}' is not tidalfrag.drift or tidalfrag.outgassing")


if __name__ == "__main__":
    main()
