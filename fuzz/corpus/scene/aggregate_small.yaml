# A quick 2,000-sphere parent body for tests and trial flybys (same R_p and rho_p).
name: aggregate_small
stages: [aggregate]
output_dir: out/aggregate_small
seed: 1
star: {mass: 0.5 M_sun, radius: 0.46 R_sun}
orbit: {periastron_distance: 3.5e8 m, eccentricity: 1}
aggregate:
  count: 2000
  body_radius: 100 m
  bulk_density: 2000 kg/m^3
  integration: {gravity_interval: 5}
