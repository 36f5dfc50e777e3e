"""Smoke run of the Python fuzz target for tidalfrag.load (fuzz/fuzz_load.py), and a
test that its driver sees a crash and a hang (ctest python.fuzz_load)."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SOURCE = os.environ.get("TIDALFRAG_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
TARGET = os.path.join(SOURCE, "fuzz", "fuzz_load.py")
SECONDS = os.environ.get("TIDALFRAG_FUZZ_LOAD_SECONDS", "5")


class FuzzLoadTest(unittest.TestCase):
    def setUp(self):
        self.findings = tempfile.mkdtemp(prefix="tidalfrag_fuzz_findings.")

    def tearDown(self):
        shutil.rmtree(self.findings, ignore_errors=True)

    def fuzz(self, *extra, env=None):
        return subprocess.run([sys.executable, TARGET, "--findings", self.findings, *extra],
                              capture_output=True, text=True, timeout=120, env=env)

    def test_a_bounded_run_finds_nothing(self):
        p = self.fuzz("--seconds", SECONDS)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertRegex(p.stdout, r"fuzz_load: \d+ cases in .* 0 finding")
        executed = int(p.stdout.split("fuzz_load: ")[-1].split()[0])
        self.assertGreater(executed, 100)
        self.assertEqual(os.listdir(self.findings), [])

    def test_the_driver_sees_a_crash_and_a_hang(self):
        for kind in ("crash", "hang"):
            env = dict(os.environ, TIDALFRAG_FUZZ_LOAD_SELF_TEST=kind)
            p = self.fuzz("--seconds", "30", "--hang-seconds", "5", env=env)  # a loaded box is slow
            self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
            self.assertIn("signal 11" if kind == "crash" else "hang: case", p.stdout)
            self.assertEqual(len(os.listdir(self.findings)), 1, kind)
            shutil.rmtree(self.findings)
            os.mkdir(self.findings)


if __name__ == "__main__":
    unittest.main(verbosity=2)
