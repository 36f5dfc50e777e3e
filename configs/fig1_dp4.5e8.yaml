# Fig. 1: d_p = 4.5e8 m, phi 35 deg, C = 0
# Paper Fig. 1. N = 20,000 is the paper's resolution; for a quick run lower
# the pile (e.g. inputs.aggregate: out/aggregate_small/aggregate.h5, N = 2,000; see
# docs/flyby_results.md for measured wall times).
name: fig1_dp4.5e8
stages: [flyby]
output_dir: out/fig1_dp4.5e8
seed: 1
threads: 0
star: {mass: 0.5 M_sun, radius: 0.5 R_sun, kind: main_sequence}
orbit: {periastron_distance: 4.5e8 m, eccentricity: 0.999999}   # 1 - e_0 = 1e-6 (a_0 ~ 2,300-5,300 AU)
# The one 20,000-sphere pile of every Figure 1/2 scene and sweep: build it once with
#   build/tidalfrag run configs/aggregate_paper.yaml
inputs: {aggregate: out/aggregate_paper/aggregate.h5}
flyby:
  effects: [self_gravity, friction, rolling, twisting, stellar_tide]
  # Settings chosen by evidence (docs/flyby_results.md, "Step, refresh and end"): the run
  # ends once the fragment table has not changed for 4 h after the last separation (at
  # most 2 d after periastron); 5% overlap at the escape speed (the paper: 1%; set
  # material.max_overlap_fraction: 0.01 for its contact law) stayed inside the noise
  # floor at N = 300 (docs/flyby_results.md) at 5x fewer steps; gravity every 50 steps (a
  # 50-step-old field is off by 2.9e-4 RMS, less than the tree's own 3.8e-4 at theta
  # 0.5, docs/performance.md); the default step, 30 steps per contact (at N = 2,000, 15
  # sat at the edge of the two-pile noise floor, 10 outside it, and the paper's 0.01 s,
  # 4x the steps, changed no conclusion); the Verlet skin changes speed only, never a result.
  end_time: converged   # start: default, where the tide is 1% of the surface gravity
  # The table compared is the paper's (fragments of >= 1e6 kg; the largest one's mass
  # to 1%, the count to one fragment): at N = 20,000 single spheres keep landing on
  # fragments for hours, so an exact comparison kept restarting its window
  # (docs/flyby_results.md, "Step, refresh and end").
  convergence: {minimum_mass: 1e6 kg, mass_tolerance: 0.01, count_tolerance: 1}
  material: {preset: phi35, max_overlap_fraction: 0.05}
  integration: {gravity_solver: tree, opening_angle: 0.5, gravity_interval: 50, skin_fraction: 0.25}
  fragments: {link_fraction: 0.02, merge_bound: false}
  snapshots: {times: [-1 h, 0 h, 3 h, 6 h, 12 h]}
  checkpoint: {wall_interval: 10 min}
