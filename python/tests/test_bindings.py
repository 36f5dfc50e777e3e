"""The compiled bindings (tidalfrag.engine, module tidalfrag._core) against the command
line on the same scenes (ctest python.bindings): the tiny flyby stepped in-process to
its end_time gives dem.h5's particles bit for bit and the same fragments; a thermal
column on the scene's orbit gives thermal.h5's temperatures. TIDALFRAG_BIN names the
executable, TIDALFRAG_CORE the folder holding tidalfrag/_core*.so.
"""
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

SOURCE = os.environ.get("TIDALFRAG_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "python"))
import tidalfrag  # noqa: E402
from tidalfrag import engine  # noqa: E402

TINY = os.path.join(SOURCE, "configs", "tiny_flyby.yaml")
FIG3B = os.path.join(SOURCE, "configs", "fig3b_fragment.yaml")
TINY_SETS = {"flyby.end_time": "1 h", "flyby.snapshots.times": "[0 h]"}
THERMAL_SETS = {"thermal.formation.end_time": "10 d", "thermal.output.samples": 300}
# The tiny flyby's scene as keyword arguments (configs/tiny_flyby.yaml).
TINY_KWARGS = dict(
    star={"mass": "0.5 M_sun", "radius": "0.5 R_sun", "kind": "main_sequence"},
    orbit={"periastron_distance": "3.5e8 m", "eccentricity": 0.999999},
    flyby={"effects": ["self_gravity", "friction", "rolling", "twisting", "stellar_tide"],
           "start_time": "-1 h", "end_time": "1 h",
           "material": {"preset": "phi35", "max_overlap_fraction": 0.05, "expected_max_speed": 0.05},
           "integration": {"steps_per_contact": 15, "gravity_interval": 2, "gravity_solver": "direct"}})


class BindingsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="tidalfrag_bind.")
        cls.cli = tidalfrag.run(TINY, out=os.path.join(cls.tmp, "tiny"), quiet=True, stream=False, sets=TINY_SETS)
        cls.dem = tidalfrag.load(cls.cli.artifacts["dem"])
        cls.pile = engine.load_pile(cls.cli.artifacts["aggregate"])

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_version_is_the_packages(self):
        self.assertEqual(engine.__version__, tidalfrag.__version__)

    def test_the_pile_is_the_aggregate(self):
        agg = tidalfrag.load(self.cli.artifacts["aggregate"])
        # read_aggregate puts the centre of mass at the origin (a shift of ~1e-14 m)
        np.testing.assert_allclose(self.pile["position"], agg["particles/position"], rtol=0, atol=1e-12)
        com = (self.pile["mass"][:, None] * self.pile["position"]).sum(0) / self.pile["mass"].sum()
        self.assertLess(np.abs(com).max(), 1e-12)
        np.testing.assert_array_equal(self.pile["radius"], agg["particles/radius"])
        np.testing.assert_array_equal(self.pile["mass"], agg["particles/mass"])
        self.assertEqual(self.pile["position"].shape, (250, 3))

    def test_a_flyby_stepped_in_process_is_the_command_lines_bit_for_bit(self):
        sim = engine.Flyby.from_scene(TINY, pile=self.pile, sets=TINY_SETS)
        self.assertEqual(sim.time, self.dem.attrs["start_time"])
        self.assertEqual(sim.time_step, self.dem.attrs["time_step"])
        sim.integrate(0.0)
        self.assertLess(abs(sim.time), sim.time_step)
        steps = sim.run_to_end()
        self.assertGreater(steps, 1000)
        self.assertEqual(sim.time, self.dem.attrs["end_time"])
        p = sim.particles()
        for name in ("position", "velocity", "spin", "radius", "mass"):
            np.testing.assert_array_equal(p[name], self.dem["particles/" + name], err_msg=name)
        # the same fragments: the count the command line reports, the same masses and axes
        table, cli = sim.fragment_table(), self.dem.fragment_table()
        self.assertEqual(len(table), len(cli))
        self.assertGreater(len(table), 5)
        np.testing.assert_array_equal(table.mass, cli.mass)
        np.testing.assert_array_equal(table.count, cli["count"])
        np.testing.assert_array_equal(table.a, cli.a)
        everything = sim.fragment_table(all_rows=True)
        self.assertEqual(len(everything), len(self.dem.fragment_table(all_rows=True)))
        np.testing.assert_array_equal(sim.fragments()["particle_fragment"], self.dem["particles/fragment"])

    def test_keyword_arguments_are_the_same_scene(self):
        a = engine.Flyby.from_scene(TINY, pile=self.pile, sets=TINY_SETS)
        b = engine.Flyby(self.pile, **TINY_KWARGS)
        self.assertEqual(a.start_time, b.start_time)
        self.assertEqual(a.time_step, b.time_step)
        a.step(300)
        b.step(300)
        self.assertEqual(a.steps, b.steps)
        np.testing.assert_array_equal(a.particles()["position"], b.particles()["position"])
        d = b.diagnostics()
        self.assertGreater(d["contact_count"], 0)
        self.assertLess(d["total_energy"], 0.0)  # bound pile

    def test_bad_input_is_a_value_error_naming_the_key(self):
        kwargs = dict(TINY_KWARGS, flyby=dict(TINY_KWARGS["flyby"], end_time="1 parsec"))
        with self.assertRaises(ValueError) as cm:
            engine.Flyby(self.pile, **kwargs)
        self.assertIn("end_time", str(cm.exception))
        with self.assertRaises(ValueError) as cm:
            engine.Flyby.from_scene(TINY, pile=self.pile, sets={"flyby.material.preset": "granite"})
        self.assertIn("preset", str(cm.exception))
        short = dict(self.pile, velocity=self.pile["velocity"][:-1])
        with self.assertRaises(ValueError) as cm:
            engine.Flyby(short, **TINY_KWARGS)
        self.assertIn("velocity", str(cm.exception))
        with self.assertRaises(ValueError):
            engine.load_pile(os.path.join(self.tmp, "missing.h5"))

    def test_a_thermal_column_on_the_scenes_orbit_is_the_command_lines(self):
        r = tidalfrag.run(FIG3B, out=os.path.join(self.tmp, "fig3b"), quiet=True, stream=False, sets=THERMAL_SETS)
        art = tidalfrag.load(r.artifacts["thermal"])
        run = art.group("formation/run_000")
        q, e = 3.5e8, 1.0  # the orbit of configs/fig3b_fragment.yaml
        col = engine.thermal_column(FIG3B, sets=THERMAL_SETS, periastron_distance=q, eccentricity=e,
                                    start_time=run.attrs["start_time"], end_time=run.attrs["end_time"],
                                    initial_temperature=run.attrs["initial_temperature"])
        np.testing.assert_array_equal(col["time"], run["time"])
        np.testing.assert_array_equal(col["surface_temperature"], run["surface_temperature"])
        np.testing.assert_array_equal(col["temperature"], run["temperature"])
        self.assertEqual(list(col["species_names"]), list(run["species_names"]))
        self.assertGreater(col["peak_surface_temperature"], 1000.0)
        # a wider orbit is colder: the column really runs on the orbit it is given
        far = engine.thermal_column(FIG3B, sets=THERMAL_SETS, periastron_distance=10 * q, eccentricity=e,
                                    start_time=run.attrs["start_time"], end_time=run.attrs["end_time"],
                                    initial_temperature=run.attrs["initial_temperature"])
        self.assertLess(far["peak_surface_temperature"], 0.5 * col["peak_surface_temperature"])


if __name__ == "__main__":
    unittest.main(verbosity=2)
