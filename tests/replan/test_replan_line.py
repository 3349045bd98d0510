"""A failure between two installations on line_1span, as shipped (no reserve drone): the
other drones of the fleet take over the failed drone's remaining diverters."""

from __future__ import annotations

import dataclasses

from replan_cases import built

from missionc.replan import parse_event, replan


def test_line_failure_between_installs_replans_and_verifies() -> None:
    m, p, tr = built("fixtures/line_1span.yaml")
    last = p.drone_plan("d1").sorties[-1]
    t = (last.visits[-3].end + last.visits[-2].start) / 2  # between two installations
    r = replan(m, p, tr, parse_event(f"d1 fails at {t:g}", m))
    assert r.verdict.satisfied and r.verdict.robustness >= m.safety.epsilon
    before = [v.target for _, _, v in r.plan.visits() if v.end <= t]
    after = [v.target for _, _, v in r.plan.visits() if v.end > t]
    assert not set(before) & set(after)
    assert sorted(before + after) == sorted(q.name for q in m.targets)
    cut = r.plan.drone_plan("d1").sorties[-1]
    assert cut.targets == tuple(v.target for v in last.visits if v.end <= t)
    assert cut.land < last.land  # it flies home from where it is, with nothing left to install
    moved = {q for q, _, _ in r.diff.reassigned}
    assert moved == {v.target for v in last.visits if v.end > t}
    assert all(a == "d1" and b != "d1" for _, a, b in r.diff.reassigned)
    # the other drones keep every sortie they flew before t (a refill may follow it now)
    for dp in p.drones:
        if dp.drone == "d1":
            continue
        flown = [dataclasses.replace(s, refill_end=s.land) for s in dp.sorties if s.land <= t]
        kept = r.plan.drone_plan(dp.drone).sorties[: len(flown)]
        assert [dataclasses.replace(s, refill_end=s.land) for s in kept] == flown


def test_a_drone_failing_above_the_wire_lands_beside_it() -> None:
    m, p, tr = built("fixtures/line_1span.yaml")
    first = p.drone_plan("d1").sorties[0].visits[0]
    t = (first.start + first.end) / 2  # holding above the shield wire
    r = replan(m, p, tr, parse_event(f"d1 fails at {t:g} land_here", m))
    assert r.verdict.satisfied and r.verdict.robustness >= m.safety.epsilon
    site = r.mission.station("d1_landed").box
    for o in m.obstacles:  # the descent column above the site clears every obstacle
        column = (site.lo[0], site.lo[1], 0.0), (site.hi[0], site.hi[1], m.workspace.hi[2])
        assert not all(
            column[0][i] < o.box.hi[i] and o.box.lo[i] < column[1][i] for i in range(3)
        ), o.name
    assert all(a != b for _, a, b in r.diff.reassigned)


def test_two_visitors_of_a_station_get_spots_apart() -> None:
    from missionc.vehicle.autopilot_path import autopilot_margin
    from missionc.vehicle.takeoff_landing import landing_spot

    m, _, _ = built("fixtures/line_1span.yaml")
    spots = [landing_spot(m, m.drone(d), "rs2") for d in ("d1", "d2")]
    pad = m.drone("d3").pad  # based at rs2
    gamma = m.safety.separation + 2 * autopilot_margin(m)
    pts = [*spots, pad]
    for i in range(3):
        for j in range(i):
            gap = ((pts[i][0] - pts[j][0]) ** 2 + (pts[i][1] - pts[j][1]) ** 2) ** 0.5
            assert gap >= gamma, (i, j, gap)


def test_a_landing_site_keeps_clear_of_every_pad_and_landing_spot() -> None:
    from missionc.replan.landing_site import LANDING_SITE_HALF, landing_site
    from missionc.vehicle.autopilot_path import autopilot_margin
    from missionc.vehicle.takeoff_landing import landing_spot

    m, _, _ = built("fixtures/line_1span.yaml")
    site = landing_site(m, "d3", (216.9, -30.4, 8.0)).box  # beside rs2, where d1 and d2 may land
    centre = ((site.lo[0] + site.hi[0]) / 2, (site.lo[1] + site.hi[1]) / 2)
    gamma = m.safety.separation + 2 * autopilot_margin(m)
    others = [d for d in m.drones if d.name != "d3"]
    spots = [d.pad for d in others] + [
        landing_spot(m, d, s.name) for d in others for s in m.stations if s.name != d.start
    ]
    for x, y, _ in spots:
        assert ((x - centre[0]) ** 2 + (y - centre[1]) ** 2) ** 0.5 >= gamma + LANDING_SITE_HALF
