"""Recursive value-function methods and exhaustive search (thesis §2.3, Fig 2-13)."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import pytest

from feint.core.errors import FeintError
from feint.core.graph import build_graph
from feint.core.scenario import load_scenario, parse_scenario
from feint.evaluation.check import check_plan
from feint.planning.exhaustive import solve_exhaustive
from feint.planning.methods import plan
from feint.planning.recursive import solve_band, solve_wave


def edges(walk: list[str]) -> set[str]:
    """Stage-to-stage edges of a walk, without the zero-cost launch and recovery legs."""
    inner = [n for n in walk if n not in ("s", "t")]
    return {f"e{a}{b}" for a, b in itertools.pairwise(inner)}


def walk_sets(plan_obj) -> list[set[str]]:  # type: ignore[no-untyped-def]
    return sorted((edges([w.node for w in a.waypoints]) for a in plan_obj.agents), key=sorted)


def test_fig_2_13_recursive_gives_100() -> None:
    """Algorithm 2.2 picks (3, 4) at stage d1 because max(50 + 50, 1 + 1) = 100 < 110."""
    sc = load_scenario("fig-2-13")
    out = plan(sc, "recursive")
    assert out.status == "feasible" and out.plan is not None
    assert out.plan.solver["objective"] == pytest.approx(100)
    assert walk_sets(out.plan) == sorted([{"e13", "e35"}, {"e24", "e46"}], key=sorted)
    assert check_plan(sc, out.plan).valid


def test_fig_2_13_exhaustive_gives_61() -> None:
    """The min–max of totals is 61; of its two optima the balanced one (61 / 61) is returned."""
    sc = load_scenario("fig-2-13")
    out = plan(sc, "exhaustive")
    assert out.plan is not None
    assert out.plan.solver["objective"] == pytest.approx(61)
    assert out.plan.solver["spread"] == pytest.approx(0)
    assert walk_sets(out.plan) == sorted([{"e14", "e45"}, {"e23", "e36"}], key=sorted)
    assert check_plan(sc, out.plan).valid


def test_fig_2_13_recursion_value_is_the_sum_of_stage_maxima() -> None:
    sc = load_scenario("fig-2-13")
    res = solve_band(sc)
    assert res.value == res.stage_sum == pytest.approx(100)
    assert res.per_agent == pytest.approx((100, 2))


def test_fig_2_13_wave_agrees() -> None:
    """Algorithm 2.1 (times in the state) reaches the same 100 on Fig 2-13."""
    sc = load_scenario("fig-2-13")
    res = solve_wave(sc, time_step=5)
    assert res.value == pytest.approx(100)


@pytest.mark.parametrize("agents", [2, 3])
def test_charles_river_plans_pass_the_checker(agents: int) -> None:
    sc = load_scenario("charles-river").with_agent_count(agents)
    out = plan(sc, "recursive")
    assert out.plan is not None and check_plan(sc, out.plan).valid
    assert len(out.plan.agents) == agents
    # every area of interest is loitered at, every reference edge flown
    assert out.plan.feasible


def test_wave_on_charles_river() -> None:
    sc = load_scenario("charles-river")
    out = plan(sc, "recursive", variant="wave")
    assert out.plan is not None and check_plan(sc, out.plan).valid


def test_band_widens_the_state_space() -> None:
    sc = load_scenario("charles-river")
    narrow, wide = solve_band(sc, band=0), solve_band(sc, band=1)
    assert wide.states > narrow.states
    assert wide.value is not None and narrow.value is not None
    assert wide.value <= narrow.value + 1e-9  # more controls can only help the recursion


def test_refusals_name_the_state_count() -> None:
    sc = load_scenario("charles-river")
    with pytest.raises(
        FeintError, match=r"^agents: .*2 or 3 agents, got 4 \(.* states\); use the milp"
    ):
        plan(sc.with_agent_count(4), "recursive")
    with pytest.raises(FeintError, match="^method: exhaustive search over .* walk sets exceeds"):
        plan(sc, "exhaustive")


def test_reference_must_run_between_consecutive_stages() -> None:
    sc = load_scenario("toy-game")
    bad = replace(sc, agents=sc.agents * 2, stages=(("s", "t"), ("y", "z")))
    with pytest.raises(FeintError, match="stages: the target 't' must be in the last stage"):
        plan(bad, "recursive")
    text = """
format: feint-scenario/1
name: skip
nodes: {a: [0, 0], b: [1, 0], c: [2, 0]}
streets: [{nodes: [a, b, c], military: true}]
reference: [a, b, c]
agents: {count: 2, speed: 1, endurance: 100}
stages: [[a], [b, c]]
"""
    sc2 = parse_scenario(text)
    with pytest.raises(FeintError, match="reference edge b-c is not between consecutive stages"):
        solve_band(sc2, graph=build_graph(sc2))


def test_exhaustive_time_objective() -> None:
    """On Fig 2-13 with the time objective every stage walk costs about the same; the result
    is still a valid plan and its value is the agents' largest airborne time."""
    sc = load_scenario("fig-2-13")
    res = solve_exhaustive(sc, objective="time")
    out = plan(sc, "exhaustive", objective="time")
    assert out.plan is not None
    assert res.value == pytest.approx(out.plan.metrics["max_flight_time"])


def test_every_field_reaches_the_recursion(monkeypatch: pytest.MonkeyPatch) -> None:
    """Each field of ``RecursiveParams`` changes what the method does: ``variant`` runs
    Algorithm 2.1 or 2.2, ``band`` widens the band, ``objective`` is the value the recursion
    minimises (Fig 2-13: 100 of cost, 42.36 s of airborne time, the same rows flown) and
    ``time_limit`` is the spacing step's budget."""
    import feint.planning.finish as finish_mod
    from feint.core.params import RecursiveParams

    assert set(RecursiveParams.names()) == {"variant", "band", "objective", "time_limit"}
    sc = load_scenario("fig-2-13")
    cost, time = plan(sc, "recursive"), plan(sc, "recursive", objective="time")
    assert cost.objective == pytest.approx(100) and cost.solver["objective_kind"] == "cost"
    assert time.objective == pytest.approx(2 * math.hypot(100, 50) / 10 + 20)
    assert time.solver["per_agent"] == pytest.approx([time.objective] * 2)
    assert cost.plan is not None and time.plan is not None
    assert walk_sets(time.plan) == walk_sets(cost.plan)
    wave = plan(sc, "recursive", variant="wave")
    assert wave.solver["variant"] == "wave" and wave.solver["states"] > cost.solver["states"]
    wide = plan(load_scenario("charles-river"), "recursive", band=1)
    assert wide.solver["band"] == 1
    assert (
        wide.solver["states"] > plan(load_scenario("charles-river"), "recursive").solver["states"]
    )
    budgets: list[float | None] = []
    real = finish_mod.space_plan

    def space(plan_: object, g: object, spacing: float, time_limit: float | None = None) -> object:
        budgets.append(time_limit)
        return real(plan_, g, spacing, time_limit)  # type: ignore[arg-type]

    monkeypatch.setattr(finish_mod, "space_plan", space)
    plan(sc, "recursive", time_limit=7.0)
    plan(sc, "exhaustive", time_limit=8.0)
    assert budgets == [7.0, 8.0]


def test_exhaustive_objective_is_the_value_searched() -> None:
    """``ExhaustiveParams.objective``: the min–max of the totals' cost (61) or airborne time
    (every walk flies the same length on Fig 2-13)."""
    from feint.core.params import ExhaustiveParams

    assert set(ExhaustiveParams.names()) == {"objective", "time_limit"}
    sc = load_scenario("fig-2-13")
    cost, time = plan(sc, "exhaustive"), plan(sc, "exhaustive", objective="time")
    assert cost.objective == pytest.approx(61)
    assert time.objective == pytest.approx(2 * math.hypot(100, 50) / 10 + 20)


def test_time_objective_counts_the_loiter_of_the_first_visitor() -> None:
    """Under ``time`` the recursion adds an area's loiter to the agent that reaches it first,
    and the plan loiters there with that agent: the recursion's per-agent values are the
    plan's airborne times on a walk set without shared stages."""
    text = """
format: feint-scenario/1
name: loiter
nodes: {s: [0, 0], a: [100, 50], b: [100, -50], t: [200, 0]}
streets: [{nodes: [s, a, t], military: true}, {nodes: [s, b, t]}]
reference: [s, a, t]
areas_of_interest: [{node: b, loiter: 30}]
agents: {count: 2, speed: 10, endurance: 1000}
spacing: 0
stages: [[s], [a, b], [t]]
"""
    sc = parse_scenario(text)
    res = solve_band(sc, objective="time")
    assert res.feasible and res.per_agent is not None
    b = build_graph(sc).index["b"]
    owner = next(k for k, held in enumerate(res.loiters) if b in held)
    assert b in res.walks[owner]
    out = plan(sc, "recursive", objective="time")
    assert out.plan is not None and out.plan.feasible
    airborne = sorted(ap.airborne for ap in out.plan.agents)
    assert sorted(res.per_agent) == pytest.approx(airborne)
    assert max(airborne) == pytest.approx(2 * math.hypot(100, 50) / 10 + 30)
