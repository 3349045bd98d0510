"""Generated straight power lines for the benchmarks.

Input: the number of 300 m spans, where the stations stand, drones per station, horizon and
objective. Output: mission YAML text: towers 40 m high, one shield wire with 3 m sag,
diverters every 10 m kept 10 m from the towers (28 per span), stations 40 m to the side of
the line, drones of capacity 5 spread over 8 m of each station.
"""

from __future__ import annotations

from collections.abc import Sequence


def straight_line_yaml(
    name: str,
    spans: int,
    station_x: Sequence[float],
    *,
    drones_per_station: int,
    horizon: str,
    objective: str,
) -> str:
    towers = "\n".join(
        f"    - {{name: tw{k:02d}, position: [{300 * k}, 0], height: 40, footprint: [4, 4]}}"
        for k in range(spans + 1)
    )
    stations, drones = [], []
    for k, x in enumerate(station_x):
        stations.append(f"  - {{name: rs{k + 1}, min: [{x - 6}, -46, 0], max: [{x + 6}, -34, 2]}}")
        for j in range(drones_per_station):
            px = x - 4 + 8 * j / max(1, drones_per_station - 1)
            drones.append(
                f"  - {{name: d{k + 1}{chr(97 + j)}, start: rs{k + 1}, capacity: 5, "
                f"max_velocity: [3, 3, 2], max_acceleration: 2, pad: [{px:g}, -40, 1]}}"
            )
    return f"""mission: {name}
origin: {{lat: 50.85, lon: 4.35, alt: 60.0}}
workspace: {{min: [-20, -60, 0], max: [{300 * spans + 20}, 20, 60]}}
powerline:
  towers:
{towers}
  wires:
    - {{name: sw, lateral: 0, height: 0, sag: 3}}
  spacing: 10 m
  keep_clear: 10 m
  hold: {{size: [1.0, 1.0, 0.8], above: 1.5}}
  clearance: 0.5
stations:
{chr(10).join(stations)}
drones:
{chr(10).join(drones)}
timing: {{horizon: {horizon}, install: 5 s, refill: 10 s, period: 1 s, sample: 0.05 s}}
safety: {{separation: 5 m, epsilon: 0.1 m}}
objective: {objective}
"""
