"""The HiGHS driver (`solve_milp`): subtour modes and Fig 2-19, ``--sum-bound``, the time
objective, thread counts, and Model 2.1, the shortest-path baseline."""

from __future__ import annotations

import itertools
from dataclasses import replace

import pytest

from feint.core.graph import build_graph
from feint.core.scenario import Scenario, load_scenario
from feint.evaluation.check import check_plan
from feint.planning.exact.milp import solve_milp, solve_shortest_path_baseline
from tests.conftest import cross_scenario as cross
from tests.conftest import load


@pytest.mark.parametrize("subtours", ["cuts", "flow"])
@pytest.mark.parametrize(
    "name, objective",
    [("cross", "time"), ("cross", "cost"), ("fig-2-13", "time"), ("fig-2-13", "cost")],
)
def test_sum_bound_keeps_the_optimum(subtours: str, name: str, objective: str) -> None:
    """--sum-bound: the aggregate problem's bound S is at most N times the min–max optimum,
    the reported bound is at least S / N, and the proven optimum is the one found without it;
    the plan passes the checker."""
    sc = load(name)
    # no warm start: the routing start would meet the farthest-element bound on the cross and
    # end the run before the aggregate phase
    plain = solve_milp(sc, objective=objective, subtours=subtours, warm_start="none")  # type: ignore[arg-type]
    res = solve_milp(
        sc,
        objective=objective,
        subtours=subtours,
        warm_start="none",
        sum_bound=True,  # type: ignore[arg-type]
    )
    assert plain.status == res.status == "optimal", res.solver
    opt = plain.solver["model_objective"]
    assert res.solver["model_objective"] == pytest.approx(opt, rel=2e-4, abs=1e-3)
    assert res.solver["sum_phase"]["termination"] == "optimal"
    s = res.solver["sum_bound"]
    n = len(sc.agents)
    assert n == 2 and s / n <= opt + 1e-4 * max(1.0, abs(opt))
    assert res.solver["bound"] >= s / n - 1e-6 * max(1.0, abs(s))
    assert res.plan is not None and check_plan(sc, res.plan).valid


def test_sum_bound_proves_infeasibility() -> None:
    """An infeasible mission is proved so by the aggregate problem, before the min–max one."""
    sc = cross()
    tight = replace(sc, agents=tuple(replace(a, endurance=5.0) for a in sc.agents))
    res = solve_milp(tight, objective="cost", sum_bound=True)
    assert res.status == "infeasible" and res.plan is None
    assert res.solver["sum_phase"]["termination"] == "infeasible"
    assert res.solver["cut_rounds"] == 0  # the min–max model was never solved


def test_time_objective_is_airborne_time_before_spacing() -> None:
    """On the cross, spacing 30 s forces a launch delay; delays do not change airborne time."""
    sc = cross()
    res = solve_milp(sc, objective="time")
    assert res.plan is not None
    assert max(res.solver["launch_delays"]) > 0
    assert res.plan.metrics["max_flight_time"] == pytest.approx(res.solver["objective"])


def test_thread_counts_may_change_between_solves(cross: Scenario) -> None:
    """HiGHS sizes one thread scheduler per process at its first solve; a later run asking for
    another thread count (``--workers 1`` after a default run, as in a notebook or a test
    session) used to stop with status unknown and no plan. Every run here proves the optimum,
    lazy cuts (LP rounds first, then the MIP) included."""
    values = []
    for workers in (None, 1, 2, 1):
        res = solve_milp(cross, objective="time", subtours="cuts", workers=workers)
        assert res.status == "optimal", (workers, res.solver)
        values.append(res.solver["objective"])
    assert max(values) - min(values) < 1e-6


def test_subtours_none_reproduces_fig_2_19() -> None:
    """Without subtour elimination the cost optimum of charles-river holds cycles detached from
    the routes, along the deception routes: the thesis's trivial cycles, there because their
    cost is negative (a_d < 0). The result is not a plan (``not_found``)."""
    sc = load_scenario("charles-river")
    g = build_graph(sc)
    c = g.cost_among(sc.agents[0], range(g.n))
    res = solve_milp(sc, objective="cost", subtours="none")
    cycles = [cyc for per_agent in res.solver["subtours_found"] for cyc in per_agent]
    assert cycles, "expected the thesis's trivial cycles"
    for cyc in cycles:
        assert all(n.startswith("d") for n in cyc)
        nodes = [g.index[n] for n in (*cyc, cyc[0])]
        assert sum(c[a, b] for a, b in itertools.pairwise(nodes)) < 0
    assert res.status == "not_found"
    assert res.plan is None


@pytest.mark.parametrize("subtours", ["cuts", "flow"])
def test_subtour_elimination_removes_the_cycles(subtours: str) -> None:
    sc = load_scenario("charles-river")
    res = solve_milp(sc, objective="time", subtours=subtours)  # type: ignore[arg-type]
    assert res.status == "optimal" and not any(res.solver["subtours_found"])
    assert res.plan is not None and check_plan(sc, res.plan).valid


def test_model_2_1_skips_the_reference() -> None:
    """Model 2.1, the shortest-path baseline, leaves reference edges unflown."""
    sc = load_scenario("charles-river")
    res = solve_shortest_path_baseline(sc)
    assert res.plan is None and res.draft is not None and not res.draft.feasible
    report = check_plan(sc, replace(res.draft, feasible=True))
    assert any(v.kind == "reference" for v in report.violations)
