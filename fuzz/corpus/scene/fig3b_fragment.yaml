# Figure 3b: a fragment surface freshly exposed at periastron on the same orbit as
# 3a (0.5 M_sun, parabolic, d_p = 3.5e8 m), starting at 20 K.
name: fig3b_fragment
stages: [thermal]
output_dir: out/fig3b_fragment
star: {mass: 0.5 M_sun}
orbit: {periastron_distance: 3.5e8 m, eccentricity: 1.0}
thermal:
  effects: []
  material: {albedo: 0.01, emissivity: 0.95, conductivity: 0.001 W/m/K, density: 1000 kg/m^3, heat_capacity: 550 J/kg/K}
  illumination: 1
  grid: {depth: 20 m, first_cell: 1e-5 m, growth: 1.05}
  solver: {rtol: 1e-6, atol: 1e-6 K}
  species: {H2O: 144 K, CO2: 80 K, CO: 28 K, silicate_melt: 1600 K}
  output:
    depths: [0 m, 0.01 m, 0.1 m, 0.2 m, 0.5 m, 1 m, 3 m]
    samples: 2000
    spacing: asinh
    time_scale: 0.01 d
    profile_times: [0 d, 1 d, 10 d, 100 d, 1000 d, 110000 d]
  formation:
    start_time: -153000 d      # the run itself starts at periastron (exposure)
    end_time: 110000 d
    initial_temperature: 20 K
    exposure: periastron
    source: scene
