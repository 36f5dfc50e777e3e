"""Reading tidalfrag artifacts (HDF5, docs/artifacts.md) into numpy arrays.

An artifact is read once, whole, into memory (artifacts are small next to the
simulations that write them); the file is closed when ``load`` returns. Strings come
back as ``str`` (never ``bytes``), every dataset keeps its ``units`` and
``description`` attributes, and the per-fragment datasets of dem.h5 can be taken as
one numpy record array.

Before h5py sees a byte, the file's checksum block is verified as the C++ reader
verifies it (``core/artifact.cpp``, docs/artifacts.md "Faults"), and h5py then parses
the verified bytes from memory, never the file again: a damaged or truncated artifact
raises ``ArtifactChecksumError`` instead of loading changed numbers or crashing
inside libhdf5.
"""
from __future__ import annotations

import io
import os
import re
import struct
import warnings
from typing import Any, Dict, Iterable, List, Optional, Tuple, Union

try:
    import h5py
except ImportError:  # pragma: no cover
    raise ImportError("tidalfrag needs h5py to read artifacts (Debian: apt-get install python3-h5py)") from None
import numpy as np

PathLike = Union[str, "os.PathLike[str]"]


class ArtifactFormatError(ValueError):
    """The file is not a tidalfrag artifact, or lacks what a reader asked for."""


class ArtifactChecksumError(ArtifactFormatError):
    """The file's bytes do not match its checksum block: damaged or truncated."""


# -- the whole-file checksum (core/artifact.cpp, "Whole-file checksum") ---------------
# The first USER_BLOCK bytes are an HDF5 user block holding
#   "tidalfrag-checksum v1 <16 hex digits> <byte count>\n"
# for the bytes after it: four multiply-xorshift lanes over little-endian 8-byte words
# of each 32-byte block, the tail bytes into lane 0, the lanes folded with the length.
USER_BLOCK = 512
_MARKER = b"tidalfrag-checksum v1 "
_HEADER = re.compile(rb"([0-9a-fA-F]{16}) ([0-9]{1,20})\n")
_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
_MASK = 0xFFFFFFFFFFFFFFFF
_MUL = 0x9E3779B97F4A7C15
_LANES = (0x243F6A8885A308D3, 0x13198A2E03707344, 0xA4093822299F31D0, 0x082EFA98EC4E6C89)
_warned_unverified = set()


def checksum(data: bytes) -> int:
    """The 64-bit checksum the C++ writer stores, of ``data`` (the bytes after the
    user block)."""
    l0, l1, l2, l3 = _LANES
    view = memoryview(data)
    full = len(data) // 32 * 32
    chunk = 1 << 20  # a multiple of 32
    for start in range(0, full, chunk):
        stop = min(start + chunk, full)
        words = iter(struct.unpack_from("<%dQ" % ((stop - start) // 8), view, start))
        for w0, w1, w2, w3 in zip(words, words, words, words):
            l0 = ((l0 ^ w0) * _MUL) & _MASK
            l0 ^= l0 >> 29
            l1 = ((l1 ^ w1) * _MUL) & _MASK
            l1 ^= l1 >> 29
            l2 = ((l2 ^ w2) * _MUL) & _MASK
            l2 ^= l2 >> 29
            l3 = ((l3 ^ w3) * _MUL) & _MASK
            l3 ^= l3 >> 29
    for b in bytes(view[full:]):
        l0 = ((l0 ^ b) * _MUL) & _MASK
        l0 ^= l0 >> 29
    s = len(data)
    for lane in (l0, l1, l2, l3):
        s = ((s ^ lane) * _MUL) & _MASK
        s ^= s >> 32
    return s


def verified_bytes(path: PathLike) -> bytes:
    """The bytes of the artifact at ``path``, after the checks the C++ reader makes
    before libhdf5 reads it. Raises ``ArtifactChecksumError`` for a damaged checksum
    block, a truncated file, extra bytes or a checksum mismatch, and
    ``ArtifactFormatError`` for a file that is neither a tidalfrag artifact nor HDF5.
    A plain HDF5 file without the block (written by h5py, say) comes back with a
    warning: it is parsed unverified, as the C++ reader does."""
    path = os.fspath(path)
    try:
        with open(path, "rb") as f:
            data = f.read()
    except IsADirectoryError:
        raise ArtifactFormatError(f"{path}: is a directory, not an artifact") from None
    except OSError as e:
        raise ArtifactFormatError(f"{path}: cannot open: {e.strerror or e}") from None
    if not data.startswith(_MARKER):
        if not data.startswith(_HDF5_SIGNATURE):
            raise ArtifactFormatError(f"{path} is not a tidalfrag artifact (it does not start with a tidalfrag "
                                      "checksum block or an HDF5 signature)")
        key = os.path.abspath(path)
        if key not in _warned_unverified:
            _warned_unverified.add(key)
            warnings.warn(f"{path} has no tidalfrag checksum block (written by another program or an older "
                          "tidalfrag): reading it unverified", stacklevel=3)
        return data
    m = _HEADER.match(data, len(_MARKER), min(len(data), 64))
    if not m:
        raise ArtifactChecksumError(f"{path}: its checksum block is damaged (the file is corrupted; rerun the "
                                    "stage that writes it)")
    stored, length = int(m.group(1), 16), int(m.group(2))
    actual = max(0, len(data) - USER_BLOCK)
    if actual != length:
        raise ArtifactChecksumError(f"{path} {'is truncated' if actual < length else 'has extra bytes'}: "
                                    f"{len(data)} bytes, the checksum block says {length + USER_BLOCK} "
                                    "(rerun the stage that writes it)")
    computed = checksum(memoryview(data)[USER_BLOCK:])
    if computed != stored:
        raise ArtifactChecksumError(f"{path} fails its checksum (stored {stored:016x}, computed {computed:016x}): "
                                    "the file is corrupted; rerun the stage that writes it")
    return data

def _text(value: Any) -> Any:
    """HDF5 attribute or string-dataset element -> str (h5py gives bytes or numpy str)."""
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.dtype.kind in "SO" and value.shape == ():
        return _text(value[()])
    return value if isinstance(value, str) else value


def _attribute(value: Any) -> Any:
    if isinstance(value, (bytes, str)):
        return _text(value)
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "SO":
            return [_text(v) for v in value.ravel()]
        return value[()] if value.shape == () else value
    if isinstance(value, np.generic):
        return value.item()
    return value


def _dataset(ds: h5py.Dataset) -> Any:
    data = ds[()]
    if isinstance(data, bytes):
        return data.decode("utf-8", "replace")
    if isinstance(data, np.ndarray) and data.dtype.kind in "SO":
        return np.array([_text(v) for v in data.ravel()], dtype=object).reshape(data.shape)
    return data


def record_table(columns: Iterable[Tuple[str, Any]]) -> np.recarray:
    """Named arrays of one length as a numpy record array: 1-D arrays as they are, N x 3
    as NAME_x, NAME_y, NAME_z, other N x k as NAME_0 .. NAME_k-1."""
    names, arrays = [], []
    for base, data in columns:
        d = np.asarray(data)
        if d.ndim == 1:
            names.append(base)
            arrays.append(d)
        elif d.ndim == 2:
            suffixes = "xyz" if d.shape[1] == 3 else [str(i) for i in range(d.shape[1])]
            names += [f"{base}_{s}" for s in suffixes]
            arrays += [d[:, i] for i in range(d.shape[1])]
    return np.rec.fromarrays(arrays, names=names)


def fragment_rows(table: np.recarray, min_spheres: int, all_rows: bool = False) -> np.recarray:
    """The rows the command line counts as fragments (``count >= min_spheres``,
    core/fragment_rule.hpp), or every row with ``all_rows``."""
    if all_rows or "count" not in table.dtype.names:
        return table
    return table[table["count"] >= min_spheres]


class Artifact:
    """One artifact in memory: datasets by path, their units and descriptions, attributes.

    ``art[name]`` is the dataset at ``name`` (e.g. ``"fragments/mass"``), a numpy array
    (string datasets: arrays of ``str``); ``art.units(name)``, ``art.description(name)``;
    ``art.attrs`` the root attributes, ``art.group_attrs(group)`` any group's.
    """

    def __init__(self, path: PathLike):
        self.path = os.fspath(path)
        self._data: Dict[str, Any] = {}
        self._units: Dict[str, str] = {}
        self._descriptions: Dict[str, str] = {}
        self._group_attrs: Dict[str, Dict[str, Any]] = {}
        data = verified_bytes(self.path)  # before h5py parses a byte
        try:
            f = h5py.File(io.BytesIO(data), "r")  # the verified bytes, not the file again
        except OSError as e:
            raise ArtifactFormatError(f"{self.path}: not an HDF5 file ({e})") from None
        with f:
            def visit(name: str, obj: Any) -> None:
                if isinstance(obj, h5py.Dataset):
                    self._data[name] = _dataset(obj)
                    self._units[name] = _text(obj.attrs.get("units", ""))
                    self._descriptions[name] = _text(obj.attrs.get("description", ""))
                elif isinstance(obj, h5py.Group):
                    self._group_attrs[name] = {k: _attribute(v) for k, v in obj.attrs.items()}

            try:
                self._group_attrs[""] = {k: _attribute(v) for k, v in f.attrs.items()}
                f.visititems(visit)
            except (OSError, RuntimeError, KeyError, ValueError, TypeError) as e:
                # Only a file without the checksum block gets here damaged.
                raise ArtifactFormatError(f"{self.path}: cannot read it: {e}") from None
        self.attrs = self._group_attrs[""]
        if "schema_name" not in self.attrs:
            raise ArtifactFormatError(f"{self.path}: no schema_name attribute; not written by tidalfrag")

    # -- what is in it
    @property
    def schema(self) -> str:
        """Schema name, e.g. 'tidalfrag.dem'."""
        return self.attrs["schema_name"]

    @property
    def schema_version(self) -> int:
        return int(self.attrs.get("schema_version", 0))

    def names(self, group: Optional[str] = None) -> List[str]:
        """Dataset paths, sorted; with ``group``, those directly or deeper under it."""
        prefix = "" if not group else group.strip("/") + "/"
        return sorted(n for n in self._data if n.startswith(prefix))

    def groups(self, parent: str = "") -> List[str]:
        """Immediate sub-groups of ``parent`` (e.g. the runs under 'formation')."""
        prefix = parent.strip("/") + "/" if parent else ""
        out = set()
        for g in self._group_attrs:
            if g and g.startswith(prefix):
                rest = g[len(prefix):]
                if rest and "/" not in rest:
                    out.add(rest)
        return sorted(out)

    def __contains__(self, name: str) -> bool:
        return name.strip("/") in self._data

    def __getitem__(self, name: str) -> Any:
        key = name.strip("/")
        if key not in self._data:
            raise KeyError(f"{self.path}: no dataset '{key}' (schema {self.schema}); have: "
                           + ", ".join(self.names()[:20]) + (" ..." if len(self._data) > 20 else ""))
        return self._data[key]

    def units(self, name: str) -> str:
        self[name]
        return self._units[name.strip("/")]

    def description(self, name: str) -> str:
        self[name]
        return self._descriptions[name.strip("/")]

    def attribute_units(self, name: str, group: str = "") -> str:
        """The unit of a numeric attribute (its ``<name>_units`` companion), e.g.
        ``art.attribute_units("k_N") == "N/m"``; "" for files written before units
        were recorded."""
        attrs = self.group_attrs(group)
        if name not in attrs:
            raise KeyError(f"{self.path}: no attribute '{name}' on '{group or '/'}'")
        return attrs.get(name + "_units", "")

    def group(self, path: str) -> "Group":
        """A view of one group (e.g. a thermal run, 'formation/run_000'): ``g[name]`` is
        the dataset ``path/name``, ``g.attrs`` the group's attributes."""
        return Group(self, path)

    def group_attrs(self, group: str) -> Dict[str, Any]:
        key = group.strip("/")
        if key not in self._group_attrs:
            raise KeyError(f"{self.path}: no group '{key}'")
        return self._group_attrs[key]

    def describe(self) -> str:
        """One line per dataset: name, shape, units, description."""
        lines = [f"{self.path}: {self.schema} v{self.schema_version}"]
        for n in self.names():
            d = self._data[n]
            shape = "x".join(str(s) for s in np.shape(d)) or "scalar"
            lines.append(f"  {n} [{shape}] ({self._units[n] or '-'}) {self._descriptions[n]}")
        return "\n".join(lines)

    def __repr__(self) -> str:
        return f"<tidalfrag.Artifact {self.schema} {self.path!r}: {len(self._data)} datasets>"

    # -- the fragment table of dem.h5
    def fragment_min_spheres(self) -> int:
        """The flyby's rule for what counts as a fragment (root attribute
        ``fragment_min_spheres``, core/fragment_rule.hpp): rows with fewer spheres are
        loose debris. 2 (a single sphere is not a fragment) for files without it."""
        value = self.attrs.get("fragment_min_spheres", 2)
        return int(value)

    def fragment_table(self, group: str = "fragments", all_rows: bool = False) -> np.recarray:
        """The per-fragment datasets of ``group`` as a numpy record array, one row per
        fragment (dem.h5: sorted by mass, largest first). N x 3 datasets become three
        columns NAME_x, NAME_y, NAME_z; other 2-D datasets NAME_0, NAME_1, ...
        Units: ``self.units(group + '/' + column)`` (without the suffix).

        By default the rows are the fragments the command line counts (``tidalfrag
        info``, the run summary, the later stages): ``count >= fragment_min_spheres()``,
        so single spheres are left out. ``all_rows=True`` keeps every touching group the
        file holds, single spheres included."""
        names = [n for n in self.names(group) if n.count("/") == group.count("/") + 1]
        if not names:
            raise ArtifactFormatError(f"{self.path}: no '{group}' group (schema {self.schema})")
        rows = {np.shape(self._data[n])[0] for n in names if np.ndim(self._data[n]) >= 1}
        if len(rows) != 1:
            raise ArtifactFormatError(f"{self.path}: datasets under '{group}' differ in length: {sorted(rows)}")
        table = record_table((n.split("/")[-1], self._data[n]) for n in names)
        return fragment_rows(table, self.fragment_min_spheres(), all_rows)

    def fragment_frame(self, group: str = "fragments", all_rows: bool = False) -> Any:
        """The fragment table as a pandas DataFrame (pandas is optional: without it,
        an ImportError that says so and points at ``fragment_table``)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("Artifact.fragment_frame needs pandas, which is not installed (Debian: apt-get "
                              "install python3-pandas); fragment_table() gives the same table as a numpy "
                              "record array without it") from None
        return pd.DataFrame.from_records(self.fragment_table(group, all_rows=all_rows))


class Group:
    """Datasets of one group of an Artifact, addressed relative to it."""

    def __init__(self, artifact: Artifact, path: str):
        self.artifact, self.path = artifact, path.strip("/")
        self.attrs = artifact.group_attrs(self.path)

    def _full(self, name: str) -> str:
        return f"{self.path}/{name.strip('/')}" if self.path else name.strip("/")

    def __getitem__(self, name: str) -> Any:
        return self.artifact[self._full(name)]

    def __contains__(self, name: str) -> bool:
        return self._full(name) in self.artifact

    def units(self, name: str) -> str:
        return self.artifact.units(self._full(name))

    def names(self) -> List[str]:
        return [n[len(self.path) + 1:] for n in self.artifact.names(self.path)]

    def __repr__(self) -> str:
        return f"<tidalfrag.Group {self.path!r} of {self.artifact.path!r}>"


def load(path: PathLike) -> Artifact:
    """Reads the artifact at ``path`` (e.g. 'out/fig3a_parent/thermal.h5'), its checksum
    verified first (``ArtifactChecksumError`` when the file is damaged)."""
    return Artifact(path)
