stages: [thermal
star: {mass: 1e400 kg}
