"""The package installs and imports outside the checkout (ctest python.install):

1. ``pip install --no-build-isolation --no-index --no-deps --target DIR`` of a copy of
   python/ (offline, Debian's setuptools; --target sees no installed package, so numpy
   stays the system's: --no-deps), imported from DIR with the checkout out of reach;
2. ``cmake --install BUILD --prefix P``: the package (and the compiled module when it
   is built) in P/lib/python3.X/dist-packages, finding P/bin/tidalfrag by itself; the
   installed examples/figure3.py runs from another folder and writes ./out/figure3.png;
3. ``__version__`` is the project VERSION (TIDALFRAG_PROJECT_VERSION, from CMake) and
   what ``tidalfrag --version`` prints.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SOURCE = os.environ.get("TIDALFRAG_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
BUILD = os.environ.get("TIDALFRAG_BUILD_DIR", "")
VERSION = os.environ.get("TIDALFRAG_PROJECT_VERSION", "")
BINARY = os.environ.get("TIDALFRAG_BIN", "")
HAVE_CORE = os.environ.get("TIDALFRAG_HAVE_CORE", "0") == "1"
SEALED = os.path.join(SOURCE, "fuzz", "corpus", "artifact", "dem_v110.h5")

PROBE = """
import os, sys, tidalfrag
print(os.path.realpath(tidalfrag.__file__))
print(tidalfrag.__version__)
art = tidalfrag.load(sys.argv[1])
print(art.schema)
print(os.path.isfile(os.path.join(os.path.dirname(tidalfrag.__file__), "py.typed")))
"""


def clean_env(pythonpath):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("TIDALFRAG_", "PYTHON"))}
    env["PYTHONPATH"] = pythonpath
    return env


class InstallTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="tidalfrag_install.")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def probe(self, pythonpath, *code_and_args):
        p = subprocess.run(["/usr/bin/python3", "-c", *code_and_args], cwd=self.tmp, env=clean_env(pythonpath),
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        return p.stdout.split("\n")

    def test_the_version_is_the_projects(self):
        sys.path.insert(0, os.path.join(SOURCE, "python"))
        import tidalfrag
        self.assertTrue(VERSION, "TIDALFRAG_PROJECT_VERSION not set")
        self.assertEqual(tidalfrag.__version__, VERSION)
        if BINARY:
            out = subprocess.run([BINARY, "--version"], capture_output=True, text=True, check=True).stdout
            self.assertTrue(out.startswith(f"tidalfrag {VERSION} "), out)

    def test_pip_install_into_a_target_folder(self):
        copy = os.path.join(self.tmp, "src")
        shutil.copytree(os.path.join(SOURCE, "python"), copy,
                        ignore=shutil.ignore_patterns("__pycache__", "build", "*.egg-info", "tests"))
        target = os.path.join(self.tmp, "site")
        p = subprocess.run(["/usr/bin/python3", "-m", "pip", "install", "--no-build-isolation", "--no-index",
                            "--no-cache-dir", "--disable-pip-version-check", "--quiet", "--no-deps", "--target", target, copy],
                           cwd=self.tmp, env=clean_env(""), capture_output=True, text=True, timeout=300)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        path, version, schema, typed = self.probe(target, PROBE, SEALED)[:4]
        self.assertTrue(path.startswith(os.path.realpath(target)), path)
        self.assertEqual(version, VERSION)
        self.assertEqual(schema, "tidalfrag.dem")
        self.assertEqual(typed, "True")
        dist = [d for d in os.listdir(target) if d.endswith(".dist-info")]
        self.assertEqual(dist, [f"tidalfrag-{VERSION}.dist-info"])

    @unittest.skipUnless(BUILD, "TIDALFRAG_BUILD_DIR not set")
    def test_cmake_install_puts_the_package_on_the_path(self):
        prefix = os.path.join(self.tmp, "prefix")
        p = subprocess.run(["cmake", "--install", BUILD, "--prefix", prefix], capture_output=True, text=True,
                           timeout=300)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        site = os.path.join(prefix, "lib", "python%d.%d" % sys.version_info[:2], "dist-packages")
        if not os.path.isdir(site):
            site = site.replace("dist-packages", "site-packages")
        path, version, schema, typed = self.probe(site, PROBE, SEALED)[:4]
        self.assertTrue(path.startswith(os.path.realpath(site)), path)
        self.assertEqual(version, VERSION)
        found = self.probe(site, "import tidalfrag; print(tidalfrag.find_binary())")[0]
        self.assertEqual(os.path.realpath(found), os.path.realpath(os.path.join(prefix, "bin", "tidalfrag")))
        # The installed examples/figure3.py, run from a folder of its own with nothing of
        # the checkout in reach: scenes, package and executable found relative to itself.
        elsewhere = os.path.join(self.tmp, "elsewhere")
        os.makedirs(elsewhere)
        example = os.path.join(prefix, "share", "tidalfrag", "examples", "figure3.py")
        p = subprocess.run(["/usr/bin/python3", example], cwd=elsewhere, env=clean_env(""), capture_output=True,
                           text=True, timeout=300)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertTrue(os.path.isfile(os.path.join(elsewhere, "out", "figure3.png")), p.stdout + p.stderr)
        if HAVE_CORE:
            out = self.probe(site, "from tidalfrag import engine; import os; "
                                   "print(os.path.realpath(engine._core.__file__)); print(engine.__version__)")
            self.assertTrue(out[0].startswith(os.path.realpath(site)), out)
            self.assertEqual(out[1], VERSION)


if __name__ == "__main__":
    unittest.main(verbosity=2)
