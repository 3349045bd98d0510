# A two-span line bent by 30° at its middle tower, two shield wires, 52 diverters, three
# stations on both sides, four active drones of capacities 3–5 and a reserve, 10 minutes.
# From `missionc generate line --spans 2 --drones 5 --capacity 4 --stations 3 --wires 2
# --bend 30 --seed 3 --spacing 22 --horizon 10`, capacities and the reserve edited.
mission: two_wire_bend
origin: {lat: 40.4168, lon: -3.7038, alt: 650.0}
workspace: {min: [-28, -68, 0], max: [611.2, 130.6, 65]}

powerline:
  towers:
    - {name: tw01, position: [0, 0], height: 42.8, footprint: [4, 4]}
    - {name: tw02, position: [306.5, 0], height: 45, footprint: [4, 4]}
    - {name: tw03, position: [583.2, 98.5], height: 45, footprint: [4, 4]}
  wires:
    - {name: swl, lateral: 3, height: 0, sag: 3}
    - {name: swr, lateral: -3, height: 0, sag: 3}
  spacing: 22 m
  keep_clear: 10 m
  hold: {size: [1.0, 1.0, 0.8], above: 1.5}
  clearance: 0.5

stations:
  - {name: rs1, min: [92, 32, 0], max: [108, 48, 2]}
  - {name: rs2, min: [292.1, -48, 0], max: [308.1, -32, 2]}
  - {name: rs3, min: [467.5, 94.6, 0], max: [483.5, 110.6, 2]}

drones:
  - {name: d01, start: rs1, capacity: 3, max_velocity: [4, 4, 2], max_acceleration: 2, pad: [97, 40, 1]}
  - {name: d02, start: rs2, capacity: 4, max_velocity: [4, 4, 2], max_acceleration: 2, pad: [297.1, -40, 1]}
  - {name: d03, start: rs3, capacity: 5, max_velocity: [4, 4, 2], max_acceleration: 2, pad: [475.5, 102.6, 1]}
  - {name: d04, start: rs1, capacity: 4, max_velocity: [4, 4, 2], max_acceleration: 2, pad: [103, 40, 1]}
  - {name: d05, start: rs2, capacity: 4, max_velocity: [4, 4, 2], max_acceleration: 2, pad: [303.1, -40, 1], role: reserve}

timing: {horizon: 10 min, install: 5 s, refill: 20 s, period: 1 s, sample: 0.05 s}
safety: {separation: 5 m, epsilon: 0.1 m}
objective: {kind: makespan, energy_weight: 0.01}
solver: {assignment: {time_limit: 300 s, gap: 0.05}}
export: {firmware: ardupilot, altitude_mode: relative, cruise_speed: 4 m/s}
