# Super-Earth: R_p = 2e7 m (11 M_earth, bulk density ~2000 kg/m^3), e_0 = 0.999, d_p = 4e8 m, no cohesion; about half the fragments escape, largest ~0.1 M_p
# Paper Methods 'Tidal disintegration of super-Earths'. N = 20,000 is the paper's resolution; for a quick run lower
# aggregate.count (e.g. 2000; see docs/flyby_results.md for measured wall times).
name: superearth
stages: [aggregate, flyby]
output_dir: out/superearth
seed: 1
threads: 0
star: {mass: 0.5 M_sun, radius: 0.5 R_sun, kind: main_sequence}
orbit: {periastron_distance: 4e8 m, eccentricity: 0.999}   # a_0 = 4e11 m ~ 2.7 AU
aggregate:
  count: 20000
  body_radius: 2e7 m
  bulk_density: 2000 kg/m^3
  material: {preset: phi35}
flyby:
  effects: [self_gravity, friction, rolling, twisting, stellar_tide, planet]
  end_time: 1 d   # start: default, where the tide is 1% of the surface gravity
  # k_N from the escape speed (the default, 21 km/s here): speeds scale with R_p, so the
  # contact time, and the number of steps, stay those of the 100 m body.
  material: {preset: phi35}
  planet: {mass: 1 M_jup, semi_major_axis: 5.2 AU}   # escape criterion only
  integration: {gravity_solver: tree, opening_angle: 0.5, gravity_interval: 4}
  fragments: {link_fraction: 0.02, merge_bound: false}
  snapshots: {times: [-1 h, 0 h, 3 h, 6 h, 12 h]}
  checkpoint: {wall_interval: 30 min}
  # Gravity-dominated: the DEM is scale-free without cohesion (d_p/(M_s/rho_p)^(1/3)).
