"""feint.evaluation.fly: the flight check of thesis §4.2 on hand-checkable plans and on
flight-field."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from feint.core.errors import FeintError
from feint.core.plan import write_plan
from feint.core.scenario import load_scenario
from feint.evaluation.fly import Vehicle, fly_agent, fly_plan, vehicle_for
from feint.planning.methods import plan as run_plan
from tests.conftest import run_cli


def test_a_quick_turner_flies_the_plan_and_a_slow_one_slips() -> None:
    """toy-game's reference s-y-t turns 90° at y: a vehicle turning 10 000°/s flies the legs
    exactly (slip under one step plus the acceptance radius, no cross-track error); one turning
    200°/s (a 0.29-m turn radius on 1-m legs) overshoots the corner (cross-track error) and
    arrives late."""
    sc = load_scenario("toy-game").with_endurance(10.0)
    p = run_plan(sc, "milp", objective="time").plan
    assert p is not None
    path = p.agents[0]
    fast = fly_agent(path, 1.0, Vehicle(turn_rate=math.radians(10_000), accept=0.03))
    assert fast.reached and fast.max_cross_track < 0.05
    assert fast.max_slip < 0.1
    slow = fly_agent(path, 1.0, Vehicle(turn_rate=math.radians(200), accept=0.05))
    assert slow.reached and slow.max_cross_track > 0.2 and slow.max_slip > fast.max_slip + 0.1


def test_the_flown_timing_is_checked() -> None:
    """The game method's plans on toy-game fly a route and one more edge in exactly its
    endurance, 4 s, with a reversal: any turning delay breaks the endurance on the flown
    timing, which the one checker reports; with room to spare the same flight holds."""
    sc = load_scenario("toy-game")
    p = run_plan(sc, "game", q=0.5, seed=3).plan
    assert p is not None and max(w.arrive for w in p.agents[0].waypoints) > 3.9
    vehicle = Vehicle(turn_rate=math.radians(200), accept=0.05)
    report = fly_plan(sc, p, vehicle)
    assert not report.holds and any(v.startswith("endurance") for v in report.violations)
    assert fly_plan(sc.with_endurance(10.0), p, vehicle).holds


def test_a_fixed_wing_circles_through_a_wait() -> None:
    """At a wait a point-mass vehicle holds its position, a dubins one circles at its turn rate
    and so is elsewhere while it waits; both leave on time."""
    sc = load_scenario("flight-field")
    p = run_plan(sc, "randomized", iterations=20_000, seed=3, workers=1).plan
    assert p is not None
    path = next(a for a in p.agents if any(w.depart - w.arrive > 1 for w in a.waypoints[1:]))
    hover = fly_agent(path, 3.5, Vehicle("point-mass"))
    circle = fly_agent(path, 3.5, Vehicle("dubins"))
    assert hover.reached and circle.reached
    k = next(i for i, w in enumerate(path.waypoints) if i and w.depart - w.arrive > 1)
    in_wait = hover.track[
        (hover.track[:, 0] > hover.arrive[k]) & (hover.track[:, 0] < hover.depart[k])
    ]
    assert len(in_wait) and float(in_wait[:, 1].std() + in_wait[:, 2].std()) < 1e-9
    moving = circle.track[
        (circle.track[:, 0] > circle.arrive[k]) & (circle.track[:, 0] < circle.depart[k])
    ]
    assert float(moving[:, 1].std() + moving[:, 2].std()) > 0.1


def test_bad_vehicles_name_the_parameter() -> None:
    for kw, name in (
        ({"model": "glider"}, "model"),
        ({"turn_rate": 0.0}, "turn_rate"),
        ({"accept": -1.0}, "accept"),
        ({"wind": (math.inf, 0.0)}, "wind"),
    ):
        with pytest.raises(FeintError, match=f"^{name}: "):
            Vehicle(**kw)  # type: ignore[arg-type]


def test_cli_fly(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`feint fly` on flight-field (§4.2): at 90°/s the plan holds (exit 0); at 20°/s the
    vehicle orbits waypoints it cannot reach within 1 m (exit 1); --json reports each agent."""
    sc = load_scenario("flight-field")
    p = run_plan(sc, "randomized", iterations=20_000, seed=3, workers=1).plan
    assert p is not None
    f = tmp_path / "field.json"
    write_plan(p, f)

    def run(argv: list[str]) -> tuple[int, str, str]:
        return run_cli(argv, capsys)

    code, out, err = run(["fly", "flight-field", str(f), "--json"])
    assert code == 0, err
    d = json.loads(out)
    assert d["holds"] is True and len(d["agents"]) == 2
    assert all(a["max_cross_track_m"] > 0 for a in d["agents"])
    for a, path in zip(d["agents"], p.agents, strict=True):
        assert len(a["slips_s"]) == len(path.waypoints) - 1
        assert max(a["slips_s"]) == pytest.approx(a["max_slip_s"])
    (gap,) = d["track_gaps"]
    assert gap["agents"] == ["uav1", "uav2"] and gap["gap_s"] >= sc.spacing
    code, out, _ = run(["fly", "flight-field", str(f)])
    assert code == 0 and f"at least {gap['gap_s']:.2f} s apart (spacing 5 s)" in out
    assert out.splitlines() == fly_plan(sc, p, vehicle_for(sc)).lines()
    code, out, _ = run(["fly", "flight-field", str(f), "--turn-rate", "20"])
    assert code == 1 and "not reached" in out
    code, _, err = run(["fly", "flight-field", str(f), "--wind", "north"])
    assert code == 2 and "--wind" in err
    # planned against flown, drawn
    png = tmp_path / "flown.png"
    code, _, err = run(["fly", "flight-field", str(f), "--plot", str(png)])
    assert code == 0, err
    assert png.exists() and png.stat().st_size > 10_000
    code, _, err = run(["fly", "flight-field", str(f), "--plot", str(tmp_path / "x.gif")])
    assert code == 2 and "--plot" in err


def test_the_fleet_vehicle_block_is_the_default_vehicle() -> None:
    """`agents.vehicle` in the scenario sets the model, the turn rate (or a lateral
    acceleration, turned into a rate at the fleet's speed) and the acceptance radius that
    `feint fly` uses; what is given on the command line wins."""
    import dataclasses

    from feint.core.scenario import Airframe

    sc = load_scenario("flight-field")
    assert vehicle_for(sc) == Vehicle()
    own = dataclasses.replace(sc, airframe=Airframe("dubins", lateral_acceleration=3.5, accept=0.5))
    v = vehicle_for(own)
    assert v.model == "dubins" and v.accept == 0.5
    assert v.turn_rate == pytest.approx(3.5 / 3.5)  # a / speed, rad/s
    # a radius from the scenario is refused under its own name
    p = run_plan(sc, "randomized", iterations=20_000, seed=3, workers=1).plan
    assert p is not None
    wide = dataclasses.replace(sc, airframe=Airframe(accept=5.0))
    with pytest.raises(FeintError, match=r"^agents\.vehicle\.accept: 5 m is half"):
        fly_plan(wide, p, vehicle_for(wide))
    with pytest.raises(FeintError, match=r"^accept: 5 m is half"):
        fly_plan(sc, p, vehicle_for(sc, accept=5.0))
    assert vehicle_for(own, "point-mass", 45.0, 2.0) == Vehicle(
        "point-mass", math.radians(45.0), 2.0
    )


def test_spacing_is_checked_on_the_flown_tracks() -> None:
    """Two agents whose tracks cross 3 s apart: within 0.5 m of the crossing their passes
    come as close as 3 − 0.5·√2 s; the launch and recovery legs are left out."""
    import numpy as np

    from feint.evaluation.fly import FlownAgent, track_spacing

    def agent(
        name: str, pts: list[tuple[float, float, float]], arrive: tuple[float, ...]
    ) -> FlownAgent:
        return FlownAgent(name, np.array(pts), arrive, arrive, 0.0, 0.0, 0.0, True)

    # uav1 flies east along y = 0 from t = 10 to 20 (at x = 5 at t = 15), uav2 north along
    # x = 5 from t = 13 to 23 (at y = 0 at t = 18)
    east = [(10 + k / 10, k / 10, 0.0) for k in range(101)]
    north = [(13 + k / 10, 5.0, -5 + k / 10) for k in range(101)]
    a = agent("uav1", [(0, -20, 0), *east, (30, 30, 0)], (0, 10, 20, 30))
    b = agent("uav2", [(0, 5, -20), *north, (30, 5, 20)], (0, 13, 23, 30))
    (gap,) = track_spacing([a, b], separation=0.5)
    assert gap.agents == ("uav1", "uav2")
    assert 3 - 0.5 * math.sqrt(2) - 1e-9 <= gap.gap < 3 - 0.5
    assert gap.at is not None and math.dist(gap.at, (5.0, 0.0)) < 0.5
    # the same crossing on uav2's launch leg (first waypoint reached at 30 s), or on its
    # recovery leg (last waypoint before the target left at 10 s), is exempt
    track = [(0, 5, -20), *north, (30, 5, 20)]
    launch = agent("uav2", track, (0, 30, 35, 40))
    recovery = agent("uav2", track, (0, 5, 10, 40))
    assert track_spacing([a, launch], separation=0.5)[0].gap == math.inf
    assert track_spacing([a, recovery], separation=0.5)[0].gap == math.inf


def test_the_flight_report_renders_itself() -> None:
    """The text ``feint fly`` prints is the report's ``lines()``: per agent its errors, per two
    agents whose tracks meet their smallest gap, each violation and the verdict; ``to_dict()``
    leaves the tracks out, and the Markdown has a row per agent."""
    import numpy as np

    from feint.evaluation.fly import FlightReport, FlownAgent, TrackGap

    track = np.zeros((3, 3))
    a = FlownAgent("uav1", track, (0, 1), (0, 1), 0.25, 0.125, 1.5, True, slips=(1.5,))
    b = FlownAgent("uav2", track, (0, 2), (0, 2), 0.5, 0.25, 2.0, False, slips=(2.0,))
    gaps = (TrackGap(("uav1", "uav2"), 3.25, (1.0, 2.0)),)
    report = FlightReport((a, b), None, ("waypoints not reached by uav2",), gaps, 0.5, 5.0)
    assert report.lines() == [
        "uav1: cross-track max 0.25 m, mean 0.12 m; arrival slip max 1.50 s",
        "uav2: cross-track max 0.50 m, mean 0.25 m; arrival slip max 2.00 s; waypoints not reached",
        "uav1, uav2: flown tracks within 0.5 m at least 3.25 s apart (spacing 5 s)",
        "waypoints not reached by uav2",
        "flown plan breaks the mission",
    ]
    d = json.loads(report.to_json())
    assert d["holds"] is False and d["agents"][1]["flown_end_s"] == 2
    assert d["track_gaps"] == [{"agents": ["uav1", "uav2"], "gap_s": 3.25, "at": [1.0, 2.0]}]
    md = report.to_markdown()
    assert "| holds | False |" in md and "| uav2 | False | 0.5 |" in md
