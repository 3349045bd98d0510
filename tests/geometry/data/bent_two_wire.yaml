# Two spans, towers 35, 42 and 38 m high, a 30° bend at the middle (tallest) tower and two
# shield wires 6 m apart: the line of issue 17's first case. Each wire piece used to be the
# axis-aligned bounding box of a 5 m chord, so on the sloped, turned spans next to the tall
# tower the boxes rose into the room the holds need (MC404 after a minute).
mission: bent_two_wire
origin: {lat: 50.8503, lon: 4.3517, alt: 60.0}
workspace: {min: [-30, -60, 0], max: [400, 150, 65]}

powerline:
  towers:
    - {name: tw1, position: [0, 0], height: 35, footprint: [4, 4]}
    - {name: tw2, position: [200, 0], height: 42, footprint: [4, 4]}
    - {name: tw3, position: [373.21, 100], height: 38, footprint: [4, 4]}
  wires:
    - {name: swl, lateral: 3, height: 0, sag: 3}
    - {name: swr, lateral: -3, height: 0, sag: 3}
  spacing: 25 m
  keep_clear: 10 m
  hold: {size: [1.0, 1.0, 0.8], above: 1.5}
  clearance: 0.5

stations:
  - {name: rs1, min: [94, -46, 0], max: [106, -34, 2]}
  - {name: rs2, min: [254, 96, 0], max: [266, 108, 2]}

drones:
  - {name: d1, start: rs1, capacity: 5, max_velocity: [4, 4, 2], max_acceleration: 2,
     pad: [97, -40, 1]}
  - {name: d2, start: rs1, capacity: 5, max_velocity: [4, 4, 2], max_acceleration: 2,
     pad: [103, -40, 1]}
  - {name: d3, start: rs2, capacity: 5, max_velocity: [4, 4, 2], max_acceleration: 2}

timing: {horizon: 12 min, install: 5 s, refill: 10 s, period: 1 s, sample: 0.05 s}
safety: {separation: 5 m, epsilon: 0.1 m}
objective: {kind: distance, energy_weight: 0.01}
export: {firmware: ardupilot, altitude_mode: relative, cruise_speed: 3 m/s}
