# Figure 3c: 'Oumuamua's Solar System passage (q = 0.2559116 AU, e = 1.201134) from
# -51,000 d (~785 AU) at 10 K; observation span 2017-10-19 .. 2018-01-02, i.e.
# +39.5 .. +114.5 d after perihelion. The top-level star/orbit are the host-star
# flyby of 3a (shared keys); this scene runs only the Solar System passage.
name: fig3c_oumuamua
stages: [thermal]
output_dir: out/fig3c_oumuamua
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
    depths: [0 m, 0.01 m, 0.1 m, 0.2 m, 0.4 m, 0.5 m, 1 m]
    samples: 2000
    spacing: asinh
    time_scale: 1 d
    profile_times: [-100 d, 0 d, 39.5 d, 114.5 d, 200 d]
  passage:
    star: {mass: 1 M_sun, radius: 1 R_sun}     # 1367 W/m^2 at 1 AU
    orbit: {periastron_distance: 0.2559116 AU, eccentricity: 1.201134}
    start_time: -51000 d
    end_time: 200 d
    initial_temperature: 10 K
    observation_span: [39.5 d, 114.5 d]
