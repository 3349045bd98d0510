# A small mission for review tests: one station, two drones, three explicit targets.
mission: pair
origin: {lat: 37.41, lon: -6.002, alt: 20.0}
workspace: {min: [-5, -10, 0], max: [25, 10, 10]}
stations:
  - {name: st, min: [0, -8, 0], max: [6, -4, 1]}
targets:
  - {name: a, min: [3.7, 1.7, 4.7], max: [4.3, 2.3, 5.3]}
  - {name: b, min: [9.7, 1.7, 4.7], max: [10.3, 2.3, 5.3]}
  - {name: c, min: [15.7, 1.7, 4.7], max: [16.3, 2.3, 5.3]}
drones:
  - {name: d1, start: st, capacity: 2, max_velocity: [2, 2, 1], max_acceleration: 1.0, pad: [1.5, -6, 0.5]}
  - {name: d2, start: st, capacity: 2, max_velocity: [2, 2, 1], max_acceleration: 1.0, pad: [4.5, -6, 0.5]}
timing: {horizon: 60 s, install: 2 s, refill: 4 s, period: 1 s, sample: 0.05 s}
safety: {separation: 1.0 m, epsilon: 0.05 m}
objective: {kind: makespan}
export: {firmware: ardupilot, cruise_speed: 2 m/s}
