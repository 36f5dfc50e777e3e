#!/usr/bin/python3
"""Figure 2a on several piles: the flyby_study statistics of every finished point of a
sweep over the friction preset and the pile (configs/sweep_fig2a_piles.yaml), one row
per point, then per angle the range over piles, as a Markdown table.

    /usr/bin/python3 scripts/fig2a_piles_table.py out/sweep_fig2a_piles [--csv TABLE.csv] [--plot PNG]
    /usr/bin/python3 scripts/fig2a_piles_table.py docs/data/fig2a_n2000_piles.csv --plot PNG

A point whose dem.h5 is not written yet (still running) is left out and named. Given a
table it wrote (--csv), it prints and draws from that instead of the sweep. --plot
draws the median and the smallest c/a against the friction angle, one marker per pile,
with each angle's mean and sample standard deviation."""
import argparse
import collections
import csv
import glob
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flyby_study  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import tidalfrag  # noqa: E402  (tidalfrag.replaced: never writes through a link)

KEYS = ["fragments", "largest", "median_ca", "min_ca", "n_ca_lt_0.3", "max_fE"]


def point_label(name):
    preset = re.search(r"preset=(phi\d+)", name)
    pile = re.search(r"seed(\d+)", name)
    return (preset.group(1) if preset else "?"), ("pile %s" % pile.group(1) if pile else "?")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep_dir", help="the sweep's output_dir, or a table written with --csv")
    ap.add_argument("--csv", default="", help="write the rows to this CSV table")
    ap.add_argument("--plot", default="", help="draw c/a against the friction angle into this PNG")
    a = ap.parse_args()
    rows, waiting = ([], []) if not a.sweep_dir.endswith(".csv") else (read_table(a.sweep_dir), [])
    for d in [] if a.sweep_dir.endswith(".csv") else sorted(glob.glob(os.path.join(a.sweep_dir, "*__*"))):
        if not os.path.isfile(os.path.join(d, "dem.h5")):
            waiting.append(os.path.basename(d))
            continue
        r = flyby_study.row(d, 5)
        r["preset"], r["pile"] = point_label(os.path.basename(d))
        rows.append(r)
    rows.sort(key=lambda r: (r["preset"], r["pile"]))
    print("| phi (preset) | pile | steps | fragments | largest | median c/a | min c/a | c/a < 0.3 | max f_E |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %s | %d | %d | %.3f | %.2f | %.2f | %d | %.2f |" % (
            r["preset"][3:], r["pile"], r["steps"], r["fragments"], r["largest"], r["median_ca"], r["min_ca"],
            r["n_ca_lt_0.3"], r["max_fE"]))
    by_angle = collections.OrderedDict()
    for r in rows:
        by_angle.setdefault(r["preset"], []).append(r)
    print()
    print("| phi | piles | median c/a | min c/a | c/a < 0.3 | fragments | largest |")
    print("|---|---|---|---|---|---|---|")
    for preset, rs in by_angle.items():
        span = lambda k, f: (f % min(x[k] for x in rs)) + ("" if len(rs) == 1 else " .. " + f % max(x[k] for x in rs))
        print("| %s | %d | %s | %s | %s | %s | %s |" % (preset[3:], len(rs), span("median_ca", "%.2f"),
                                                       span("min_ca", "%.2f"), span("n_ca_lt_0.3", "%d"),
                                                       span("fragments", "%d"), span("largest", "%.3f")))
    if waiting:
        print("\nnot finished: " + ", ".join(waiting))
    if a.csv:
        with tidalfrag.replaced(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["preset", "pile", "steps"] + KEYS)
            for r in rows:
                w.writerow([r["preset"], r["pile"], r["steps"]] + [r[k] for k in KEYS])
    if a.plot:
        plot(by_angle, a.plot)


def read_table(path):
    """The rows of a table this script wrote (--csv)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r["steps"] = int(r["steps"])
        for k in KEYS:
            r[k] = int(r[k]) if k in ("fragments", "n_ca_lt_0.3") else float(r[k])
    return rows


def plot(by_angle, path):
    """Median and smallest c/a against the friction angle: a marker per pile, the mean and
    sample standard deviation per angle (the noise floor the trend is judged against)."""
    import statistics

    import figure_style as style

    fig, axes = style.subplots(style.DOUBLE, 2.8, 1, 2, sharex=True)
    piles = sorted({r["pile"] for rs in by_angle.values() for r in rs})
    markers = dict(zip(piles, "osD^v"))
    for ax, key, title in ((axes[0], "median_ca", "median c/a"), (axes[1], "min_ca", "smallest c/a")):
        angles, means, sds = [], [], []
        for preset, rs in by_angle.items():
            phi = float(preset[3:])
            for r in rs:
                ax.plot(phi + 0.25 * (piles.index(r["pile"]) - 1), r[key], markers[r["pile"]], ms=4,
                        color="0.45", mfc="none", label=r["pile"])
            values = [r[key] for r in rs]
            angles.append(phi)
            means.append(statistics.mean(values))
            sds.append(statistics.stdev(values) if len(values) > 1 else 0.0)
        ax.errorbar(angles, means, yerr=sds, color="tab:red", capsize=3, lw=1.0, marker="_", ms=10,
                    label="mean, sample sd")
        ax.set_xlabel("friction angle (deg)")
        ax.set_ylabel(title)
        ax.set_xticks(angles)
    handles, labels = axes[0].get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    axes[0].legend(unique.values(), unique.keys(), loc="upper right", ncol=2)
    fig.suptitle("Fig. 2a at N = 2,000, %d piles per angle (d_p = 3.5e8 m, C = 0, converged; "
                 "fragments of >= 5 spheres)" % len(piles))
    style.save(fig, path)


if __name__ == "__main__":
    main()
