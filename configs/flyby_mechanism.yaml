# Why the tidal energy spread stays below the paper's estimate (docs/ejection.md,
# "The mechanism, measured"): the Figure 1 passage (d_p = 3.5e8 m, phi 35 deg, C = 0, no
# spin) on the first 2,000-sphere pile of the ejection map, with a snapshot every 0.05 h
# from -1.5 h to +1 h. scripts/flyby_mechanism.py reads them: the body's spin against
# the periastron orbital rate, its extent, the lag of its long axis behind the star
# direction, and the energy change of the top fragment split into potential,
# rigid-rotation and streaming terms.
#   bash scripts/ejection_map.sh                 # builds out/ejection_piles/ (or only its first loop)
#   build/tidalfrag run configs/flyby_mechanism.yaml
#   /usr/bin/python3 scripts/flyby_mechanism.py out/flyby_mechanism
name: flyby_mechanism
stages: [flyby]
output_dir: out/flyby_mechanism
seed: 1
threads: 1
star: {mass: 0.5 M_sun, radius: 0.5 R_sun, kind: main_sequence}
orbit: {periastron_distance: 3.5e8 m, eccentricity: 0.999999}   # 1 - e_0 = 1e-6
inputs: {aggregate: out/ejection_piles/seed1/aggregate.h5}
flyby:
  effects: [self_gravity, friction, rolling, twisting, stellar_tide]
  start_time: -1.5 h
  end_time: 4 h
  material: {preset: phi35, max_overlap_fraction: 0.05}
  integration: {gravity_solver: tree, opening_angle: 0.5, gravity_interval: 50, skin_fraction: 0.25}
  fragments: {link_fraction: 0.02, merge_bound: false}
  snapshots:
    times: [-1.5 h, -1.45 h, -1.4 h, -1.35 h, -1.3 h, -1.25 h, -1.2 h, -1.15 h, -1.1 h, -1.05 h, -1 h, -0.95 h, -0.9 h, -0.85 h, -0.8 h, -0.75 h, -0.7 h, -0.65 h, -0.6 h, -0.55 h, -0.5 h, -0.45 h, -0.4 h, -0.35 h, -0.3 h, -0.25 h, -0.2 h, -0.15 h, -0.1 h, -0.05 h, 0 h, 0.05 h, 0.1 h, 0.15 h, 0.2 h, 0.25 h, 0.3 h, 0.35 h, 0.4 h, 0.45 h, 0.5 h, 0.55 h, 0.6 h, 0.65 h, 0.7 h, 0.75 h, 0.8 h, 0.85 h, 0.9 h, 0.95 h, 1 h, 1.25 h, 1.5 h, 2 h, 2.5 h, 3 h, 4 h]
  checkpoint: {wall_interval: 10 min}
