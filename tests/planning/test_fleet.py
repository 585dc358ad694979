"""What each method plans for of a mixed fleet (thesis §5.2, :mod:`feint.planning.fleet`): the
randomized generators honour it all, the others refuse what they do not honour in one line
(exit 2), and the bundled mixed-fleet scenario gets a valid plan from every method that plans
for it."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from feint.core.errors import FeintError
from feint.core.graph import build_graph
from feint.core.parts import Airframe
from feint.core.plan import Plan, read_plan
from feint.core.scenario import Scenario, load_scenario
from feint.evaluation.check import check_plan
from feint.planning.fleet import (
    ALL_FEATURES,
    FEATURES,
    LIMITS,
    fleet_features,
    honours,
    require_one_type,
)
from feint.planning.methods import plan
from feint.planning.randomized.common import problem_arguments
from tests.conftest import run_cli


@pytest.fixture(scope="module")
def mixed() -> Scenario:
    return load_scenario("mixed-fleet")


def test_the_mixed_fleet_has_every_feature(mixed: Scenario) -> None:
    """mixed-fleet differs from one type in every way a planner must honour; a one-type
    scenario in none."""
    assert fleet_features(mixed) == tuple(FEATURES)
    assert fleet_features(load_scenario("flight-field")) == ()
    assert honours("randomized") == ALL_FEATURES


@pytest.mark.parametrize("method", sorted(LIMITS))
def test_a_method_refuses_what_it_does_not_honour(
    method: str, mixed: Scenario, capsys: pytest.CaptureFixture[str]
) -> None:
    """Every method with a limit refuses mixed-fleet in one line at ``agents`` naming the
    method and each feature it lacks, exit 2, before it runs."""
    code, out, err = run_cli(["plan", "mixed-fleet", "--method", method], capsys)
    assert code == 2 and out == ""
    assert err.count("\n") == 1
    assert err.startswith(f"feint: error: agents: method {method!r} plans for one agent type")
    for feature in set(FEATURES) - LIMITS[method]:
        assert FEATURES[feature] in err


def test_the_staged_methods_take_a_fleet_alike_but_for_its_vehicles() -> None:
    """Two agents alike but for their vehicles pass the guard of the recursive and exhaustive
    methods (a flat plan does not depend on the vehicle); a different speed does not."""
    sc = load_scenario("flight-field")
    a1, a2 = sc.agents
    wing = Airframe("dubins", 30.0, None, 5.0)
    vehicles = replace(sc, agents=(a1, replace(a2, vehicle=wing)))
    assert fleet_features(vehicles) == ("vehicles",)
    for method in ("recursive", "exhaustive"):
        require_one_type(vehicles, method)
    speeds = replace(vehicles, agents=(a1, replace(a2, speed=a2.speed / 2)))
    with pytest.raises(
        FeintError, match="^agents: method .recursive. .*; this fleet has mixed speeds$"
    ):
        require_one_type(speeds, "recursive")


def test_the_game_refuses_a_mixed_fleet(capsys: pytest.CaptureFixture[str]) -> None:
    """``feint game``, which runs the game without the method table, refuses it too."""
    code, out, err = run_cli(["game", "mixed-fleet"], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert err.startswith("feint: error: agents: method 'game' plans for one agent type")


def test_the_reference_sensor_reaches_the_generators(mixed: Scenario) -> None:
    """The reference requires the camera: its fragments may go only to uav1 and uav3 (the
    camera's carriers); the deception routes to anyone; a1 and a2 only to uav2 (thermal)."""
    _, args = problem_arguments(mixed, build_graph(mixed))
    assert args["route_allowed"].tolist() == [[True, False, True], [True] * 3, [True] * 3]
    assert args["aoi_allowed"].tolist() == [[False, True, False]] * 2 + [[True] * 3]
    assert np.array_equal(args["launch"][1:], args["recovery"][1:])  # the depot


@pytest.mark.parametrize("score", ["disclosure", "thesis"])
def test_the_default_plan_of_the_mixed_fleet(
    score: str, mixed: Scenario, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``feint plan mixed-fleet`` (the default method, by the annealer or by Algorithm 3.1, a
    fixed seed and an iteration limit) writes a plan that ``feint check`` passes; a1 and a2,
    which require the thermal sensor, are loitered at only by uav2, its one carrier; every
    agent flies from and to its own sites."""
    out = tmp_path / "plan.json"
    argv = ["plan", "mixed-fleet", "--score", score, "--iterations", "20000", "--seed", "1"]
    argv += ["--workers", "1"]
    code, _, err = run_cli([*argv, "-o", str(out)], capsys)
    assert code == 0, err
    code, violations, summary = run_cli(["check", "mixed-fleet", str(out)], capsys)
    assert code == 0 and violations == "" and summary.startswith("valid"), violations
    assert_served_by_carriers(mixed, read_plan(out))


@pytest.mark.parametrize(
    ("method", "budget"),
    [
        ("cpsat", {"work_limit": 1.0, "workers": 1}),
        pytest.param("milp", {"node_limit": 1}, marks=pytest.mark.slow),
    ],
)
def test_the_exact_methods_plan_for_the_mixed_fleet(
    method: str, budget: dict[str, float], mixed: Scenario
) -> None:
    """MILP and CP-SAT plan for the bundled mixed fleet under a deterministic budget (node or
    work limit): each agent's own speed, endurance, sites and sensors, a plan the checker
    passes. (The MILP's root cut rounds make it a slow test.)"""
    res = plan(mixed, method, **budget)
    assert res.plan is not None and str(res.status) in ("feasible", "optimal")
    assert_served_by_carriers(mixed, res.plan)


def assert_served_by_carriers(mixed: Scenario, plan: Plan) -> None:
    """The plan passes the checker; a1 and a2, which require the thermal sensor, are loitered
    at only by uav2, its one carrier; every agent flies from and to its own sites."""
    assert check_plan(mixed, plan).valid
    loiter = {a.node: a.loiter for a in mixed.areas_of_interest if a.sensor == "thermal"}
    held = {
        (ap.name, w.node)
        for ap in plan.agents
        for w in ap.waypoints
        if w.node in loiter and w.wait >= loiter[w.node] - 1e-6
    }
    assert held == {("uav2", "a1"), ("uav2", "a2")}
    for k, ap in enumerate(plan.agents):
        ends = (ap.waypoints[0].node, ap.waypoints[-1].node)
        assert ends == (mixed.launch_of(k), mixed.recovery_of(k))
