# A thermal-only scene that runs for a few seconds: long enough for the concurrency test
# (tests/hardening/cli_run_faults.sh concurrent_runs) to start a second run while the
# first holds the output directory (about 1 s on 2 cores). Fig. 3a's parent-body heating.
name: thermal_few_seconds
stages: [thermal]
output_dir: out/thermal_few_seconds
star: {mass: 0.5 M_sun}
orbit: {periastron_distance: 3.5e8 m, eccentricity: 1.0}
thermal:
  effects: []
  material: {albedo: 0.01, emissivity: 0.95, conductivity: 0.001 W/m/K, density: 1000 kg/m^3, heat_capacity: 550 J/kg/K}
  illumination: 1
  grid: {depth: 20 m, first_cell: 1e-6 m, growth: 1.02}
  solver: {rtol: 1e-9, atol: 1e-9 K}
  species: {H2O: 144 K, CO2: 80 K, CO: 28 K, silicate_melt: 1600 K}
  output: {samples: 200}
  formation:
    start_time: -153000 d
    end_time: 110000 d
    initial_temperature: 10 K
    exposure: start
    source: scene
