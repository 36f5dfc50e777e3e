#!/usr/bin/python3
"""Plots for lightcurve.h5 (docs/artifacts.md, docs/scene_lightcurve.md).

Usage: plot_lightcurve.py lightcurve.h5 OUTPUT_DIR
-> lightcurve_curves.png       deepest light curves of the most elongated bodies beside
                               'Oumuamua's 2.5 mag range
-> lightcurve_amplitudes.png   amplitude distribution over the draws, per body
-> lightcurve_probability.png  P(amplitude >= threshold) against c/a for the idealised
                               bodies, with the cited 16% (prolate 1/8) and 91% (oblate 1/6)
"""
import os
import sys

import numpy as np

import figure_style as style  # also puts python/ (tidalfrag) on sys.path
import tidalfrag  # noqa: E402  (python/tidalfrag: artifacts as numpy arrays, strings as str)

plt = style.plt

HOUR = 3600.0


def load(path):
    f = tidalfrag.load(path)  # strings come back as str
    d = {
        "t": f["geometry/time"] / HOUR,
        "names": list(f["bodies/name"]),
        "source": list(f["bodies/source"]),
        "a": f["bodies/a"], "b": f["bodies/b"], "c": f["bodies/c"],
        "f_amp": f["bodies/fraction_amplitude"],
        "f_match": f["bodies/fraction_match"],
        "lam": f["bodies/rotation_index"],
        "amp": np.atleast_2d(f["draws/amplitude"]),
        "deepest": np.atleast_2d(f["curves/deepest"]),
        "threshold": float(f["amplitude_threshold"]),
        "phase": f["geometry/phase_angle"],
        "start": style.resolved_scene(f).get("lightcurve", {}).get("geometry", {}).get("start_date"),
    }
    d["ca"] = d["c"] / d["a"]
    d["ba"] = d["b"] / d["a"]
    return d


def plot_curves(d, out):
    """The deepest curve of the four most elongated bodies, offset one below the other,
    with 'Oumuamua's range as a bar at the right; the legend above the axes covers none."""
    order = np.argsort(d["ca"])
    dem = [i for i in order if d["source"][i] == "dem"]
    chosen = (dem if dem else list(order))[:4]
    fig, ax = style.subplots(style.DOUBLE, 3.4)
    offset = 0.0
    for i in chosen:
        m = d["deepest"][i]
        m = m - m.min()
        ax.plot(d["t"], m + offset, lw=1.0,
                label=f"{d['names'][i]}: c/a {d['ca'][i]:.2f}, amplitude {m.max():.2f} mag")
        offset += m.max() + 0.5
    x0 = d["t"][-1] * 1.02
    ax.add_patch(plt.Rectangle((x0, 0.0), d["t"][-1] * 0.03, d["threshold"], color="tab:red", alpha=0.35))
    ax.text(x0, d["threshold"] + 0.1, f"'Oumuamua\n{d['threshold']:.1f} mag", color="tab:red", va="top")
    ax.set_xlim(d["t"][0], d["t"][-1] * 1.17)
    ax.invert_yaxis()
    ax.set_xlabel(f"time since the span's start{' (' + str(d['start']) + ')' if d['start'] else ''} (h)")
    ax.set_ylabel("magnitude - its minimum (mag),\ncurves offset")
    ax.set_title("deepest of the draws, most elongated bodies; phase angle %.0f-%.0f deg"
                 % (np.degrees(d["phase"].min()), np.degrees(d["phase"].max())), loc="left")
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.08), ncol=2, borderaxespad=0.0)
    style.save(fig, os.path.join(out, "lightcurve_curves.png"))


def plot_amplitudes(d, out):
    order = [i for i in np.argsort(d["ca"])][:40]
    fig, ax = style.subplots(style.DOUBLE, 4.4)
    ax.boxplot([d["amp"][i] for i in order], whis=(5, 95), showfliers=False)
    ax.axhline(d["threshold"], color="tab:red", lw=1, label=f"'Oumuamua {d['threshold']:.1f} mag")
    ax.set_xticks(range(1, len(order) + 1))
    ax.set_xticklabels([f"{d['names'][i]} ({d['ca'][i]:.2f})" for i in order], rotation=90)
    ax.set_xlabel("body (c/a), sorted by c/a")
    ax.set_ylabel("peak-to-peak amplitude (mag)")
    ax.set_title("amplitude over isotropic orientations (box 25-75%, whiskers 5-95%)", loc="left")
    ax.legend(loc="upper right")
    style.save(fig, os.path.join(out, "lightcurve_amplitudes.png"))


def plot_probability(d, out):
    ideal = [i for i in range(len(d["names"])) if d["source"][i] == "ideal"]
    if not ideal:
        return
    fig, ax = style.subplots(style.SINGLE * 1.3, 3.2)
    groups = {}
    for i in ideal:
        if abs(d["ba"][i] - d["ca"][i]) < 1e-9:
            shape = "prolate"
        elif abs(d["ba"][i] - 1.0) < 1e-9:
            shape = "oblate"
        else:
            shape = "triaxial"
        groups.setdefault((shape, round(float(d["lam"][i]), 2)), []).append(i)
    markers = {"prolate": "o", "oblate": "s", "triaxial": "D"}
    for (shape, lam), idx in sorted(groups.items()):
        idx = sorted(idx, key=lambda i: d["ca"][i])
        ax.plot([d["ca"][i] for i in idx], [d["f_amp"][i] for i in idx], marker=markers[shape],
                ls=":" if len(idx) > 1 else "none", label=f"{shape}, rotation index {lam:g}")
    ax.plot([1 / 8], [0.16], "k*", ms=12, label="cited: prolate 1/8, 16%")
    ax.plot([1 / 6], [0.91], "kP", ms=11, label="cited: oblate 1/6, 91%")
    ax.set_xlabel("axis ratio c/a")
    ax.set_ylabel(f"P(amplitude >= {d['threshold']:.1f} mag)")
    ax.set_ylim(-0.02, 1.02)
    ax.legend(loc="upper right")
    ax.set_title("idealised ellipsoids, random angular-momentum direction", loc="left")
    style.save(fig, os.path.join(out, "lightcurve_probability.png"))


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    out = sys.argv[2]
    os.makedirs(out, exist_ok=True)
    d = load(sys.argv[1])
    plot_curves(d, out)
    plot_amplitudes(d, out)
    plot_probability(d, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
