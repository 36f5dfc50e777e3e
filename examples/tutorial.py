#!/usr/bin/python3
# %% [markdown]
# # tidalfrag from Python: a tutorial
#
# A notebook in plain Python: each `# %%` starts a cell (Jupyter, VS Code and Spyder
# run them one by one); `/usr/bin/python3 examples/tutorial.py` runs it whole, from any
# folder, and writes its figures into `out/tutorial/` of the checkout (or
# `$TIDALFRAG_TUTORIAL_OUT`). Three parts:
#
# 1. Figure 3 of Zhang & Lin (2020) from Python: the three thermal scenes run through
#    the command line, read back as numpy arrays, every sublimation front drawn.
# 2. A small flyby stepped in-process (the compiled bindings, `tidalfrag.engine`):
#    the tiny flyby's 250-sphere pile past the star, drawn at four times.
# 3. Its fragment table, filtered and plotted.
#
# Needs the built checkout (`bash scripts/setup.sh`); part 2 and 3 need the bindings
# (built when pybind11 is installed). `TIDALFRAG_TUTORIAL_QUICK=1` shortens every run
# (the test python.tutorial runs it so).

# %%
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "python"))  # not needed after pip install ./python

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import tidalfrag  # noqa: E402

QUICK = os.environ.get("TIDALFRAG_TUTORIAL_QUICK") == "1"
OUT = os.environ.get("TIDALFRAG_TUTORIAL_OUT", os.path.join(ROOT, "out", "tutorial"))
os.makedirs(OUT, exist_ok=True)
plt.rcParams.update({"font.size": 9, "axes.titlesize": 9, "legend.fontsize": 8})
print("tidalfrag", tidalfrag.__version__, "->", OUT)

# %% [markdown]
# ## 1. Figure 3 from Python
#
# `tidalfrag.run` runs a scene through the command line (no shell; the progress line
# streams as it comes) and returns the artifacts' paths from the run's JSON record.
# A second run finds them in the cache. `tidalfrag.load` verifies the file's checksum
# and reads it whole: datasets as numpy arrays, units and descriptions beside them.

# %%
scenes = ["fig3a_parent", "fig3b_fragment", "fig3c_oumuamua"]
quick_sets = {"fig3a_parent": {"thermal.formation.end_time": "100 d", "thermal.output.samples": 300},
              "fig3b_fragment": {"thermal.formation.end_time": "100 d", "thermal.output.samples": 300},
              "fig3c_oumuamua": {"thermal.passage.start_time": "-300 d", "thermal.output.samples": 300}}
runs = {}
for scene in scenes:
    result = tidalfrag.run(os.path.join(ROOT, "configs", scene + ".yaml"), out=os.path.join(OUT, scene),
                           sets=quick_sets[scene] if QUICK else None, quiet=True, stream=False)
    art = tidalfrag.load(result.artifacts["thermal"])
    phase = "passage" if art.groups("passage") else "formation"
    runs[scene] = art.group(f"{phase}/{art.groups(phase)[0]}")
    print(scene, result.statuses, runs[scene].path)

# %%
fig, axes = plt.subplots(2, 3, figsize=(7.2, 4.8), sharex="col", constrained_layout=True)
for col, (scene, run) in enumerate(runs.items()):
    t = run["time"] / 86400.0  # d since periastron
    top, bottom = axes[0, col], axes[1, col]
    for j, depth in enumerate(run["depths"]):
        top.plot(t, run["temperature"][:, j], lw=0.8, label=f"{depth:g} m")
    for k, T in enumerate(run["species_temperature"]):  # sublimation and melting temperatures
        top.axhline(T, ls=":", lw=0.6, color="0.4", label="front T" if k == 0 else None)
    # every front the run computed (H2O, CO2, CO and the silicate melt of these scenes)
    for k, name in enumerate(run["species_names"]):
        bottom.plot(t, run["front_depth"][:, k], lw=0.9, label=name)
    lo = max(t[0], -1000.0) if t[0] < 0 else t[0]  # the months before periastron are cold
    ticks = [x for x in (-1e3, -10.0, 0.0, 10.0, 1e3, 1e5) if lo <= x <= t[-1]]
    for ax in (top, bottom):
        ax.set_xscale("symlog", linthresh=1.0)
        ax.set_xlim(lo, t[-1])
        ax.set_xticks(ticks, [f"{x:g}" for x in ticks])  # every other decade: no colliding labels
        ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    top.set(yscale="log", ylabel="temperature (K)", title=scene)
    bottom.set_yscale("symlog", linthresh=1e-3)
    bottom.set(ylim=(0, 2.0 * max(1e-3, np.nanmax(run["front_depth"]))), xlabel="time since periastron (d)",
               ylabel="front depth (m)")
axes[0, 0].legend(loc="lower left", ncol=2, fontsize=6, title="depth", title_fontsize=6)
axes[1, 0].legend(loc="upper left", fontsize=6, title="front", title_fontsize=6)
tidalfrag.savefig(fig, os.path.join(OUT, "figure3.png"), dpi=200)
print("wrote", os.path.join(OUT, "figure3.png"))

# %% [markdown]
# ## 2. A small flyby, stepped in-process
#
# `tidalfrag.engine` is the compiled module: it reads a scene with the flyby stage's own
# readers and steps the DEM engine in this process, as REBOUND's `sim.integrate(t)`
# does. The pile is the tiny flyby's aggregate.h5, built here by the command line
# (`only="aggregate"`); `engine.Flyby(pile, star=..., orbit=..., flyby=...)` takes the
# same sections as keyword arguments instead of a file.

# %%
try:
    from tidalfrag import engine
except ImportError as e:  # the bindings are optional
    engine = None
    print("part 2 and 3 skipped:", e)

if engine is not None:
    tiny = os.path.join(ROOT, "configs", "tiny_flyby.yaml")
    sets = {"flyby.end_time": "1 h", "flyby.snapshots.times": "[0 h]"} if QUICK else None
    built = tidalfrag.run(tiny, out=os.path.join(OUT, "tiny_flyby"), only="aggregate", sets=sets, quiet=True,
                          stream=False)
    pile = engine.load_pile(built.artifacts["aggregate"])
    sim = engine.Flyby.from_scene(tiny, pile=pile, sets=sets)
    print(sim)
    times_h = [-1.0, 0.0, 0.5, 1.0] if QUICK else [-1.0, 0.0, 1.5, 3.0]
    fig, axes = plt.subplots(1, 4, figsize=(7.2, 2.2), constrained_layout=True)
    for ax, t_h in zip(axes, times_h):
        sim.integrate(t_h * 3600.0)
        p = sim.particles()
        label = sim.fragments()["particle_fragment"]
        ax.scatter(p["position"][:, 0], p["position"][:, 1], s=(p["radius"] / p["radius"].max()) ** 2 * 6,
                   c=label % 10, cmap="tab10", vmin=0, vmax=9, linewidths=0)
        ax.set_aspect("equal")
        ax.set_title(f"t = {sim.time / 3600.0:+.2f} h", fontsize=8)
        ax.set_xlabel("x (m)")
    axes[0].set_ylabel("y (m)")
    fig.suptitle("tiny flyby in the pile's frame (star along -x at periastron; colour: fragment; "
                 "marker area: sphere cross-section)", fontsize=7)
    tidalfrag.savefig(fig, os.path.join(OUT, "flyby_steps.png"), dpi=200)
    print("wrote", os.path.join(OUT, "flyby_steps.png"), "after", sim.steps, "steps")

# %% [markdown]
# ## 3. The fragment table, filtered and plotted
#
# `fragment_table()` counts what the command line counts (at least
# `flyby.fragments.min_spheres` spheres; `all_rows=True` keeps single spheres). The
# same method reads dem.h5: `tidalfrag.load(".../dem.h5").fragment_table()`.

# %%
if engine is not None:
    table = sim.fragment_table()
    print(f"{len(table)} fragments of >= {sim.fragment_min_spheres} spheres, "
          f"{len(sim.fragment_table(all_rows=True))} touching groups in all")
    big = table[table.mass >= 1e6]  # the paper's Fig. 1-2 threshold
    fig, (left, right) = plt.subplots(1, 2, figsize=(7.2, 2.8), constrained_layout=True)
    sizes = 80.0 * (big.mass / big.mass.max()) ** (2.0 / 3.0)
    sc = left.scatter(big.b / big.a, big.c / big.a, s=sizes, c=np.log10(big.mass), cmap="viridis")
    left.set(xlim=(0, 1.02), ylim=(0, 1.02), xlabel="b / a", ylabel="c / a",
             title="fragment shapes (marker area ~ mass$^{2/3}$)")
    fig.colorbar(sc, ax=left, label="log$_{10}$ mass (kg)")
    right.bar(np.arange(len(big)), big.mass / sim.body_mass, color="0.3")
    right.set(yscale="log", xlabel="fragment rank (by mass)", ylabel="mass / pile mass",
              title=f"{len(big)} fragments >= 1e6 kg")
    tidalfrag.savefig(fig, os.path.join(OUT, "fragments.png"), dpi=200)
    print("wrote", os.path.join(OUT, "fragments.png"))
