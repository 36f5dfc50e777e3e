"""One look for every figure of scripts/: sizes, fonts, colours, axes and the writer.

    import figure_style as style      # sets matplotlib's Agg backend and the style below
    fig, ax = style.subplots(style.SINGLE, 2.6)
    ...
    style.save(fig, "out/x.png")        # a fresh temporary in the target folder, renamed over it

Figures are drawn at their print size: one column is 9 cm wide (the paper's Figure 3),
two columns 18 cm (Figures 1 and 2), so the font sizes here are the printed sizes
(8 pt and up). PNGs are written at 150 dpi unless a script is told otherwise.
Importing this module also puts python/ (the tidalfrag package) on sys.path.
"""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import FixedLocator, FuncFormatter, LogLocator, MaxNLocator, NullFormatter, NullLocator  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import tidalfrag  # noqa: E402  (python/tidalfrag: savefig never writes through a link)

CM = 1.0 / 2.54  # inches
SINGLE = 9.0 * CM   # one column
DOUBLE = 18.0 * CM  # two columns
DPI = 150

ESCAPING = (0.85, 0.15, 0.1)
BOUND = (0.15, 0.35, 0.8)
DEBRIS = (0.6, 0.6, 0.6)
# Sublimation and melt lines of the thermal plots, by species name (others grey).
SPECIES_COLOURS = {"H2O": "tab:red", "CO2": "tab:green", "CO": "tab:blue", "silicate_melt": "tab:brown"}
SPECIES_LABELS = {"H2O": "H$_2$O", "CO2": "CO$_2$", "CO": "CO", "silicate_melt": "silicate melt"}
ROTATION_CMAP = "coolwarm"
ROTATION_LABEL = "rotation index $\\lambda$"

plt.rcParams.update({
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.labelsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "legend.fontsize": 8,
    "legend.title_fontsize": 8,
    "figure.titlesize": 9,
    "axes.linewidth": 0.6,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "lines.linewidth": 1.1,
    "legend.frameon": True,
    "legend.framealpha": 0.85,
    "legend.borderpad": 0.3,
    "legend.handlelength": 1.6,
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "figure.constrained_layout.use": True,
    "figure.constrained_layout.h_pad": 0.03,
    "figure.constrained_layout.w_pad": 0.03,
})


def subplots(width, height, nrows=1, ncols=1, **kwargs):
    """plt.subplots at a print size in inches (SINGLE, DOUBLE or a fraction of them)."""
    return plt.subplots(nrows, ncols, figsize=(width, height), **kwargs)


def save(fig, path, dpi=DPI, **kwargs):
    """Writes fig to path through tidalfrag.savefig (a fresh temporary in the target's
    folder, renamed over it: a link planted at path is replaced, never followed),
    closes it and says so."""
    tidalfrag.savefig(fig, path, dpi=dpi, **kwargs)
    plt.close(fig)
    print(f"wrote {path}")


def resolved_scene(art):
    """The resolved scene an artifact records (root attribute resolved_scene), as a dict;
    {} when it has none or PyYAML is missing (titles then say less)."""
    try:
        import yaml
        return yaml.safe_load(art.attrs.get("resolved_scene", "")) or {}
    except Exception:
        return {}


def panel_title(ax, letter, text=""):
    """The paper's panel letter in bold, then the panel's description."""
    ax.set_title(f"$\\bf{{{letter}}}$  {text}" if letter else text, loc="left")


def sci(x, digits=2):
    """1.2e9 rather than 1.2e+09; 3.5e8 m, 0.5 M_sun as printed in the paper."""
    return f"{x:.{digits}g}".replace("e+0", "e").replace("e+", "e").replace("e-0", "e-")


def duration(seconds):
    """A time as people write it: 0.15 s, 3.2 h, 153000 d."""
    a = abs(seconds)
    if a < 120:
        return f"{seconds:.2g} s"
    if a < 2 * 86400:
        return f"{seconds / 3600:.3g} h"
    return f"{seconds / 86400:.6g} d"


def _decade_label(v):
    if v == 0:
        return "0"
    k = int(round(math.log10(abs(v))))
    return f"$-10^{{{k}}}$" if v < 0 else f"$10^{{{k}}}$"


def symlog_axis(ax, lo, hi, linthresh=1.0, axis="x", spacing=0.3):
    """A symmetric-log axis from lo to hi (a time axis from before to after periastron).

    Major ticks at 0 and at +-10^k (k >= log10(linthresh)), every decade or every 2nd,
    3rd, ... so that labelled ticks are at least `spacing` inches apart on the axis as
    laid out now and no two labels collide (matplotlib's
    own locator labels +-10^k inside the linear range too, where they overlap 0; here the
    linear range takes one decade's width on each side, and with a stride of 2 or more
    +-linthresh itself is left unlabelled); minor ticks at the other decades, unlabelled."""
    if 0 < lo < linthresh:  # a run that starts just after 0 (at its exposure) starts the axis at 0
        lo = 0.0
    getattr(ax, f"set_{axis}scale")("symlog", linthresh=linthresh, linscale=1.0)
    getattr(ax, f"set_{axis}lim")(lo, hi)
    k0 = int(math.floor(math.log10(linthresh) + 1e-9))
    decades = []
    for side, limit in ((-1, -lo), (1, hi)):
        if limit >= linthresh:
            decades += [(side, k) for k in range(k0, int(math.floor(math.log10(limit) + 1e-9)) + 1)]
    fig_w, fig_h = ax.figure.get_size_inches()
    box = ax.get_position()
    length = box.width * fig_w if axis == "x" else box.height * fig_h
    widths = len(decades) + (1 if lo < 0 else 0) + (1 if hi > 0 else 0)  # the linear range: a decade a side
    stride = 1
    while stride * length / max(widths, 1) < spacing and stride < len(decades):
        stride += 1
    major = [0.0] if lo <= 0 <= hi else []
    minor = []
    for side, k in decades:
        labelled = (k - k0) % stride == 0 and (stride == 1 or k > k0)
        (major if labelled else minor).append(side * 10.0 ** k)
    axis_obj = getattr(ax, f"{axis}axis")
    axis_obj.set_major_locator(FixedLocator(sorted(major)))
    axis_obj.set_minor_locator(FixedLocator(sorted(minor)) if minor else NullLocator())
    axis_obj.set_major_formatter(FuncFormatter(lambda v, _: _decade_label(v)))
    axis_obj.set_minor_formatter(NullFormatter())


class _PlainLogLocator(LogLocator):
    """Major ticks at 1, 2, 3, 5 x 10^k; at 1, 1.5, 2, 3, 4, 5, 7 x 10^k where the axis
    spans less than about a decade, so that it still carries three or more labels."""

    def tick_values(self, vmin, vmax):
        lo, hi = sorted((vmin, vmax))
        narrow = lo > 0 and hi / lo < 12.0
        self._subs = np.array((1, 1.5, 2, 3, 4, 5, 7) if narrow else (1, 2, 3, 5), dtype=float)
        return super().tick_values(vmin, vmax)


def plain_log_axis(ax, axis="y"):
    """A log axis labelled as plain numbers (hours, kilometres) at 1, 2, 3, 5 x 10^k,
    more on a narrow axis; no minor labels to collide."""
    a = getattr(ax, f"{axis}axis")
    a.set_major_locator(_PlainLogLocator(subs=(1, 2, 3, 5)))
    a.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    a.set_minor_formatter(NullFormatter())


def integer_axis(ax, axis="y"):
    """Counts: whole-number ticks only."""
    getattr(ax, f"{axis}axis").set_major_locator(MaxNLocator(integer=True))


def marker_area(a):
    """Marker area (points^2) of a fragment of semi-major axis a (m) in the spin-vs-shape
    panels: proportional to a, as the symbol size of the paper's Figs. 1-2."""
    return np.clip(np.asarray(a, dtype=float), 1.0, None) * 0.8


def size_legend(ax, a_values, **kwargs):
    """A legend that says what the marker size means: two or three round semi-major axes
    within the range of a_values (m), drawn at marker_area."""
    a_values = np.asarray(a_values, dtype=float)
    if a_values.size == 0:
        return None
    lo, hi = max(a_values.min(), 1.0), max(a_values.max(), 1.0)
    choices = sorted({s * 10.0 ** k for k in range(0, 5) for s in (1, 2, 5)})
    inside = [v for v in choices if lo <= v <= hi] or [float(f"{hi:.1g}")]
    picks = [inside[0], inside[len(inside) // 2], inside[-1]]
    picks = sorted(set(picks))
    handles = [Line2D([], [], ls="none", marker="o", markersize=math.sqrt(float(marker_area(v))),
                      markerfacecolor="0.85", markeredgecolor="k", markeredgewidth=0.4) for v in picks]
    kwargs.setdefault("loc", "upper right")
    kwargs.setdefault("title", "size: a (m)")
    kwargs.setdefault("handletextpad", 0.3)
    kwargs.setdefault("borderaxespad", 0.3)
    return ax.legend(handles, [f"{v:g}" for v in picks], **kwargs)


def legend_axes(fig, spec, handles, labels, **kwargs):
    """A legend in its own axes (a row or column of the figure's grid, axis off), so
    the layout keeps room for it and it covers no data."""
    ax = fig.add_subplot(spec)
    ax.set_axis_off()
    kwargs.setdefault("loc", "center")
    kwargs.setdefault("borderaxespad", 0.0)
    ax.legend(handles, labels, **kwargs)
    return ax


def colour_key(ax, entries, **kwargs):
    """A legend of coloured dots, e.g. [(ESCAPING, "escaping"), (BOUND, "bound")]."""
    handles = [Line2D([], [], ls="none", marker="o", markersize=5, markerfacecolor=c, markeredgecolor="none")
               for c, _ in entries]
    return ax.legend(handles, [t for _, t in entries], **kwargs)
