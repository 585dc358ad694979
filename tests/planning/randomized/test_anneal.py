"""The annealer (feint.planning.randomized.anneal), the randomized method's default
``score="disclosure"``: every route flown, its stats, its budgets; and the dispatcher."""

from __future__ import annotations

import dataclasses

import pytest

from feint.core import clock
from feint.core.errors import FeintError
from feint.core.graph import build_graph
from feint.core.params import RandomizedSearchParams
from feint.core.scenario import load_scenario
from feint.evaluation.check import check_plan
from feint.planning.randomized import solve
from feint.planning.randomized.anneal import DeceptiveStats, solve_deceptive, unflown_routes
from feint.planning.randomized.paths import RandomizedStats, solve_randomized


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
    assert res.stats.states == 60_000 and res.stats.runs == 3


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
    """The randomized method's dispatcher runs Algorithm 3.1 for ``score="thesis"`` and the
    annealer by default, each with its own stats."""
    toy = load_scenario("toy-game")
    graph = build_graph(toy)
    budget = {"iterations": 3000, "seed": 4, "workers": 1}
    thesis = solve(toy, RandomizedSearchParams(score="thesis", **budget), graph)
    direct = solve_randomized(toy, graph=graph, **budget)
    assert thesis.plan is not None and direct.plan is not None
    assert thesis.plan.agents == direct.plan.agents
    assert isinstance(thesis.stats, RandomizedStats)
    default = solve(toy, RandomizedSearchParams(**budget), graph)
    assert isinstance(default.stats, DeceptiveStats)
    direct = solve_deceptive(toy, graph=graph, **budget)
    assert default.plan is not None and direct.plan is not None
    assert default.plan.agents == direct.plan.agents


def test_the_plan_file_keeps_the_randomized_methods_keys(charles: object) -> None:
    """The annealer's own counters go into the plan file under the keys of the randomized
    method's solver block, in its order, and Algorithm 3.1's fields are not inherited."""
    res = solve_deceptive(charles, seed=3, iterations=4_000, workers=1)
    stats = res.stats
    assert isinstance(stats, DeceptiveStats)
    keys = list(stats.to_dict())
    assert keys[:7] == [
        "candidates",
        "met_endurance",
        "met_spacing",
        "first_feasible",
        "improvements",
        "correlation",
        "workers",
    ]
    assert stats.to_dict()["candidates"] == stats.states == 4_000
    assert stats.to_dict()["met_spacing"] == stats.spacing_passes
    assert res.plan is not None and res.plan.solver["first_feasible"] == stats.first_feasible_run
    assert not hasattr(stats, "chunk_size") and not hasattr(stats, "counters")
    assert stats.headline()[0] == "candidates 4000"


def test_a_time_budget_turns_strict_after_a_quarter_of_it() -> None:
    """toy-game cannot fly both routes at T_max = 4: on a clock that advances 1 s per reading,
    an 8-s budget (from 1 s, deadline 9 s) has its quarter gone after the first symmetric run
    (read at 3 s) and turns strict, well before PATIENCE runs; the strict runs go on while the
    reading before each round is before the deadline, one run per worker per round."""
    toy = load_scenario("toy-game")
    with clock.use(clock.SteppingClock(step=1.0)):
        res = solve_deceptive(toy, seed=1, time_limit=8.0, workers=1, moves=2_000)
    assert res.termination == "time_limit"
    stats = res.stats
    assert isinstance(stats, DeceptiveStats)
    # readings: t0 = 1; round 1 at 2 (symmetric; the lateness check at 3 turns strict);
    # strict rounds at 4, 5, 6, 7, 8; the reading at 9 ends the search
    assert stats.strict and stats.runs == 6
    assert stats.first_feasible_run == 2 and stats.dropped_routes == ["deception-1"]


@pytest.mark.parametrize("moves", [0, -3])
def test_moves_below_one_are_refused_by_name(moves: int) -> None:
    with pytest.raises(FeintError) as info:
        solve_deceptive(load_scenario("toy-game"), iterations=100, moves=moves)
    assert info.value.field == "moves"
