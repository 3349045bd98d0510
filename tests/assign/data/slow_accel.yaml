# A generated sweep mission (seed 1, mission 4), reduced: diverters 18.6 m apart flown at a low
# acceleration limit (1.4 m/s^2), where the leg-time estimate is below what the trajectory's
# primitives can fly between two holds.
mission: slow_accel
origin: {lat: 47.7734, lon: -3.2169, alt: 100.0}
workspace: {min: [-25, -45, 0], max: [175, 25, 40]}
powerline:
  towers:
    - {name: tw1, position: [0, 0], height: 20, footprint: [4, 4]}
    - {name: tw2, position: [150, 0], height: 20, footprint: [4, 4]}
  wires:
    - {name: sw, lateral: 0, height: 0, sag: 1.5}
  spacing: 18.6 m
  keep_clear: 8.7 m
  hold: {size: [1.0, 1.0, 0.8], above: 1.5}
  clearance: 0.5
stations:
  - {name: rs1, min: [69, -26, 0], max: [81, -14, 2]}
drones:
  - {name: d1, start: rs1, capacity: 3, max_velocity: [4.2, 4.2, 2.3], max_acceleration: 1.4,
     pad: [70, -25, 1]}
  - {name: d2, start: rs1, capacity: 3, max_velocity: [4.2, 4.2, 2.3], max_acceleration: 1.4,
     pad: [76, -25, 1]}
timing: {horizon: 240 s, install: 8 s, refill: 10 s, period: 1 s}
safety: {separation: 4 m, epsilon: 0.1 m}
objective: {kind: distance, energy_weight: 0.01}
export: {firmware: px4, altitude_mode: relative, cruise_speed: 3 m/s}
