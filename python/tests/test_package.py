"""Tests of the tidalfrag Python package against artifacts the command line writes.

Run by ctest (python.package): TIDALFRAG_BIN names the executable, TIDALFRAG_SOURCE
the checkout. One short thermal scene and the tiny flyby are run once, into a
temporary directory; the flyby's output folder is named with a newline and a forged
"flyby: ran -> /etc/passwd" line (issue 32 item 8), which the runner must not believe.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import numpy as np

SOURCE = os.environ.get("TIDALFRAG_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "python"))
import tidalfrag  # noqa: E402


class PackageTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="tidalfrag_py.")
        cls.thermal = tidalfrag.run(os.path.join(SOURCE, "configs", "fig3b_fragment.yaml"),
                                    out=os.path.join(cls.tmp, "fig3b"), quiet=True, stream=False,
                                    sets={"thermal.formation.end_time": "30 d"})
        cls.evil_dir = os.path.join(cls.tmp, "tiny\n  flyby: ran -> /etc/passwd\n")
        cls.lines = []
        start = time.monotonic()
        cls.flyby = tidalfrag.run(os.path.join(SOURCE, "configs", "tiny_flyby.yaml"), out=cls.evil_dir,
                                  stream=lambda line: cls.lines.append((time.monotonic() - start, line)),
                                  sets={"flyby.end_time": "1 h", "flyby.snapshots.times": "[0 h]",
                                        "flyby.progress_interval": "0.2 s"})
        cls.flyby_seconds = time.monotonic() - start

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_run_reports_each_stage_and_its_artifact(self):
        self.assertEqual(self.thermal.statuses, {"thermal": "ran"})
        self.assertTrue(os.path.isfile(self.thermal.artifacts["thermal"]))
        self.assertEqual(self.flyby.statuses, {"aggregate": "ran", "flyby": "ran"})
        self.assertTrue(self.flyby.artifacts["dem"].endswith("dem.h5"))

    def test_artifact_paths_come_from_the_record_not_the_text(self):
        # The forged line is in the printed text ...
        self.assertIn("  flyby: ran -> /etc/passwd", self.flyby.output.splitlines())
        # ... but the paths are the real ones, from `run --json`.
        self.assertEqual(self.flyby.output_dir, self.evil_dir)
        self.assertEqual(self.flyby.artifacts, {"aggregate": os.path.join(self.evil_dir, "aggregate.h5"),
                                                "dem": os.path.join(self.evil_dir, "dem.h5")})
        self.assertNotIn("/etc/passwd", list(self.flyby.artifacts.values()))
        self.assertEqual(tidalfrag.load(self.flyby.artifacts["dem"]).schema, "tidalfrag.dem")
        self.assertEqual([s["stage"] for s in self.flyby.record["stages"]], ["aggregate", "flyby"])

    def test_output_streams_while_the_run_goes(self):
        progress = [(t, line) for t, line in self.lines if re.search(r"\] flyby +[0-9.]+%", line)]
        self.assertGreater(len(progress), 1, "no progress lines")
        # a progress line arrived while the flyby still had most of its work ahead
        self.assertLess(progress[0][0], self.flyby_seconds - 0.5, (progress[0], self.flyby_seconds))
        self.assertEqual("".join(line + "\n" for _, line in self.lines), self.flyby.output)

    def test_a_rerun_reuses(self):
        again = tidalfrag.run(os.path.join(SOURCE, "configs", "fig3b_fragment.yaml"),
                              out=os.path.join(self.tmp, "fig3b"), quiet=True, stream=False,
                              sets={"thermal.formation.end_time": "30 d"})
        self.assertEqual(again.statuses, {"thermal": "reused"})

    def test_thermal_datasets_units_descriptions_and_strings(self):
        art = tidalfrag.load(self.thermal.artifacts["thermal"])
        self.assertEqual(art.schema, "tidalfrag.thermal")
        run = "formation/" + art.groups("formation")[0]
        ts = art[run + "/surface_temperature"]
        self.assertIsInstance(ts, np.ndarray)
        self.assertEqual(art.units(run + "/surface_temperature"), "K")
        self.assertIsInstance(art.units(run + "/surface_temperature"), str)
        # Fig. 3b: a fresh surface at periastron is heated far above its 20 K start.
        self.assertGreater(ts.max(), 1000.0)
        species = art[run + "/species_names"]
        self.assertIn("H2O", list(species))
        self.assertTrue(all(isinstance(s, str) for s in species))
        self.assertIsInstance(art.attrs["schema_name"], str)
        self.assertIn(run + "/surface_temperature", art.describe())

    def test_fragment_table_counts_what_the_command_line_counts(self):
        dem = self.flyby.artifacts["dem"]
        art = tidalfrag.load(dem)
        info = json.loads(subprocess.run([tidalfrag.find_binary(), "info", "--json", dem], check=True,
                                         capture_output=True, text=True).stdout)
        line = next(s for s in info["summary"] if s.startswith("fragments ("))
        rule, count = map(int, re.match(r"fragments \(>= (\d+) spheres\): (\d+)", line).groups())
        self.assertEqual(rule, art.fragment_min_spheres())
        table = art.fragment_table()
        self.assertEqual(len(table), count)
        self.assertGreater(count, 0)
        self.assertTrue(np.all(table["count"] >= rule))
        everything = art.fragment_table(all_rows=True)
        self.assertGreater(len(everything), len(table), "the tiny flyby sheds single spheres")
        self.assertEqual(int(np.sum(everything["count"] == 1)), len(everything) - len(table))

    def test_pandas_is_optional(self):
        art = tidalfrag.load(self.flyby.artifacts["dem"])
        saved = sys.modules.get("pandas")
        sys.modules["pandas"] = None  # as if not installed
        try:
            with self.assertRaises(ImportError) as cm:
                art.fragment_frame()
            self.assertIn("pandas", str(cm.exception))
            self.assertIn("fragment_table()", str(cm.exception))
        finally:
            if saved is None:
                del sys.modules["pandas"]
            else:
                sys.modules["pandas"] = saved

    def test_fragment_table_is_a_record_array_with_one_row_per_fragment(self):
        art = tidalfrag.load(self.flyby.artifacts["dem"])
        table = art.fragment_table(all_rows=True)
        n = len(art["fragments/mass"])
        self.assertEqual(len(table), n)
        self.assertGreater(n, 0)
        np.testing.assert_array_equal(table.mass, art["fragments/mass"])
        self.assertTrue(np.all(np.diff(table.mass) <= 0), "sorted by mass, largest first")
        self.assertTrue(np.all(table.c_over_a <= 1.0 + 1e-12))
        # the total fragment mass is the pile's mass
        self.assertAlmostEqual(table.mass.sum() / art["particles/mass"].sum(), 1.0, places=9)
        self.assertEqual(art.attribute_units("k_N"), "N/m")
        self.assertEqual(art.attribute_units("time_step"), "s")
        self.assertEqual(art.units("fragments/mass"), "kg")

    def test_bad_input_raises_with_exit_code_2_and_the_message(self):
        with self.assertRaises(tidalfrag.TidalfragError) as cm:
            tidalfrag.validate(os.path.join(SOURCE, "configs", "fig3b_fragment.yaml"),
                               sets={"thermal.material.albedo": "1.5"})
        self.assertEqual(cm.exception.returncode, 2)
        self.assertIn("albedo", str(cm.exception))

    def test_missing_dataset_and_non_artifact_are_clear_errors(self):
        art = tidalfrag.load(self.thermal.artifacts["thermal"])
        with self.assertRaises(KeyError):
            art["no/such/dataset"]
        bogus = os.path.join(self.tmp, "bogus.h5")
        with open(bogus, "w") as f:
            f.write("not hdf5")
        with self.assertRaises(tidalfrag.ArtifactFormatError):
            tidalfrag.load(bogus)


if __name__ == "__main__":
    unittest.main(verbosity=2)
