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
  # Kept at the earlier default, so that the two N = 2,000 piles behind the tables of
  # docs/flyby_results.md (seeds 1 and 2) rebuild bit for bit with the portable build;
  # the default, 1e-8, ends the rest phase sooner (docs/performance.md, "Settled piles").
  rest_tolerance: 1e-10
