# A diagonal span's wire boxes (axis-aligned bounds of rotated pieces) under two hold boxes,
# reduced from a bent three-span line: the drone climbs from the station into holds right
# above the wire boxes.
mission: diagonal_hold
origin: {lat: 45.1592, lon: -7.4146, alt: 100.0}
workspace: {min: [570, 255, 0], max: [640, 360, 80]}
obstacles:
  - {name: s03_sw_w37, min: [584.654, 256.434, 55.1373], max: [588.649, 261.382, 56.1993]}
  - {name: s03_sw_w38, min: [587.649, 260.382, 55.0783], max: [591.643, 265.331, 56.1373]}
  - {name: s03_sw_w39, min: [590.643, 264.331, 55.0225], max: [594.637, 269.279, 56.0783]}
  - {name: s03_sw_w40, min: [593.637, 268.279, 54.9697], max: [597.631, 273.228, 56.0225]}
  - {name: s03_sw_w41, min: [596.631, 272.228, 54.9201], max: [600.626, 277.176, 55.9697]}
  - {name: s03_sw_w42, min: [599.626, 276.176, 54.8736], max: [603.62, 281.125, 55.9201]}
  - {name: s03_sw_w43, min: [602.62, 280.125, 54.8301], max: [606.614, 285.073, 55.8736]}
  - {name: s03_sw_w44, min: [605.614, 284.073, 54.7898], max: [609.609, 289.021, 55.8301]}
  - {name: s03_sw_w45, min: [608.609, 288.021, 54.7526], max: [612.603, 292.97, 55.7898]}
  - {name: s03_sw_w46, min: [611.603, 291.97, 54.7185], max: [615.597, 296.918, 55.7526]}
  - {name: s03_sw_w47, min: [614.597, 295.918, 54.6874], max: [618.591, 300.867, 55.7185]}
  - {name: s03_sw_w48, min: [617.591, 299.867, 54.6595], max: [621.586, 304.815, 55.6874]}
  - {name: s03_sw_w49, min: [620.586, 303.815, 54.6347], max: [624.58, 308.764, 55.6595]}
  - {name: s03_sw_w50, min: [623.58, 307.764, 54.613], max: [627.574, 312.712, 55.6347]}
  - {name: s03_sw_w51, min: [626.574, 311.712, 54.5944], max: [630.569, 316.661, 55.613]}
targets:
  - {name: s03_sw_09, min: [598.919, 275.307, 56.5283], max: [600.32, 276.709, 57.3283]}
  - {name: s03_sw_10, min: [612.877, 293.713, 56.3354], max: [614.278, 295.115, 57.1354]}
stations:
  - {name: rs3, min: [596.37, 331.98, 0], max: [612.37, 347.98, 2]}
drones:
  - {name: d3, start: rs3, capacity: 2, max_velocity: [4.1, 4.1, 1.6], max_acceleration: 1.7, pad: [597.37, 332.98, 1]}
timing: {horizon: 200 s, install: 5 s, refill: 20 s, period: 1 s}
safety: {separation: 5 m, epsilon: 0.1 m}
objective: {kind: distance, energy_weight: 0.01}
export: {firmware: px4, altitude_mode: relative, cruise_speed: 3 m/s}
