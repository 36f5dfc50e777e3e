"""scripts/fig2a_piles_table.py on its own committed table: the rows read back to the
same values (--csv round trip), the per-angle ranges are printed, and --plot draws the
c/a-against-angle figure."""
import csv
import os
import subprocess
import sys
import tempfile

src = os.environ.get("TIDALFRAG_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
table = os.path.join(src, "docs", "data", "fig2a_n2000_piles.csv")
script = os.path.join(src, "scripts", "fig2a_piles_table.py")

with tempfile.TemporaryDirectory() as tmp:
    again, png = os.path.join(tmp, "again.csv"), os.path.join(tmp, "piles.png")
    out = subprocess.run([sys.executable, script, table, "--csv", again, "--plot", png],
                         check=True, capture_output=True, text=True).stdout
    with open(table, newline="") as a, open(again, newline="") as b:
        rows_a, rows_b = list(csv.DictReader(a)), list(csv.DictReader(b))
    assert len(rows_a) == len(rows_b) > 0, (len(rows_a), len(rows_b))
    for x, y in zip(rows_a, rows_b):
        assert x.keys() == y.keys(), (x.keys(), y.keys())
        for k in x:
            same = x[k] == y[k] or float(x[k]) == float(y[k])
            assert same, (k, x[k], y[k])
    angles = sorted({r["preset"] for r in rows_a})
    for preset in angles:
        piles = sum(r["preset"] == preset for r in rows_a)
        assert "| %s | %d |" % (preset[3:], piles) in out, (preset, out)
    assert os.path.getsize(png) > 10000, os.path.getsize(png)
print("fig2a_piles_table: the table reads back, %d angles summarised, figure drawn" % len(angles))
