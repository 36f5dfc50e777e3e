# A scene with a typo on line 6 (used by cli.bad_scene_is_exit_2_with_line).
stages: [thermal]
star: {mass: 0.5 M_sun}
orbit:
  periastron_distance: 3.5e8 m
  eccentricty: 1
thermal:
  passage: {start_time: -100 d, end_time: 10 d, initial_temperature: 10 K,
            star: {mass: 1 M_sun}, orbit: {periastron_distance: 1 AU, eccentricity: 1.2}}
