# One steep span: the towers stand on ground 20 m apart in altitude, 150 m apart, so with
# its 3 m sag the wire climbs up to 21 % near the lower tower. An axis-aligned box around a
# 5 m piece of that wire rises to the higher end of the piece, up to 0.47 m above the wire
# it bounds, into the room a hold 1.5 m above the wire needs; the wire's own pieces do not.
mission: sloped_span
origin: {lat: 46.9480, lon: 7.4474, alt: 540.0}
workspace: {min: [-20, -50, 0], max: [170, 20, 75]}

powerline:
  towers:
    - {name: tw1, position: [0, 0, 0], height: 30, footprint: [4, 4]}
    - {name: tw2, position: [150, 0, 20], height: 30, footprint: [4, 4]}
  wires:
    - {name: sw, lateral: 0, height: 0, sag: 3}
  spacing: 20 m
  keep_clear: 10 m
  hold: {size: [1.0, 1.0, 0.8], above: 1.5}
  clearance: 0.5

stations:
  - {name: rs1, min: [44, -41, 6], max: [56, -29, 8]}

drones:
  - {name: d1, start: rs1, capacity: 4, max_velocity: [4, 4, 2], max_acceleration: 2,
     pad: [47, -35, 7]}
  - {name: d2, start: rs1, capacity: 4, max_velocity: [4, 4, 2], max_acceleration: 2,
     pad: [53, -35, 7]}

timing: {horizon: 8 min, install: 5 s, refill: 10 s, period: 1 s, sample: 0.05 s}
safety: {separation: 5 m, epsilon: 0.1 m}
objective: {kind: distance, energy_weight: 0.01}
export: {firmware: px4, altitude_mode: relative, cruise_speed: 3 m/s}
