#!/usr/bin/python3
"""Figure 2a on several piles: the flyby_study statistics of every finished point of a
sweep over the friction preset and the pile (configs/sweep_fig2a_piles.yaml), one row
per point, then per angle the range over piles, as a Markdown table.

    /usr/bin/python3 scripts/fig2a_piles_table.py out/sweep_fig2a_piles [--csv TABLE.csv]

A point whose dem.h5 is not written yet (still running) is left out and named."""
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
    ap.add_argument("sweep_dir")
    ap.add_argument("--csv", default="")
    a = ap.parse_args()
    rows, waiting = [], []
    for d in sorted(glob.glob(os.path.join(a.sweep_dir, "*__*"))):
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


if __name__ == "__main__":
    main()
