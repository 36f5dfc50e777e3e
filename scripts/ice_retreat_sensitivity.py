#!/usr/bin/python3
"""Sensitivity of the outgassing verdict from receding ice (thermal effect ice_retreat)
to the mantle and the ice: one axis at a time from configs/outgassing_ice_retreat.yaml.

    /usr/bin/python3 scripts/ice_retreat_sensitivity.py [BIN] [--out DIR] [--csv FILE]

For each point: the H2O table after the host-star passage and after the 2017 passage,
the water the model produces over the observed span (kg), the smallest Q/Q_req over the
span, and the produced mass over the needed one. Each point is a full run of the scene
(~4 s); DIR (default out/ice_retreat_sensitivity) keeps the artifacts.
"""
import argparse
import csv
import os
import subprocess
import sys

import h5py

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import tidalfrag  # noqa: E402  (tidalfrag.replaced: a fresh temporary renamed over the target, never a link)

SCENE = "configs/outgassing_ice_retreat.yaml"
POINTS = [
    ("base (k 0.001 W/m/K, porosity 0.5, grain 100 um, f 0.5, sub-solar)", []),
    ("conductivity 0.01 W/m/K", ["thermal.material.conductivity=0.01 W/m/K"]),
    ("conductivity 0.1 W/m/K", ["thermal.material.conductivity=0.1 W/m/K"]),
    ("porosity 0.3", ["thermal.ice_retreat.porosity=0.3"]),
    ("porosity 0.8", ["thermal.ice_retreat.porosity=0.8"]),
    ("grain radius 10 um", ["thermal.ice_retreat.grain_radius=10 um"]),
    ("grain radius 1 mm", ["thermal.ice_retreat.grain_radius=1 mm"]),
    ("grain radius 1 cm", ["thermal.ice_retreat.grain_radius=1 cm"]),
    ("H2O ice fraction 0.1", ["thermal.ice_retreat.H2O.ice_mass_fraction=0.1"]),
    ("H2O ice fraction 0.9", ["thermal.ice_retreat.H2O.ice_mass_fraction=0.9"]),
    ("fast rotator (mean mu 1/4, over S)", ["thermal.effects=[ice_retreat, rotation]"]),
    ("no host-star passage: ice at the surface 51,000 d before perihelion", ["-thermal.formation", "outgassing.inventory.dry_depth=0 m"]),
    ("all favourable: k 0.1, porosity 0.8, grain 1 cm, f 0.9",
     ["thermal.material.conductivity=0.1 W/m/K", "thermal.ice_retreat.porosity=0.8",
      "thermal.ice_retreat.grain_radius=1 cm", "thermal.ice_retreat.H2O.ice_mass_fraction=0.9"]),
]


def column(h5, run, name, species="H2O"):
    names = [n.decode() if isinstance(n, bytes) else str(n) for n in h5[f"{run}/ice/species_names"][()]]
    return h5[f"{run}/ice/{name}"][()][:, names.index(species)]


def point(binary, out_dir, sets):
    cmd = [binary, "-q", "run", SCENE, "--out", out_dir]
    for s in sets:  # "-KEY" removes a key
        cmd += ["--unset", s[1:]] if s.startswith("-") else ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with h5py.File(os.path.join(out_dir, "thermal.h5"), "r") as t, \
            h5py.File(os.path.join(out_dir, "outgassing.h5"), "r") as o:
        return {
            "z_formation_m": column(t, "formation/run_000", "table_depth")[-1] if "formation" in t else 0.0,
            "z_passage_m": column(t, "passage/run_000", "table_depth")[-1],
            "produced_kg": o["bodies/model_mass_span"][0],
            "needed_kg": o["bodies/required_mass_span"][0],
            "min_Q_over_Qreq": o["bodies/model_minimum_rate_margin"][0],
            "mass_margin": o["bodies/model_mass_margin"][0],
            "area_m2": o["bodies/matched_area"][0],
        }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("binary", nargs="?", default="build/tidalfrag")
    ap.add_argument("--out", default="out/ice_retreat_sensitivity")
    ap.add_argument("--csv", help="also write the table as CSV")
    a = ap.parse_args()
    rows = []
    print("| point | H2O table after formation (m) | after 2017 (m) | area (m^2) | water over the span (kg) "
          "| needed (kg) | min Q/Q_req | produced/needed |")
    print("|---|---|---|---|---|---|---|---|")
    for i, (label, sets) in enumerate(POINTS):
        r = point(a.binary, os.path.join(a.out, f"point_{i:02d}"), sets)
        r["point"] = label
        rows.append(r)
        print(f"| {label} | {r['z_formation_m']:.4f} | {r['z_passage_m']:.4f} | {r['area_m2']:.3g} "
              f"| {r['produced_kg']:.3g} | {r['needed_kg']:.3g} | {r['min_Q_over_Qreq']:.3g} "
              f"| {r['mass_margin']:.3g} |", flush=True)
    if a.csv:
        with tidalfrag.replaced(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)


if __name__ == "__main__":
    main()
