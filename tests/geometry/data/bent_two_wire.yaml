# Two spans, towers 35, 42 and 38 m high, a 30° bend at the middle (tallest) tower and two
# shield wires 6 m apart, diverters every 10 m: the line of issue 17's first case. With each
# wire piece the axis-aligned bounding box of a 5 m chord, the legs that cross the bend tower
# from one span's wire to the next failed (MC404, best robustness −0.09 m, at `tw2` and the
# wire pieces beside it); with the pieces turned along their chords the line builds.
mission: bent_two_wire
origin: {lat: 50.8503, lon: 4.3517, alt: 60.0}
workspace: {min: [-30, -70, 0], max: [310, 135, 65]}

powerline:
  towers:
    - {name: tw1, position: [0, 0], height: 35, footprint: [4, 4]}
    - {name: tw2, position: [150, 0], height: 42, footprint: [4, 4]}
    - {name: tw3, position: [279.9, 75], height: 38, footprint: [4, 4]}
  wires:
    - {name: we, lateral: 3, height: 0, sag: 3}
    - {name: ww, lateral: -3, height: 0, sag: 3}
  spacing: 10 m
  keep_clear: 10 m
  hold: {size: [1.0, 1.0, 0.8], above: 1.5}
  clearance: 0.5

stations:
  - {name: rs1, min: [69, -46, 0], max: [81, -34, 2]}
  - {name: rs2, min: [188.9, 66.5, 0], max: [200.9, 78.5, 2]}

drones:
  - {name: d1, start: rs1, capacity: 5, max_velocity: [4, 4, 2], max_acceleration: 2,
     pad: [72, -40, 1]}
  - {name: d2, start: rs1, capacity: 5, max_velocity: [4, 4, 2], max_acceleration: 2,
     pad: [78, -40, 1]}
  - {name: d3, start: rs2, capacity: 5, max_velocity: [4, 4, 2], max_acceleration: 2}

timing: {horizon: 15 min, install: 5 s, refill: 10 s, period: 1 s, sample: 0.05 s}
safety: {separation: 5 m, epsilon: 0.1 m}
objective: {kind: distance, energy_weight: 0.01}
export: {firmware: ardupilot, altitude_mode: relative, cruise_speed: 3 m/s}
