#!/usr/bin/python3
"""Figure 3 of Zhang & Lin (2020) from Python: run the three thermal scenes, draw the figure.

    /usr/bin/python3 examples/figure3.py [OUT]      # writes OUT/figure3.png (~15 s)

Works from any folder, in the checkout and as installed by ``cmake --install``
(PREFIX/share/tidalfrag/examples): the scenes, the package and the executable are found
relative to this file (its ../configs and ../python; the executable as
``tidalfrag.find_binary()`` finds it: $TIDALFRAG_BIN, the checkout's build/, PREFIX/bin,
PATH). OUT defaults to the checkout's out/ when this file sits in a writable checkout,
and to ./out of the current folder otherwise (an installed copy).
"""
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)  # the checkout, or PREFIX/share/tidalfrag
sys.path.insert(0, os.path.join(ROOT, "python"))  # not needed after pip install ./python

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

import tidalfrag  # noqa: E402


def default_out():
    checkout = os.path.isfile(os.path.join(ROOT, "CMakeLists.txt")) and os.access(ROOT, os.W_OK)
    return os.path.join(ROOT if checkout else os.getcwd(), "out")


def decade_label(x):
    """0, or the decade as a power of ten (labels of one width on both sides)."""
    if x == 0:
        return "0"
    exponent = round(math.log10(abs(x)))
    return ("$-10^{%d}$" if x < 0 else "$10^{%d}$") % exponent


OUT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.environ.get("TIDALFRAG_FIGURE3_OUT", default_out()))
os.makedirs(OUT, exist_ok=True)
plt.rcParams.update({"font.size": 8, "axes.titlesize": 9, "legend.fontsize": 8})
fig, axes = plt.subplots(1, 3, figsize=(7.2, 3.0))
fig.subplots_adjust(left=0.08, right=0.99, top=0.92, bottom=0.3, wspace=0.32)
for ax, scene in zip(axes, ["fig3a_parent", "fig3b_fragment", "fig3c_oumuamua"]):
    result = tidalfrag.run(os.path.join(ROOT, "configs", scene + ".yaml"), out=os.path.join(OUT, scene), quiet=True,
                           stream=False)
    art = tidalfrag.load(result.artifacts["thermal"])
    run = next(f"{p}/{art.groups(p)[0]}" for p in ("passage", "formation") if art.groups(p))
    t, z = art[run + "/time"] / 86400.0, art[run + "/depths"]
    for j, depth in enumerate(z):
        ax.plot(t, art[run + "/temperature"][:, j], lw=0.9, label=f"{depth:g} m")
    species_T = art[run + "/species_temperature"]
    for name, T in zip(art[run + "/species_names"], species_T):
        ax.axhline(T, ls="--", lw=0.6, color="grey")
        ax.text(1.0, T, f"{name} ", fontsize=8, va="bottom", ha="right", transform=ax.get_yaxis_transform())
    # Symlog time axis: linear within +-1 d, a labelled tick every second decade from
    # 100 d (none between), so the labels never collide.
    ax.set_xscale("symlog", linthresh=1.0)
    ax.set_xlim(t[0], t[-1])
    ticks = [x for x in (-1e4, -100.0, 0.0, 100.0, 1e4) if t[0] <= x <= t[-1]]
    ax.set_xticks(ticks, [decade_label(x) for x in ticks])
    ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    top = 1.8 * max(max(species_T), float(art[run + "/temperature"].max()))  # room for the labels
    ax.set(yscale="log", ylim=(None, top), xlabel="time since periastron (d)", ylabel="temperature (K)", title=scene)
handles, labels = axes[0].get_legend_handles_labels()
fig.legend(handles, labels, loc="lower center", ncol=len(labels), title="depth below the surface", frameon=False)
target = os.path.join(OUT, "figure3.png")
tidalfrag.savefig(fig, target, dpi=200)
print("wrote", target)
