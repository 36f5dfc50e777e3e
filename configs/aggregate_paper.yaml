# Parent body of Zhang & Lin (Methods): ~20,000 spheres, power-law index -3,
# radius ratio 3, R_p = 100 m, rho_p = 2000 kg/m^3, settled under self-gravity.
name: aggregate_paper
stages: [aggregate]
output_dir: out/aggregate_paper
seed: 1
threads: 2
star: {mass: 0.5 M_sun, radius: 0.46 R_sun}
orbit: {periastron_distance: 3.5e8 m, eccentricity: 1}
aggregate:
  count: 20000
  radius_ratio: 3
  size_index: -3
  body_radius: 100 m
  bulk_density: 2000 kg/m^3
  effects: [self_gravity, friction, rolling, twisting]
  material: {preset: phi35}
  # Gravity every 10 contact steps in both settles (the collapse always uses at least
  # 10): 8 min 13 s on 2 threads against 16 min 27 s with every 5 and K/|U| < 1e-10;
  # the two piles have the same coordination (3.389 / 3.391) and largest overlap
  # (0.973%), median displacement 0.4 mm (docs/performance.md, "Settled piles").
  integration: {gravity_solver: tree, opening_angle: 0.5, gravity_interval: 10}
