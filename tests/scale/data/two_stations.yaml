# Two stations 160 m apart, one drone each, three explicit targets near each station:
# the incremental-build tests move one target and expect only its drone to be re-solved.
mission: two_stations
origin: {lat: 50.85, lon: 4.35, alt: 60.0}
workspace: {min: [-20, -30, 0], max: [200, 30, 25]}

stations:
  - {name: west, min: [0, -6, 0], max: [12, 6, 2]}
  - {name: east, min: [160, -6, 0], max: [172, 6, 2]}

targets:
  - {name: w1, min: [10, 10, 8], max: [11, 11, 9]}
  - {name: w2, min: [20, 10, 8], max: [21, 11, 9]}
  - {name: w3, min: [30, 10, 8], max: [31, 11, 9]}
  - {name: e1, min: [140, 10, 8], max: [141, 11, 9]}
  - {name: e2, min: [150, 10, 8], max: [151, 11, 9]}
  - {name: e3, min: [160, 10, 8], max: [161, 11, 9]}

drones:
  - {name: dw, start: west, capacity: 3, max_velocity: [3, 3, 2], max_acceleration: 2}
  - {name: de, start: east, capacity: 3, max_velocity: [3, 3, 2], max_acceleration: 2}

timing: {horizon: 3 min, install: 5 s, refill: 10 s, period: 1 s, sample: 0.05 s}
safety: {separation: 5 m, epsilon: 0.1 m}
objective: {kind: distance, energy_weight: 0.01}
export: {firmware: ardupilot, altitude_mode: relative, cruise_speed: 3 m/s}
