"""tidalfrag from Python: read artifacts into numpy, run scenes and stages.

    import tidalfrag
    result = tidalfrag.run("configs/fig3b_fragment.yaml")      # the command line, no shell
    art = tidalfrag.load(result.artifacts["thermal"])           # thermal.h5
    art["formation/run_000/surface_temperature"]                # numpy array
    art.units("formation/run_000/surface_temperature")          # 'K'
    frags = tidalfrag.load("out/tiny_flyby/dem.h5").fragment_table()   # numpy record array

Only the Debian python3, python3-h5py and python3-numpy are needed (pandas is used
by ``Artifact.fragment_frame`` when it is installed). ``tidalfrag.engine`` drives the
DEM engine and the thermal column in-process when the compiled bindings are built.
Artifact layouts: docs/artifacts.md; the manual: docs/python.md.
"""
from ._version import __version__
from .artifact import Artifact, ArtifactChecksumError, ArtifactFormatError, Group, load
from .runner import RunResult, TidalfragError, find_binary, run, validate
from .safe_write import replaced, savefig

__all__ = [
    "__version__",
    "Artifact",
    "ArtifactChecksumError",
    "ArtifactFormatError",
    "Group",
    "RunResult",
    "TidalfragError",
    "find_binary",
    "load",
    "replaced",
    "run",
    "savefig",
    "validate",
]
