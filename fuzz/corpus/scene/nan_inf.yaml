stages: [thermal]
star: {mass: nan}
orbit: {periastron_distance: inf m, eccentricity: .nan}
seed: 1e400
threads: [1]
