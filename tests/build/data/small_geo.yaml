# The small mission with its line surveyed: two towers 30 m apart by latitude and
# longitude in a CSV beside it (survey/towers.csv), two diverters on the shield wire. The
# origin is the first tower. The build tests copy, move and tamper with its build folder.
mission: small_geo
workspace: {min: [-10, -20, 0], max: [40, 10, 20]}
powerline:
  towers_csv: survey/towers.csv
  wires: [{name: sw, sag: 0.2}]
  conductors: []  # 9 m towers: a line without phase conductors
  spacing: 10 m
  keep_clear: 8 m
  hold: {size: [0.6, 0.6, 0.6], above: 1.0}
stations:
  - {name: rs1, min: [0, -15, 0], max: [4, -11, 1]}
  - {name: rs2, min: [20, -15, 0], max: [24, -11, 1]}
drones:
  - {name: d1, start: rs1, capacity: 2, max_velocity: 2, max_acceleration: 1}
  - {name: d2, start: rs2, capacity: 2, max_velocity: 2, max_acceleration: 1}
timing: {horizon: 120, install: 3, refill: 5}
safety: {separation: 1.0, epsilon: 0.05}
