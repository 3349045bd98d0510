# Three spans over rising ground: tower bases 0, 7, 13 and 20 m above the origin's level,
# two 30° bends and one shield wire: the line of issue 17's second case. Stations stand on
# the ground where they are, so their boxes start at the ground's altitude, and altitudes
# are exported AMSL. The assignment runs to optimality (a time limit cut on a busy machine
# would give another plan each time). rising_ground_d1.plan.json is the plan of d1 such a
# cut gave: from the last diverters of the first span over the elevated bend tower to the
# second span and back across the line to its station, the leg that stuck in the wire
# (MC404, −0.86 m) when the obstacle faces of a run were read from the guess at the same
# instant instead of where it passes nearest.
mission: rising_ground
origin: {lat: 47.3769, lon: 8.5417, alt: 410.0}
workspace: {min: [-30, -60, 0], max: [640, 380, 85]}

powerline:
  towers:
    - {name: tw1, position: [0, 0, 0], height: 40, footprint: [4, 4]}
    - {name: tw2, position: [250, 0, 7], height: 40, footprint: [4, 4]}
    - {name: tw3, position: [466.51, 125, 13], height: 40, footprint: [4, 4]}
    - {name: tw4, position: [591.51, 341.51, 20], height: 40, footprint: [4, 4]}
  wires:
    - {name: sw, lateral: 0, height: 0, sag: 3}
  spacing: 20 m
  keep_clear: 10 m
  hold: {size: [1.0, 1.0, 0.8], above: 1.5}
  clearance: 0.5

stations:
  - {name: rs1, min: [119, -46, 3.5], max: [131, -34, 5.5]}
  - {name: rs2, min: [400, 140, 11], max: [412, 152, 13]}
  - {name: rs3, min: [488, 247, 17], max: [500, 259, 19]}

drones:
  - {name: d1, start: rs1, capacity: 5, max_velocity: [4, 4, 2], max_acceleration: 2,
     pad: [122, -40, 4.5]}
  - {name: d2, start: rs1, capacity: 5, max_velocity: [4, 4, 2], max_acceleration: 2,
     pad: [128, -40, 4.5]}
  - {name: d3, start: rs2, capacity: 5, max_velocity: [4, 4, 2], max_acceleration: 2}
  - {name: d4, start: rs3, capacity: 5, max_velocity: [4, 4, 2], max_acceleration: 2}

timing: {horizon: 15 min, install: 5 s, refill: 10 s, period: 1 s, sample: 0.05 s}
safety: {separation: 5 m, epsilon: 0.1 m}
objective: {kind: distance, energy_weight: 0.01}
solver: {assignment: {time_limit: 300 s}}
export: {firmware: px4, altitude_mode: amsl, cruise_speed: 3 m/s}
