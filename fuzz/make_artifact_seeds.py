#!/usr/bin/env /usr/bin/python3
"""Writes the seed corpus of fuzz_artifact (fuzz/corpus/artifact/): small files (< 64 KiB)
shaped like tidalfrag artifacts, with the 512-byte checksum block core/artifact.cpp writes
(the same checksum, computed here), in two HDF5 layouts:
  *_v110.h5   HDF5 1.10 format, chunked numeric datasets with Fletcher-32;
  *_v0.h5     the earliest format, as ArtifactWriter writes it.
  *_unsealed.h5  no checksum block (h5py's default file), which the reader refuses.
Run from the repository root: /usr/bin/python3 fuzz/make_artifact_seeds.py
"""
import os

import h5py
import numpy as np

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "artifact")

def root_attrs(f, schema):
    for key, value in [("software_name", "tidalfrag"), ("software_version", "0.1.0"), ("git_commit", "seed"),
                       ("created", "2026-01-01T00:00:00Z"), ("schema_name", schema), ("resolved_scene", "name: seed\n"),
                       ("config_hash", "c0"), ("input_hashes", ""), ("artifact_hash", "a0")]:
        f.attrs[key] = value
    f.attrs["schema_version"] = np.int64(1)

def numeric(f, name, data, units, checksummed):
    data = np.asarray(data)
    kw = dict(chunks=data.shape, fletcher32=True) if checksummed and data.size else {}
    d = f.create_dataset(name, data=data, **kw)
    d.attrs["units"] = units

def strings(f, name, values):
    d = f.create_dataset(name, data=np.array(values, dtype=h5py.string_dtype()))
    d.attrs["units"] = "1"

def drift(f, c):
    root_attrs(f, "tidalfrag.drift")
    numeric(f, "time", np.linspace(0, 1.5e17, 64), "s", c)
    numeric(f, "bodies/speed", np.full((2, 64), 3e3), "m/s", c)
    numeric(f, "bodies/fragment_index", np.array([-1, 0], dtype=np.int64), "1", c)
    f.create_dataset("age", data=1.5e17).attrs["units"] = "s"
    strings(f, "phases/name", ["warm", "cold_neutral"])

def dem(f, c):
    root_attrs(f, "tidalfrag.dem")
    n = 8
    numeric(f, "particles/position", np.arange(3 * n, dtype=float).reshape(n, 3), "m", c)
    numeric(f, "particles/fragment", np.zeros(n, dtype=np.int64), "1", c)
    for key in ["mass", "a", "b", "c", "bulk_density", "v_infinity", "effective_spin_period",
                "periastron_distance", "eccentricity", "exposure_time"]:
        numeric(f, "fragments/" + key, np.array([2.0, 1.0]), "1", c)
    numeric(f, "fragments/escaping", np.array([1, 0], dtype=np.int64), "1", c)
    f.attrs["star_mass"] = 1e30

def thermal(f, c):
    root_attrs(f, "tidalfrag.thermal")
    g = f.create_group("formation/run_000")
    g.attrs["fragment_index"] = np.int64(-1)
    strings(f, "formation/run_000/species_names", ["H2O", "CO2"])
    numeric(f, "formation/run_000/deepest_front_depth", np.array([0.1, 0.5]), "m", c)
    numeric(f, "formation/run_000/temperature", np.full((4, 5), 100.0), "K", c)
    f.create_dataset("formation/run_000/peak_surface_temperature", data=300.0).attrs["units"] = "K"

def outgassing(f, c):
    root_attrs(f, "tidalfrag.outgassing")
    strings(f, "bodies/verdict", ["rate sufficient", "inventory short"])
    numeric(f, "span/maximum_rate", np.ones((1, 3)), "kg/s", c)

MASK = (1 << 64) - 1
MUL = 0x9E3779B97F4A7C15

def mix(h, w):
    h = ((h ^ w) * MUL) & MASK
    return h ^ (h >> 29)

def checksum(data):
    """core/artifact.cpp file_checksum: four lanes over 8-byte little-endian words."""
    lane = [0x243F6A8885A308D3, 0x13198A2E03707344, 0xA4093822299F31D0, 0x082EFA98EC4E6C89]
    full = len(data) // 32 * 32
    words = np.frombuffer(data[:full], dtype="<u8").tolist()
    for i in range(0, len(words), 4):
        for k in range(4):
            lane[k] = mix(lane[k], words[i + k])
    for b in data[full:]:
        lane[0] = mix(lane[0], b)
    s = len(data)
    for l in lane:
        s = ((s ^ l) * MUL) & MASK
        s ^= s >> 32
    return s

def seal(path):
    raw = open(path, "rb").read()
    body = raw[512:]
    header = b"tidalfrag-checksum v1 %016x %d\n" % (checksum(body), len(body))
    open(path, "wb").write(header + raw[len(header):])

os.makedirs(OUT, exist_ok=True)
for name, fill in [("drift", drift), ("dem", dem), ("thermal", thermal), ("outgassing", outgassing)]:
    for suffix, libver, checksummed in [("v110", ("v110", "v110"), True), ("v0", ("earliest", "v110"), False)]:
        path = os.path.join(OUT, f"{name}_{suffix}.h5")
        with h5py.File(path, "w", libver=libver, userblock_size=512) as f:
            fill(f, checksummed)
        seal(path)
        assert os.path.getsize(path) < 65536, path
        print(path, os.path.getsize(path))
    with h5py.File(os.path.join(OUT, f"{name}_unsealed.h5"), "w") as f:
        fill(f, False)

def outside_data_seeds():
    """Aggregates whose particles/mass lives in another file (refused at open, naming the
    dataset): an external link, a virtual dataset, external raw storage. The other files
    are absent from the corpus, as they would be on another machine."""
    def base(f):
        root_attrs(f, "tidalfrag.aggregate")
        n = 4
        numeric(f, "particles/position", np.arange(3 * n, dtype=float).reshape(n, 3), "m", False)
        numeric(f, "particles/velocity", np.zeros((n, 3)), "m/s", False)
        numeric(f, "particles/spin", np.zeros((n, 3)), "rad/s", False)
        numeric(f, "particles/radius", np.ones(n), "m", False)
    cases = {
        "aggregate_external_link.h5": lambda f: f.__setitem__("particles/mass", h5py.ExternalLink("masses.h5", "mass")),
        "aggregate_virtual_mass.h5": lambda f: f["particles"].create_virtual_dataset(
            "mass", _layout_from("masses.h5")),
        "aggregate_external_raw.h5": lambda f: f.create_dataset(
            "particles/mass", shape=(4,), dtype="f8", external=[("masses.bin", 0, 32)]),
    }
    for name, add_mass in cases.items():
        with h5py.File(os.path.join(OUT, name), "w") as f:
            base(f)
            add_mass(f)

def _layout_from(other):
    layout = h5py.VirtualLayout(shape=(4,), dtype="f8")
    layout[:] = h5py.VirtualSource(other, "mass", shape=(4,))
    return layout

outside_data_seeds()
