"""The DEM engine and the thermal column in-process (the compiled module tidalfrag._core).

In the spirit of REBOUND's ``sim.integrate(t)``::

    from tidalfrag import engine
    pile = engine.load_pile("out/tiny_flyby/aggregate.h5")        # dict of numpy arrays
    sim = engine.Flyby.from_scene("configs/tiny_flyby.yaml", pile=pile)
    sim.integrate(0.0)                                            # to periastron
    sim.particles()["position"]                                   # N x 3, m, flyby frame
    sim.fragment_table()                                          # numpy record array

    sim = engine.Flyby(pile, star={"mass": "0.5 M_sun", "radius": "0.5 R_sun"},
                       orbit={"periastron_distance": "3.5e8 m", "eccentricity": 0.999999},
                       flyby={"start_time": "-1 h", "end_time": "3 h", ...})   # keyword arguments

    col = engine.thermal_column("configs/fig3b_fragment.yaml", periastron_distance=1.5e9,
                                eccentricity=0.9, start_time=-86400, end_time=30 * 86400)

A Flyby reads its scene with the flyby stage's own readers (every key and unit as in a
scene file, errors as ``ValueError`` naming the key) and steps with the stage's loop
condition and sintering event, so the same scene and pile after the same steps give
the command line's particles bit for bit. What only the stage does: checkpoints,
snapshots, exposure times, ``end_time: converged`` (``integrate`` goes to the time it
is given). Nothing is written to disk.

The module is built by CMake (target ``tidalfrag_python``, on when pybind11 is found);
``cmake --install`` puts it beside this file. In a checkout it is found in
``build/bindings/`` (or ``$TIDALFRAG_CORE``, the folder holding ``tidalfrag/_core*.so``).
"""
from __future__ import annotations

import glob
import importlib.machinery
import importlib.util
import json
import os
import sys
from typing import Any, Dict, Mapping, Optional, Sequence, Union

import numpy as np

from .artifact import fragment_rows, record_table

PathLike = Union[str, "os.PathLike[str]"]
Sets = Union[Mapping[str, object], Sequence[str], None]


def _find_core():
    try:
        from . import _core  # installed beside the package
        return _core
    except ImportError:
        pass
    here = os.path.dirname(os.path.abspath(__file__))
    folders = [os.environ.get("TIDALFRAG_CORE"), os.path.join(here, "..", "..", "build", "bindings")]
    for folder in folders:
        if not folder:
            continue
        for suffix in importlib.machinery.EXTENSION_SUFFIXES:
            for path in sorted(glob.glob(os.path.join(folder, "tidalfrag", "_core" + suffix))):
                spec = importlib.util.spec_from_file_location("tidalfrag._core", path)
                module = importlib.util.module_from_spec(spec)
                spec.loader.exec_module(module)
                sys.modules["tidalfrag._core"] = module
                return module
    raise ImportError("tidalfrag.engine needs the compiled module tidalfrag._core: build it with CMake "
                      "(target tidalfrag_python; needs pybind11-dev and python3-dev, scripts/setup.sh) or set "
                      "TIDALFRAG_CORE to the folder that holds tidalfrag/_core*.so")


_core = _find_core()
__version__: str = _core.__version__


def _set_list(sets: Sets) -> list:
    if isinstance(sets, Mapping):
        return [f"{k}={v}" for k, v in sets.items()]
    return list(sets or [])


def _scene_text(scene: Mapping[str, Any]) -> str:
    # JSON is YAML: the scene's readers see the same keys and unit strings as in a file.
    return json.dumps(scene)


def load_pile(path: PathLike) -> Dict[str, Any]:
    """aggregate.h5 (or any file with the aggregate's particle datasets) as a dict:
    position, velocity, spin (N x 3), radius, mass (N), body_radius, bulk_density. The
    file's checksum is verified by the C++ reader first."""
    return _core.read_aggregate(os.fspath(path))


def scene_artifact(scene: PathLike, artifact: str = "aggregate", sets: Sets = None, out: Optional[PathLike] = None,
                   unset: Sequence[str] = ()) -> str:
    """Where ``tidalfrag run SCENE`` keeps ``artifact`` (``inputs:`` and the folders of
    --set settings included)."""
    return _core.plan_artifact_path(os.fspath(scene), os.fspath(out) if out else "", _set_list(sets), list(unset),
                                    artifact)


class Flyby:
    """A flyby of a rubble pile past the star, stepped in-process.

    ``Flyby(pile, star=..., orbit=..., flyby=..., threads=1)``: the scene from keyword
    arguments (the sections of a scene file as dicts, values with units as strings);
    ``Flyby.from_scene(path, pile=None, sets=None)``: from a scene file, the pile
    defaulting to the aggregate.h5 that ``tidalfrag run`` would use."""

    def __init__(self, pile: Mapping[str, Any], star: Mapping[str, Any], orbit: Mapping[str, Any],
                 flyby: Mapping[str, Any], threads: int = 1, sets: Sets = None, _scene: Optional[str] = None,
                 _unset: Sequence[str] = ()):
        if _scene is None:
            text = _scene_text({"name": "python", "stages": ["flyby"], "star": dict(star), "orbit": dict(orbit),
                                "flyby": dict(flyby)})
            self._sim = _core.Flyby(text, True, list(_unset), _set_list(sets), dict(pile), int(threads))
        else:
            self._sim = _core.Flyby(_scene, False, list(_unset), _set_list(sets), dict(pile), int(threads))

    @classmethod
    def from_scene(cls, scene: PathLike, pile: Optional[Mapping[str, Any]] = None, sets: Sets = None,
                   threads: int = 1, unset: Sequence[str] = ()) -> "Flyby":
        scene = os.fspath(scene)
        if pile is None:
            pile = load_pile(scene_artifact(scene, "aggregate", sets, unset=unset))
        return cls(pile, {}, {}, {}, threads=threads, sets=sets, _scene=scene, _unset=unset)

    # -- stepping
    def integrate(self, time: float) -> int:
        """Steps until ``time`` (s since periastron; at most half a step short): the
        stage's loop condition. Returns the steps taken."""
        return self._sim.advance_to(float(time))

    def step(self, n: int = 1) -> None:
        self._sim.step(int(n))

    def run_to_end(self) -> int:
        """``integrate(end_time)``: where the stage stops with a fixed flyby.end_time."""
        return self.integrate(self.end_time)

    # -- the state
    @property
    def time(self) -> float:
        return self._sim.time

    @property
    def time_step(self) -> float:
        return self._sim.time_step

    @property
    def steps(self) -> int:
        return self._sim.steps

    @property
    def start_time(self) -> float:
        return self._sim.start_time

    @property
    def end_time(self) -> float:
        return self._sim.end_time

    @property
    def fragment_min_spheres(self) -> int:
        return self._sim.fragment_min_spheres

    @property
    def body_mass(self) -> float:
        return self._sim.body_mass

    def particles(self) -> Dict[str, np.ndarray]:
        """position, velocity, spin (N x 3) and radius, mass (N), in the flyby frame
        (offsets from the reference centre of mass, SI), in the pile's order."""
        return self._sim.particles()

    def reference_position(self) -> np.ndarray:
        """The reference orbit's position (m, from the star) at the current time."""
        return self._sim.reference_position()

    def diagnostics(self) -> Dict[str, float]:
        """Energies (J), contact count, largest overlap."""
        return self._sim.diagnostics()

    def fragments(self) -> Dict[str, np.ndarray]:
        """The fragment analysis at the current time, every touching group, sorted by
        mass: per-fragment arrays and ``particle_fragment`` (each particle's row)."""
        return self._sim.fragments()

    def fragment_table(self, all_rows: bool = False) -> np.recarray:
        """The fragments as a numpy record array, columns as in dem.h5's fragment table
        (N x 3 as NAME_x, NAME_y, NAME_z): by default the rows with at least
        ``fragment_min_spheres`` spheres, what the command line counts; ``all_rows=True``
        keeps single spheres."""
        d = self.fragments()
        d.pop("particle_fragment")
        return fragment_rows(record_table(d.items()), self.fragment_min_spheres, all_rows)

    def __repr__(self) -> str:
        return (f"<tidalfrag.engine.Flyby t={self.time:.6g} s, {self.steps} steps of {self.time_step:.4g} s, "
                f"{len(self.particles()['mass'])} particles>")


def thermal_column(scene: Union[PathLike, Mapping[str, Any]], periastron_distance: float, eccentricity: float,
                   start_time: float, end_time: float, star_mass: Optional[float] = None,
                   flux_1AU: Optional[float] = None, initial_temperature: float = 10.0,
                   sets: Sets = None) -> Dict[str, Any]:
    """The thermal column of a scene's ``thermal`` section (material, grid, effects,
    species, output depths and sampling) on a given orbit, SI: periastron distance (m),
    eccentricity, start and end (s since periastron), the scene's star unless
    ``star_mass`` (kg) or ``flux_1AU`` (W/m^2) are given. ``scene``: a file, or a dict
    of sections (``star`` and ``thermal``). Returns time, surface_temperature, depths,
    temperature (time x depth), front_depth (time x species), species_names,
    species_temperature, deepest_front_depth, peak_surface_temperature, peak_surface_time."""
    if isinstance(scene, Mapping):
        text = _scene_text({"name": "python", "stages": ["thermal"], **scene})
        args = (text, True)
    else:
        args = (os.fspath(scene), False)
    return _core.thermal_column(*args, [], _set_list(sets), float(periastron_distance), float(eccentricity),
                                float(start_time), float(end_time), star_mass, flux_1AU, float(initial_temperature))
