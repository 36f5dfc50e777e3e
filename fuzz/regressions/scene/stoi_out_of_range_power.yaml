stages: [drift]
star: {mass: 1 kg^99999999999}
orbit: {periastron_distance: 1 AU}
