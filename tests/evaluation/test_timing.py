"""feint.evaluation.timing: the vehicle's leg times that every planner and ``feint fly`` share,
against the flight itself on turns of several angles and on a planned flight-field plan; a point
mass keeps the straight flights' times exactly."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from feint.core.graph import build_graph
from feint.core.plan import AgentPath, Waypoint, schedule_walk
from feint.core.scenario import Airframe, load_scenario
from feint.evaluation.check import check_plan
from feint.evaluation.fly import DT, Vehicle, fly_agent, fly_plan, vehicle_for
from feint.evaluation.timing import (
    STATED_SLIP,
    LegTiming,
    agent_timing,
    airborne_with,
    flown_as_stated,
    leg_timing,
    schedule_agent,
    spacing_margin,
)
from feint.planning.randomized.anneal import solve_deceptive


def _path(xy: list[tuple[float, float]], waits: list[float], timing: LegTiming) -> AgentPath:
    arrive, depart, _ = timing.time_path(np.array(xy), waits)
    return AgentPath(
        "a",
        tuple(
            Waypoint(f"n{k}", x, y, float(a), float(d))
            for k, ((x, y), a, d) in enumerate(zip(xy, arrive, depart, strict=True))
        ),
    )


def _turn_and_back(turn: float) -> list[tuple[float, float]]:
    """A 20-m leg east, a turn of ``turn`` degrees, a 20-m leg and a turn back east."""
    th = math.radians(turn)
    b = (20.0, 0.0)
    c = (b[0] + 20.0 * math.cos(th), b[1] + 20.0 * math.sin(th))
    return [(0.0, 0.0), b, c, (c[0] + 20.0, c[1])]


@pytest.mark.parametrize(
    ("model", "wait"), [("point-mass", 0.0), ("point-mass", 10.0), ("dubins", 0.0)]
)
@pytest.mark.parametrize("turn", [0.0, 30.0, 60.0, 90.0, 135.0, 180.0, -120.0])
def test_the_model_times_a_turn_as_the_vehicle_flies_it(
    model: str, wait: float, turn: float
) -> None:
    """A 20-m leg east, a turn of ``turn`` degrees, a 20-m leg and another turn back, with
    ``wait`` seconds held after the first leg: the stated arrivals lie within 1 s of the flown
    ones (here within 0.35 s: the acceptance radius's share, 1 m at 3.5 m/s, and a step), none
    earlier than the straight flight allows, and a turn wider than a right angle costs the
    vehicle time the straight flight does not take (up to 2 s for a reversal at 90°/s; up to a
    right angle the corner that the acceptance radius cuts pays for the turn)."""
    vehicle = Vehicle(model, math.radians(90.0), 1.0)  # type: ignore[arg-type]
    timing = leg_timing(3.5, vehicle, (10.0,))
    xy = _turn_and_back(turn)
    waits = [0.0, wait, 0.0, 0.0]
    path = _path(xy, waits, timing)
    flown = fly_agent(path, 3.5, vehicle)
    assert flown.reached
    assert max(abs(s) for s in flown.slips) < 0.35 + 0.05 * (model == "dubins")
    straight = [0.0, 20 / 3.5, 40 / 3.5 + wait, 40 / 3.5 + wait + math.dist(xy[2], xy[3]) / 3.5]
    assert all(w.arrive >= s - 1e-9 for w, s in zip(path.waypoints, straight, strict=True))
    if abs(turn) > 90:
        assert path.waypoints[-1].arrive > straight[-1] + 0.3


@pytest.mark.parametrize("turn", [0.0, 30.0, 60.0, 90.0, 135.0, 180.0, -120.0])
def test_a_circling_vehicle_after_a_wait_is_early_by_at_most_its_circle(turn: float) -> None:
    """A fixed wing (dubins) circles through a 10-s wait and leaves its circle anywhere on it:
    the model knows where (its own table for the wait; its flown times within 0.1 s of the
    flight's), the stated times are never beaten by more than the circle's diameter and the
    acceptance radii at either end of the leg flown at speed (2/ω + 2 accept/v: the most the
    circle can bring the vehicle nearer the next waypoint, while the plan may state no leg
    faster than the straight flight) and are never late by more than 0.4 s; the spacing margin
    covers that early pass."""
    omega = math.radians(90.0)
    vehicle = Vehicle("dubins", omega, 1.0)
    timing = leg_timing(3.5, vehicle, (10.0,))
    xy = _turn_and_back(turn)
    waits = [0.0, 10.0, 0.0, 0.0]
    _, _, model = timing.time_path(np.array(xy), waits)
    path = _path(xy, waits, timing)
    flown = fly_agent(path, 3.5, vehicle)
    assert flown.reached
    assert max(abs(f - m) for f, m in zip(flown.arrive, model, strict=True)) < 0.1
    assert max(flown.slips) < 0.4
    early = 2.0 / omega + 2.0 * vehicle.accept / 3.5 + DT
    assert min(flown.slips) > -early
    assert timing.spacing_share > early


def test_a_reversal_costs_the_turn_and_the_margins_follow_the_vehicle() -> None:
    """A reversal on a long leg costs about π/ω (2 s at 90°/s, less the corner's shortcut); the
    endurance margin is a step plus a quarter of it; a slower turn costs more and asks for
    wider margins; two agents meet, so the spacing margin is two agents' shares."""
    quick = leg_timing(3.5, Vehicle(turn_rate=math.radians(90.0), accept=1.0))
    slow = leg_timing(3.5, Vehicle(turn_rate=math.radians(45.0), accept=1.0))
    assert 1.0 < quick.reversal < 2.2 < slow.reversal
    assert quick.endurance_margin == pytest.approx(0.05 + 0.25 * quick.reversal)
    assert slow.spacing_share > quick.spacing_share > 0
    assert spacing_margin([quick, None, quick]) == pytest.approx(2 * quick.spacing_share)
    assert spacing_margin([None, None]) == 0.0


def test_a_point_mass_keeps_todays_times_exactly() -> None:
    """Without a vehicle block an agent's walk is timed by straight flights at full speed, bit
    for bit (:func:`feint.core.plan.schedule_walk`), and the randomized planner's legs too;
    with one, no leg is flown faster than that."""
    sc = dataclasses.replace(load_scenario("flight-field"), airframe=None)
    g = build_graph(sc)
    walk = [g.index[n] for n in ("row2-0", "row2-1", "row1-1", "row1-2", "row2-2", "row2-12")]
    waits = [0.0, 0.0, 5.0, 0.0, 0.0, 0.0]
    assert agent_timing(sc, 0) is None
    assert schedule_agent(sc, g, 0, walk, waits) == schedule_walk(
        g, sc.agents[0], "uav1", walk, waits
    )
    res = solve_deceptive(sc, seed=2, iterations=20_000, workers=1)
    assert res.plan is not None
    for ap in res.plan.agents:
        for a, b in zip(ap.waypoints, ap.waypoints[1:], strict=False):
            assert b.arrive - a.depart == pytest.approx(math.dist((a.x, a.y), (b.x, b.y)) / 3.5)
    own = load_scenario("flight-field")
    timed = schedule_agent(own, g, 0, walk, waits)
    for a, b in zip(timed.waypoints, timed.waypoints[1:], strict=False):
        assert b.arrive - a.depart >= math.dist((a.x, a.y), (b.x, b.y)) / 3.5 - 1e-12
    assert airborne_with(own, 0, timed) == pytest.approx(timed.airborne)


def test_a_planned_flight_field_plan_flies_as_stated() -> None:
    """The default planner on flight-field (its vehicle block: 90°/s, 1 m; an iteration budget):
    the plan is valid, its vehicles fly it keeping the endurance and ΔT on the flown timing and
    tracks, and every stated arrival lies within 1 s of the flown one."""
    sc = load_scenario("flight-field")
    res = solve_deceptive(sc, seed=5, iterations=40_000, workers=1)
    assert res.plan is not None and check_plan(sc, res.plan).valid
    report = fly_plan(sc, res.plan)
    assert report.holds, report.violations
    assert max(abs(s) for a in report.agents for s in a.slips) < 1.0


def test_each_agent_flies_its_own_vehicle() -> None:
    """An agent's own vehicle wins over the scenario's: its turn rate (a lateral acceleration
    at its speed) and radius set its flight and its leg times."""
    sc = load_scenario("flight-field")
    own = Airframe("point-mass", lateral_acceleration=3.5 * math.radians(45.0), accept=0.5)
    agents = (dataclasses.replace(sc.agents[0], vehicle=own), sc.agents[1])
    mixed = dataclasses.replace(sc, agents=agents)
    v0, v1 = vehicle_for(mixed, agent=0), vehicle_for(mixed, agent=1)
    assert v0.turn_rate == pytest.approx(math.radians(45.0)) and v0.accept == 0.5
    assert v1 == vehicle_for(sc)
    t0, t1 = agent_timing(mixed, 0), agent_timing(mixed, 1)
    assert t0 is not None and t1 is not None and t0.reversal > t1.reversal


def test_the_generators_keep_only_plans_flown_at_their_stated_times() -> None:
    """On helsinki (a 45°/s multirotor, 3 m), seed 3 with an iteration budget, the best
    candidate by score is flown up to 1.24 s early (the corners cut on a run of gentle turns
    add up, and the plan may not state a leg faster than the straight flight): the annealer
    keeps another, which holds and is flown within 1 s of every stated arrival."""
    sc = load_scenario("helsinki")
    res = solve_deceptive(sc, seed=3, iterations=200_000, workers=1)
    assert res.plan is not None and check_plan(sc, res.plan).valid
    report = fly_plan(sc, res.plan)
    assert flown_as_stated(report)
    assert report.holds and max(abs(s) for a in report.agents for s in a.slips) <= STATED_SLIP


def test_an_exact_method_states_the_vehicles_times_and_flies_them() -> None:
    """The staged recursion on Fig 2-13 (airborne time) times its walks as straight flights
    inside; with a slow-turning vehicle block (10°/s, 1 m) its plan states each agent's walk in
    the vehicle's time (:func:`schedule_agent`), later than the point mass's, within the
    endurance the turns leave (one run), and is flown within 1 s of it, keeping the endurance;
    without the block nothing of this runs."""
    from feint.planning.methods import plan

    sc = load_scenario("fig-2-13")
    point = plan(sc, "recursive", objective="time")
    assert point.stats.endurance_rounds is None and point.stats.flies is None
    slow = dataclasses.replace(sc, airframe=Airframe("point-mass", turn_rate=10.0, accept=1.0))
    res = plan(slow, "recursive", objective="time")
    assert res.plan is not None and check_plan(slow, res.plan).valid
    assert res.objective > point.objective + 0.05
    assert res.stats.endurance_rounds == 1 and res.stats.flies is True
    g = build_graph(slow)
    for k, ap in enumerate(res.plan.agents):
        walk = [g.index[w.node] for w in ap.waypoints]
        waits = [w.depart - w.arrive for w in ap.waypoints]
        assert schedule_agent(slow, g, k, walk, waits, ap.waypoints[0].depart) == ap
    report = fly_plan(slow, res.plan)
    assert flown_as_stated(report)
