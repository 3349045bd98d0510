# The smallest mission that builds: two drones, two targets, one obstacle (the base of
# fixtures/generate_invalid.py). It builds in about a second: the build tests and the
# fuzzer build it and its mutations.
mission: small
origin: {lat: 50.0, lon: 4.0, alt: 10.0}
workspace: {min: [-10, -20, 0], max: [40, 10, 20]}
obstacles:
  - {name: mast, min: [30, -15, 0], max: [32, -13, 12]}
stations:
  - {name: rs1, min: [0, -15, 0], max: [4, -11, 1]}
  - {name: rs2, min: [20, -15, 0], max: [24, -11, 1]}
targets:
  - {name: t1, min: [5, -0.5, 9.5], max: [6, 0.5, 10.5]}
  - {name: t2, min: [10, -0.5, 9.5], max: [11, 0.5, 10.5]}
drones:
  - {name: d1, start: rs1, capacity: 2, max_velocity: 2, max_acceleration: 1}
  - {name: d2, start: rs2, capacity: 2, max_velocity: 2, max_acceleration: 1}
timing: {horizon: 120, install: 3, refill: 5}
safety: {separation: 1.0, epsilon: 0.05}
