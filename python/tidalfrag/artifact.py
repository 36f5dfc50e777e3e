"""Reading tidalfrag artifacts (HDF5, docs/artifacts.md) into numpy arrays.

An artifact is read once, whole, into memory (artifacts are small next to the
simulations that write them); the file is closed when ``load`` returns. Strings come
back as ``str`` (never ``bytes``), every dataset keeps its ``units`` and
``description`` attributes, and the per-fragment datasets of dem.h5 can be taken as
one numpy record array.
"""
import os

import h5py
import numpy as np


class ArtifactFormatError(ValueError):
    """The file is not a tidalfrag artifact, or lacks what a reader asked for."""


def _text(value):
    """HDF5 attribute or string-dataset element -> str (h5py gives bytes or numpy str)."""
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.dtype.kind in "SO" and value.shape == ():
        return _text(value[()])
    return value if isinstance(value, str) else value


def _attribute(value):
    if isinstance(value, (bytes, str)):
        return _text(value)
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "SO":
            return [_text(v) for v in value.ravel()]
        return value[()] if value.shape == () else value
    if isinstance(value, np.generic):
        return value.item()
    return value


def _dataset(ds):
    data = ds[()]
    if isinstance(data, bytes):
        return data.decode("utf-8", "replace")
    if isinstance(data, np.ndarray) and data.dtype.kind in "SO":
        return np.array([_text(v) for v in data.ravel()], dtype=object).reshape(data.shape)
    return data


class Artifact:
    """One artifact in memory: datasets by path, their units and descriptions, attributes.

    ``art[name]`` is the dataset at ``name`` (e.g. ``"fragments/mass"``), a numpy array
    (string datasets: arrays of ``str``); ``art.units(name)``, ``art.description(name)``;
    ``art.attrs`` the root attributes, ``art.group_attrs(group)`` any group's.
    """

    def __init__(self, path):
        self.path = os.fspath(path)
        self._data, self._units, self._descriptions, self._group_attrs = {}, {}, {}, {}
        try:
            f = h5py.File(self.path, "r")
        except OSError as e:
            raise ArtifactFormatError(f"{self.path}: not an HDF5 file ({e})") from None
        with f:
            self._group_attrs[""] = {k: _attribute(v) for k, v in f.attrs.items()}

            def visit(name, obj):
                if isinstance(obj, h5py.Dataset):
                    self._data[name] = _dataset(obj)
                    self._units[name] = _text(obj.attrs.get("units", ""))
                    self._descriptions[name] = _text(obj.attrs.get("description", ""))
                elif isinstance(obj, h5py.Group):
                    self._group_attrs[name] = {k: _attribute(v) for k, v in obj.attrs.items()}

            f.visititems(visit)
        self.attrs = self._group_attrs[""]
        if "schema_name" not in self.attrs:
            raise ArtifactFormatError(f"{self.path}: no schema_name attribute; not written by tidalfrag")

    # -- what is in it
    @property
    def schema(self):
        """Schema name, e.g. 'tidalfrag.dem'."""
        return self.attrs["schema_name"]

    @property
    def schema_version(self):
        return int(self.attrs.get("schema_version", 0))

    def names(self, group=None):
        """Dataset paths, sorted; with ``group``, those directly or deeper under it."""
        prefix = "" if not group else group.strip("/") + "/"
        return sorted(n for n in self._data if n.startswith(prefix))

    def groups(self, parent=""):
        """Immediate sub-groups of ``parent`` (e.g. the runs under 'formation')."""
        prefix = parent.strip("/") + "/" if parent else ""
        out = set()
        for g in self._group_attrs:
            if g and g.startswith(prefix):
                rest = g[len(prefix):]
                if rest and "/" not in rest:
                    out.add(rest)
        return sorted(out)

    def __contains__(self, name):
        return name.strip("/") in self._data

    def __getitem__(self, name):
        key = name.strip("/")
        if key not in self._data:
            raise KeyError(f"{self.path}: no dataset '{key}' (schema {self.schema}); have: "
                           + ", ".join(self.names()[:20]) + (" ..." if len(self._data) > 20 else ""))
        return self._data[key]

    def units(self, name):
        self[name]
        return self._units[name.strip("/")]

    def description(self, name):
        self[name]
        return self._descriptions[name.strip("/")]

    def attribute_units(self, name, group=""):
        """The unit of a numeric attribute (its ``<name>_units`` companion), e.g.
        ``art.attribute_units("k_N") == "N/m"``; "" for files written before units
        were recorded."""
        attrs = self.group_attrs(group)
        if name not in attrs:
            raise KeyError(f"{self.path}: no attribute '{name}' on '{group or '/'}'")
        return attrs.get(name + "_units", "")

    def group(self, path):
        """A view of one group (e.g. a thermal run, 'formation/run_000'): ``g[name]`` is
        the dataset ``path/name``, ``g.attrs`` the group's attributes."""
        return Group(self, path)

    def group_attrs(self, group):
        key = group.strip("/")
        if key not in self._group_attrs:
            raise KeyError(f"{self.path}: no group '{key}'")
        return self._group_attrs[key]

    def describe(self):
        """One line per dataset: name, shape, units, description."""
        lines = [f"{self.path}: {self.schema} v{self.schema_version}"]
        for n in self.names():
            d = self._data[n]
            shape = "x".join(str(s) for s in np.shape(d)) or "scalar"
            lines.append(f"  {n} [{shape}] ({self._units[n] or '-'}) {self._descriptions[n]}")
        return "\n".join(lines)

    def __repr__(self):
        return f"<tidalfrag.Artifact {self.schema} {self.path!r}: {len(self._data)} datasets>"

    # -- the fragment table of dem.h5
    def fragment_table(self, group="fragments"):
        """The per-fragment datasets of ``group`` as a numpy record array, one row per
        fragment (dem.h5: sorted by mass, largest first). N x 3 datasets become three
        columns NAME_x, NAME_y, NAME_z; other 2-D datasets NAME_0, NAME_1, ...
        Units: ``self.units(group + '/' + column)`` (without the suffix)."""
        names = [n for n in self.names(group) if n.count("/") == group.count("/") + 1]
        if not names:
            raise ArtifactFormatError(f"{self.path}: no '{group}' group (schema {self.schema})")
        rows = {np.shape(self._data[n])[0] for n in names if np.ndim(self._data[n]) >= 1}
        if len(rows) != 1:
            raise ArtifactFormatError(f"{self.path}: datasets under '{group}' differ in length: {sorted(rows)}")
        columns = []
        for n in names:
            d = np.asarray(self._data[n])
            base = n.split("/")[-1]
            if d.ndim == 1:
                columns.append((base, d))
            elif d.ndim == 2:
                suffixes = "xyz" if d.shape[1] == 3 else [str(i) for i in range(d.shape[1])]
                columns += [(f"{base}_{s}", d[:, i]) for i, s in enumerate(suffixes)]
        return np.rec.fromarrays([c for _, c in columns], names=[n for n, _ in columns])

    def fragment_frame(self, group="fragments"):
        """The fragment table as a pandas DataFrame (needs pandas)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("fragment_frame needs pandas; fragment_table() gives a numpy record array") from None
        return pd.DataFrame.from_records(self.fragment_table(group))


class Group:
    """Datasets of one group of an Artifact, addressed relative to it."""

    def __init__(self, artifact, path):
        self.artifact, self.path = artifact, path.strip("/")
        self.attrs = artifact.group_attrs(self.path)

    def _full(self, name):
        return f"{self.path}/{name.strip('/')}" if self.path else name.strip("/")

    def __getitem__(self, name):
        return self.artifact[self._full(name)]

    def __contains__(self, name):
        return self._full(name) in self.artifact

    def units(self, name):
        return self.artifact.units(self._full(name))

    def names(self):
        return [n[len(self.path) + 1:] for n in self.artifact.names(self.path)]

    def __repr__(self):
        return f"<tidalfrag.Group {self.path!r} of {self.artifact.path!r}>"


def load(path):
    """Reads the artifact at ``path`` (e.g. 'out/fig3a_parent/thermal.h5')."""
    return Artifact(path)
