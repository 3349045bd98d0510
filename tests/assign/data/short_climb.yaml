# A generated sweep mission, reduced: one 150 m span of 20 m towers, six diverters, a station
# 20 m beside the line and PX4 (2.5 m take-off climb at 1.5 m/s) on drones that climb at 3 m/s.
# The first leg of a sortie is short, so its time must include the take-off climb and the
# last leg's the landing flare, or the trajectory cannot fly the plan (MC404).
mission: short_climb
origin: {lat: 47.7734, lon: -3.2169, alt: 100.0}
workspace: {min: [-25, -45, 0], max: [175, 25, 40]}
powerline:
  towers:
    - {name: tw1, position: [0, 0], height: 20, footprint: [4, 4]}
    - {name: tw2, position: [150, 0], height: 20, footprint: [4, 4]}
  wires:
    - {name: sw, lateral: 0, height: 0, sag: 1.5}
  spacing: 25 m
  keep_clear: 10 m
  hold: {size: [1.0, 1.0, 0.8], above: 1.5}
  clearance: 0.5
stations:
  - {name: rs1, min: [69, -26, 0], max: [81, -14, 2]}
drones:
  - {name: d1, start: rs1, capacity: 3, max_velocity: [4, 4, 3], max_acceleration: 3,
     pad: [70, -25, 1]}
  - {name: d2, start: rs1, capacity: 3, max_velocity: [4, 4, 3], max_acceleration: 3,
     pad: [76, -25, 1]}
timing: {horizon: 150 s, install: 5 s, refill: 10 s, period: 1 s}
safety: {separation: 4 m, epsilon: 0.1 m}
objective: {kind: distance, energy_weight: 0.01}
export: {firmware: px4, altitude_mode: relative, cruise_speed: 3 m/s}
