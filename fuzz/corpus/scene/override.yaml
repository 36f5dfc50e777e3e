stages: [drift]
star: {mass: 1 M_sun}
orbit: {periastron_distance: 1 AU}
drift: {age: 1 Gyr}
#--set drift.age=2 Gyr
