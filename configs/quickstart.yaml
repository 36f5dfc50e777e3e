# Quickstart: every stage of the paper on a small body, a few minutes on 2 cores.
# A 100 m rubble pile of 400 spheres (the paper uses ~20,000; see fig1_*.yaml) flies
# past a 0.5 M_sun star on a parabolic orbit with d_p = 3.5e8 m and is torn apart
# (Fig. 1); the escaping fragments' surfaces are heated along their own orbits and
# again in a Solar System passage like 'Oumuamua's (Fig. 3); they drift 5 Gyr through
# the ISM; and the outgassing check asks whether the ice left can drive the observed
# non-gravitational acceleration; the light-curve stage asks whether the fragments (and
# the idealised 1/8 prolate and 1/6 oblate bodies cited by the paper) would vary by
# 'Oumuamua's 2.5 mag at an ~8 h period (docs/scene_lightcurve.md).
name: quickstart
stages: [aggregate, flyby, thermal, drift, outgassing, lightcurve]
output_dir: out/quickstart
seed: 7
star: {mass: 0.5 M_sun, kind: main_sequence}
orbit: {periastron_distance: 3.5e8 m, eccentricity: 1.0}

aggregate:
  count: 400   # settles at rest (K/|U| < 1e-8) after ~21 free-fall times, inside the default limit of 30

flyby:
  effects: [self_gravity, friction, rolling, twisting, stellar_tide]
  start_time: -1 h
  end_time: 4 h
  material: {preset: phi35, max_overlap_fraction: 0.05, expected_max_speed: 0.05}
  integration: {steps_per_contact: 15, gravity_interval: 2, gravity_solver: direct}
  checkpoint: {interval: 30 min}

thermal:
  material: {albedo: 0.01, emissivity: 0.95, conductivity: 0.001 W/m/K, density: 1000 kg/m^3, heat_capacity: 550 J/kg/K}
  species: {H2O: 144 K, CO2: 80 K, CO: 28 K, silicate_melt: 1600 K}
  formation:
    source: fragments          # one run per escaping fragment, along its own orbit
    fragments: {escaping_only: true, minimum_mass: 1e6 kg, max_count: 4}
    # exposure: fragment: a fragment showing the parent's original surface (dem.h5
    # parent_surface = 1) has been lit since start_time, like Fig. 3a; one the flyby
    # opened starts at its own exposure_time, near periastron, like Fig. 3b.
    start_time: -153000 d
    end_time: 20000 d
    exposure: fragment
    initial_temperature: 20 K
  passage:
    star: {mass: 1 M_sun, radius: 1 R_sun}
    orbit: {periastron_distance: 0.2559116 AU, eccentricity: 1.201134}
    start_time: -51000 d
    end_time: 200 d
    initial_temperature: 10 K
    observation_span: [39.5 d, 114.5 d]

drift:
  effects: [galactic_heating, gas_drag, alfven_wing]
  age: 5 Gyr
  body: {source: dem}
  ism:
    history: cyclic
    cycle_time: 100 Myr
    phases:
      - {name: warm, number_density: 1e6 m^-3, magnetic_field: 1 nT, alfven_speed: 1 km/s, residence_fraction: 0.6}
      - {name: cold_neutral, number_density: 1e8 m^-3, magnetic_field: 1 nT, alfven_speed: 1 km/s, residence_fraction: 0.39}
      - {name: molecular_cloud, number_density: 1e10 m^-3, magnetic_field: 3 nT, alfven_speed: 1 km/s, residence_fraction: 0.01}

outgassing:
  body: {source: dem}
  passage:
    star_mass: 1 M_sun
    perihelion_distance: 0.2559116 AU
    eccentricity: 1.201134
    observation_start: 39.5 d
    observation_end: 114.5 d
  # layer since_formation (the paper's reading) decides; in_span is a lower bound.
  inventory: {species: H2O, ice_mass_fraction: 0.5, layer: since_formation, area: matched, observed_mass_loss: 1.2e6 kg}

lightcurve:
  draws: 200
  mesh: {longitudes: 24, latitudes: 12}
  fragments: {max_count: 8, min_particles: 10}
  ideal:
    - {name: prolate_1_8, b_over_a: 0.125, c_over_a: 0.125, rotation_index: 0}
    - {name: oblate_1_6, b_over_a: 1, c_over_a: 0.1667, rotation_index: 0.3}
