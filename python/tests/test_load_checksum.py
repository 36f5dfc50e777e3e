"""tidalfrag.load verifies the whole-file checksum the C++ reader verifies, before h5py
parses a byte (issue 32 item 8). Run by ctest (python.load_checksum); no executable
needed: the sealed artifacts of fuzz/corpus/artifact/ (written by the C++ writer) are
the inputs.
"""
import os
import random
import shutil
import sys
import tempfile
import unittest
import warnings

import h5py
import numpy as np

SOURCE = os.environ.get("TIDALFRAG_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "python"))
import tidalfrag  # noqa: E402
from tidalfrag.artifact import USER_BLOCK, checksum  # noqa: E402

# Thousands of small files are written and read: memory, where there is a tmpfs.
SCRATCH = "/dev/shm" if os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK) else None


def _read(path):
    with open(path, "rb") as f:
        return f.read()


CORPUS = os.path.join(SOURCE, "fuzz", "corpus", "artifact")
SEALED = sorted(os.path.join(CORPUS, f) for f in os.listdir(CORPUS)
                if _read(os.path.join(CORPUS, f))[:22] == b"tidalfrag-checksum v1 ")
UNSEALED = os.path.join(CORPUS, "dem_unsealed.h5")


def same_content(a, b):
    if a.names() != b.names() or a.attrs.keys() != b.attrs.keys():
        return False
    for n in a.names():
        x, y = np.asarray(a[n]), np.asarray(b[n])
        if x.shape != y.shape or not np.array_equal(x, y, equal_nan=x.dtype.kind == "f"):
            return False
    return True


class ChecksumTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="tidalfrag_ck.", dir=SCRATCH)
        assert len(SEALED) >= 4, SEALED

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def write(self, data, name="case.h5"):
        path = os.path.join(self.tmp, name)
        with open(path, "wb") as f:
            f.write(data)
        return path

    def test_the_python_checksum_is_the_one_the_cpp_writer_stored(self):
        for path in SEALED:
            data = _read(path)
            stored = int(data[22:38], 16)
            self.assertEqual(checksum(data[USER_BLOCK:]), stored, path)
            art = tidalfrag.load(path)
            self.assertTrue(art.schema.startswith("tidalfrag."))
        # the tail (length not a multiple of 32) goes into lane 0, and the length counts
        self.assertNotEqual(checksum(b"\x00" * 33), checksum(b"\x00" * 32))
        self.assertNotEqual(checksum(b""), checksum(b"\x00"))

    def test_every_bit_flip_in_the_covered_bytes_raises(self):
        rng = random.Random(8)
        for path in SEALED:
            good = _read(path)
            reference = tidalfrag.load(path)
            newline = good.index(b"\n")
            # every byte of the checksum line, and 60 random bits of the HDF5 bytes
            positions = list(range(22, newline + 1)) + [rng.randrange(USER_BLOCK, len(good)) for _ in range(60)]
            for pos in positions:
                bad = bytearray(good)
                bad[pos] ^= 1 << rng.randrange(8)
                try:
                    art = tidalfrag.load(self.write(bytes(bad)))
                except tidalfrag.ArtifactFormatError as e:
                    self.assertIn("case.h5", str(e))
                    continue
                # Only a flip that keeps the stored value (a hex digit's case, which the
                # C++ reader reads alike) may load, and then nothing changed.
                self.assertLess(pos, newline, f"{path}: byte {pos} flipped and loaded")
                self.assertEqual(int(bad[22:38], 16), int(good[22:38], 16))
                self.assertTrue(same_content(art, reference))
            # the rest of the user block is padding nobody reads: a flip there changes nothing
            bad = bytearray(good)
            bad[newline + 5] ^= 0x10
            self.assertTrue(same_content(tidalfrag.load(self.write(bytes(bad))), reference))

    def test_damage_is_named(self):
        good = _read(SEALED[0])
        cases = {
            good[:-1]: "is truncated",
            good[:USER_BLOCK + 100]: "is truncated",
            good + b"\x00": "has extra bytes",
            good[:30]: "checksum block is damaged",
            good[:USER_BLOCK] + bytes(len(good) - USER_BLOCK): "fails its checksum",
            b"tidalfrag-checksum v1 zz" + good[24:]: "checksum block is damaged",
            b"": "is not a tidalfrag artifact",
            b"not hdf5 at all": "is not a tidalfrag artifact",
        }
        for data, message in cases.items():
            with self.assertRaises(tidalfrag.ArtifactFormatError) as cm:
                tidalfrag.load(self.write(data))
            self.assertIn(message, str(cm.exception))
        with self.assertRaises(tidalfrag.ArtifactFormatError):
            tidalfrag.load(self.tmp)  # a directory
        with self.assertRaises(tidalfrag.ArtifactFormatError):
            tidalfrag.load(os.path.join(self.tmp, "missing.h5"))

    def test_damaged_global_heap_never_reaches_h5py(self):
        # Every 8th byte of the file flipped, in a child process so that a crash or a
        # hang inside libhdf5 would show as a failure of this test, not of the suite.
        import subprocess
        code = ("import sys; sys.path.insert(0, sys.argv[1]); import tidalfrag\n"
                "good = open(sys.argv[2], 'rb').read(); bad = 0\n"
                "for pos in range(512, len(good), 8):\n"
                "    b = bytearray(good); b[pos] ^= 0xff; open(sys.argv[3], 'wb').write(b)\n"
                "    try: tidalfrag.load(sys.argv[3])\n"
                "    except tidalfrag.ArtifactFormatError: bad += 1\n"
                "print(bad, len(good) - 512)\n")
        seed = min(SEALED, key=os.path.getsize)
        p = subprocess.run([sys.executable, "-c", code, os.path.join(SOURCE, "python"), seed,
                            os.path.join(self.tmp, "flip.h5")], capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        bad, total = map(int, p.stdout.split())
        self.assertEqual(bad, (total + 7) // 8)

    def test_a_plain_hdf5_file_loads_unverified_with_a_warning(self):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            art = tidalfrag.load(UNSEALED)
        self.assertTrue(any("no tidalfrag checksum block" in str(w.message) for w in caught))
        self.assertEqual(art.schema, "tidalfrag.dem")
        # h5py writes one without a user block: also read (once warned per file)
        path = os.path.join(self.tmp, "plain.h5")
        with h5py.File(path, "w") as f:
            f.attrs["schema_name"] = "tidalfrag.custom"
            f["x"] = np.arange(3.0)
        np.testing.assert_array_equal(tidalfrag.load(path)["x"], [0, 1, 2])

    def test_load_parses_the_verified_bytes_not_the_file_again(self):
        # h5py is handed the bytes that were verified: replacing the file after the
        # check cannot smuggle other bytes in (the reader never reopens it).
        from tidalfrag import artifact
        path = self.write(_read(SEALED[0]), "swap.h5")
        original = artifact.verified_bytes

        def verify_then_swap(p):
            data = original(p)
            with open(p, "wb") as f:
                f.write(b"garbage")
            return data

        artifact.verified_bytes = verify_then_swap
        try:
            art = tidalfrag.load(path)
        finally:
            artifact.verified_bytes = original
        self.assertTrue(same_content(art, tidalfrag.load(SEALED[0])))


if __name__ == "__main__":
    unittest.main(verbosity=2)
