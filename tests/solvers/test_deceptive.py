"""The deceptive planner (the randomized method's default ``--score disclosure``)."""

from __future__ import annotations

import dataclasses

import pytest

from feint.core.graph import build_graph
from feint.core.scenario import load_scenario
from feint.evaluation.check import check_plan
from feint.planning.methods import plan
from feint.planning.randomized.anneal import DeceptiveStats, solve_deceptive, unflown_routes
from feint.planning.randomized.paths import solve_randomized


@pytest.fixture(scope="module")
def charles() -> object:
    return load_scenario("charles-river")


def test_every_route_is_flown_with_low_correlation(charles: object) -> None:
    """On charles-river (room for every route) a short budget flies all seven routes, passes the
    checker, and scores far below the thesis's 10-s figure (0.19) over all of them."""
    res = solve_deceptive(charles, seed=3, iterations=60_000, workers=1)
    assert res.plan is not None and res.status == "feasible"
    assert check_plan(charles, res.plan).valid
    assert unflown_routes(res.plan) == []
    assert set(res.plan.metrics["route_correlation"]) == {n for n, _ in charles.routes()}
    assert res.plan.metrics["correlation"] < 0.19
    assert isinstance(res.stats, DeceptiveStats)
    assert res.stats.routes_flown == res.stats.routes == 7
    assert res.stats.candidates == 60_000 and res.stats.runs == 3


def test_iteration_budget_gives_the_same_plan_on_any_number_of_workers(charles: object) -> None:
    """Twelve runs of 2,000 moves: more than one round of runs, so the rounds' boundary is
    crossed."""
    kw = {"iterations": 24_000, "moves": 2_000}
    one = solve_deceptive(charles, seed=5, workers=1, **kw)
    two = solve_deceptive(charles, seed=5, workers=2, **kw)
    other = solve_deceptive(charles, seed=6, workers=1, **kw)
    assert one.stats.runs == 12  # type: ignore[union-attr]
    assert one.plan is not None and two.plan is not None and other.plan is not None
    assert one.plan.agents == two.plan.agents
    assert one.plan.agents != other.plan.agents


def test_a_fleet_too_small_for_every_route_flies_the_reference_and_says_what_it_gave_away() -> None:
    """toy-game (thesis Fig 3-1) with T_max = 4 and connecting flights counted cannot fly both
    routes: the plan flies the reference (the mission) and reports the deception route as
    dropped; with T_max = 8 it flies both."""
    toy = load_scenario("toy-game")
    short = solve_deceptive(toy, seed=1, iterations=20_000, workers=1)
    assert short.plan is not None and check_plan(toy, short.plan).valid
    assert unflown_routes(short.plan) == ["deception-1"]
    assert short.stats.dropped_routes == ["deception-1"]  # type: ignore[union-attr]
    assert "deception-1 not flown" in short.message
    roomy = dataclasses.replace(
        toy, agents=tuple(dataclasses.replace(a, endurance=8.0) for a in toy.agents)
    )
    full = solve_deceptive(roomy, seed=1, iterations=20_000, workers=1)
    assert full.plan is not None and check_plan(roomy, full.plan).valid
    assert unflown_routes(full.plan) == [] and full.message == ""


def test_the_areas_of_interest_and_the_reference_are_never_parked() -> None:
    """urban-sample at a tight endurance: whatever is dropped, the checker (which requires the
    reference and every area) accepts the plan; nothing is dropped but deception routes."""
    sc = load_scenario("urban-sample")
    tight = dataclasses.replace(
        sc, agents=tuple(dataclasses.replace(a, endurance=2600.0) for a in sc.agents)
    )
    res = solve_deceptive(tight, seed=2, iterations=100_000, workers=2)
    assert res.plan is not None
    assert check_plan(tight, res.plan).valid
    dropped = unflown_routes(res.plan)
    assert dropped and "reference" not in dropped


def test_score_thesis_is_algorithm_3_1_and_disclosure_is_the_default() -> None:
    toy = load_scenario("toy-game")
    g = build_graph(toy)
    thesis = plan(toy, "randomized", graph=g, score="thesis", iterations=3000, seed=4, workers=1)
    direct = solve_randomized(toy, seed=4, iterations=3000, workers=1, graph=g)
    assert thesis.plan is not None and direct.plan is not None
    assert thesis.plan.agents == direct.plan.agents
    default = plan(toy, "randomized", graph=g, iterations=3000, seed=4, workers=1)
    assert isinstance(default.stats, DeceptiveStats)
    assert not isinstance(thesis.stats, DeceptiveStats)
