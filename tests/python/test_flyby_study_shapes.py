"""scripts/flyby_study.py --shapes on a small table built so that every statistic is
known by hand: five paper fragments (>= 1e6 kg) with c/a 0.1-0.5, one light fragment
and two single spheres that must be left out of the paper's columns."""
import csv
import os
import subprocess
import sys
import tempfile

src = os.environ.get("TIDALFRAG_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
script = os.path.join(src, "scripts", "flyby_study.py")

# count, mass, a, b/a, c/a, P (s), lambda, escaping, f_E
rows = [
    (400, 4.0e8, 100, 0.5, 0.1, 3600 * 10, 0.95, 0, 0.40),
    (300, 3.0e8, 90, 0.5, 0.2, 3600 * 20, 0.50, 0, 0.30),
    (200, 2.0e8, 80, 0.6, 0.3, 3600 * 30, -0.2, 0, 0.20),
    (50, 5.0e7, 40, 0.7, 0.4, 3600 * 40, 0.99, 0, 0.10),
    (10, 2.0e6, 20, 0.8, 0.5, 3600 * 50, 0.10, 0, 0.05),
    (3, 5.0e5, 10, 0.9, 0.05, 3600 * 60, 0.10, 0, 0.90),  # light: not a paper fragment
    (1, 2.0e5, 5, 1.0, 1.0, 3600 * 1, 1.0, 0, 0.95),      # single spheres
    (1, 2.0e5, 5, 1.0, 1.0, 3600 * 1, 1.0, 0, 0.95),
]
total = sum(r[1] for r in rows)

with tempfile.TemporaryDirectory() as tmp:
    table = os.path.join(tmp, "hand_fragments.csv")
    with open(table, "w") as f:
        f.write("# tidalfrag fragment table: hand\n# min_spheres = 2\n# end_time = 3600\n"
                "# periastron_distance = 3.5e8\n# eccentricity = 0.999999\n")
        f.write("count,mass,a,b_over_a,c_over_a,effective_spin_period,rotation_index,escaping,"
                "energy_change_fraction\n")
        for r in rows:
            f.write(",".join(repr(float(v)) if isinstance(v, float) else str(v) for v in r) + "\n")
    shapes_csv = os.path.join(tmp, "shapes.csv")
    subprocess.run([sys.executable, script, table, "--min-count", "5", "--shapes-csv", shapes_csv],
                   check=True, capture_output=True, text=True)
    with open(shapes_csv, newline="") as f:
        (got,) = list(csv.DictReader(f))

expect = {
    "run": "hand",
    "paper_fragments": 5,                      # the five of >= 1e6 kg
    "ca_q25": 0.2, "ca_median": 0.3, "ca_q75": 0.4, "ca_min": 0.1,
    "n_ca_lt_0.3": 2, "n_ca_lt_0.2": 1,
    "tumbling": 3 / 5,                          # of the five of >= 5 spheres, |lambda| < 0.9
    "P_median_h": 30.0,
    "n_100": 3, "mass_100": 9.0e8 / total, "median_ca_100": 0.2,
}
for key, value in expect.items():
    if isinstance(value, str):
        assert got[key] == value, (key, got[key], value)
    else:
        assert abs(float(got[key]) - value) < 1.5e-3, (key, got[key], value)
largest = [float(x) for x in got["largest_5"].split("/")]
want = [m / total for m in (4.0e8, 3.0e8, 2.0e8, 5.0e7, 2.0e6)]
assert all(abs(x - y) < 1e-3 for x, y in zip(largest, want)), (largest, want)
print("flyby_study --shapes: every statistic of the hand-built table as computed by hand")
