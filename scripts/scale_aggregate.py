#!/usr/bin/python3
"""A scaled copy of a settled aggregate: lengths x S, masses x S^3 (same packing, same
bulk density). The flyby's dynamics are scale-free at fixed density (docs/model.md), so
a 100 m pile scaled by 2e5 is the paper's 2e7 m super-Earth with the same packing.

    /usr/bin/python3 scripts/scale_aggregate.py SRC/aggregate.h5 DST/aggregate.h5 S

The copy is a plain HDF5 file (h5py writes no tidalfrag checksum block, so the flyby
reads it unverified); its artifact_hash names the factor and the source's hash. The
file appears only once written whole (a fresh temporary in DST's folder, renamed over
DST: never written through a planted link)."""
import os
import sys

import h5py

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import tidalfrag  # noqa: E402  (tidalfrag.replaced: a fresh temporary renamed over the target, never a link)

SCALED = {"particles/position": 1, "particles/radius": 1, "particles/mass": 3}  # power of S


def scale_aggregate(src_path, dst_path, s):
    with h5py.File(src_path, "r") as src, tidalfrag.replaced(dst_path, "wb") as out, h5py.File(out, "w") as dst:
        for k, v in src.attrs.items():
            dst.attrs[k] = v

        def copy(name, obj):
            if isinstance(obj, h5py.Dataset):
                d = dst.create_dataset(name, data=obj[()] * s ** SCALED.get(name, 0))
                for k, v in obj.attrs.items():
                    d.attrs[k] = v

        src.visititems(copy)
        dst.attrs["body_radius"] = src.attrs["body_radius"] * s
        dst.attrs["artifact_hash"] = "scaled-x%g-of-%s" % (s, src.attrs["artifact_hash"])


def main(argv):
    if len(argv) != 4:
        sys.exit(__doc__)
    src, dst, s = argv[1], argv[2], float(argv[3])
    if not s > 0:
        sys.exit("scale_aggregate: the factor must be > 0, got %s" % argv[3])
    os.makedirs(os.path.dirname(os.path.abspath(dst)), exist_ok=True)
    scale_aggregate(src, dst, s)


if __name__ == "__main__":
    main(sys.argv)
