"""The exact methods' primal side and bounds (`feint.planning.exact.incumbent`), the undirected
formulation (`feint.planning.exact.models.undirected`) and the options that choose them."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from feint.core.errors import FeintError
from feint.core.graph import build_graph
from feint.core.instances import euclidean_instance
from feint.core.params import MilpParams
from feint.evaluation.check import check_plan
from feint.planning.exact.cpsat import solve_cpsat
from feint.planning.exact.incumbent import ShortestPaths, farthest_element_bound, routing_start
from feint.planning.exact.milp import solve_milp
from feint.planning.exact.models.routing import routing_data
from feint.planning.exact.walks import Routes, routes_to_plan
from feint.planning.finish import finalize_plan, plan_value
from tests.conftest import load


@pytest.mark.parametrize(
    "name, agents, objective",
    [
        ("cross", 2, "time"),
        ("cross", 2, "cost"),
        ("fig-2-13", 2, "cost"),
        ("charles-river", 2, "cost"),
        ("charles-river", 5, "time"),
        ("urban-sample", 3, "cost"),
    ],
)
def test_routing_start_is_a_plan_within_endurance(name: str, agents: int, objective: str) -> None:
    """The routing start covers every reference edge and area of interest within endurance:
    its walks, timed at full speed and launched together, break no rule but spacing (which the
    spacing step then restores)."""
    sc = load(name).with_agent_count(agents)
    g = build_graph(sc)
    d = routing_data(sc, g)
    start = routing_start(sc, g, d, objective, None)  # type: ignore[arg-type]
    assert start is not None
    plan = routes_to_plan(sc, g, Routes.connected(*start), "milp")
    _, report = finalize_plan(sc, plan, g)
    assert {v.kind for v in report.violations} <= {"spacing"}, report.violations[:3]


@pytest.mark.parametrize("name, objective", [("cross", "time"), ("fig-2-13", "time")])
def test_farthest_element_bound_is_below_the_optimum(
    name: str, objective: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The farthest-element round trip bounds from below the optimum proved without it."""
    import feint.planning.exact.prepare as prepare_mod

    sc = load(name)
    g = build_graph(sc)
    d = routing_data(sc, g)
    floor = farthest_element_bound(sc, d, ShortestPaths.of(d, g), objective)  # type: ignore[arg-type]
    monkeypatch.setattr(prepare_mod, "farthest_element_bound", lambda *a, **kw: None)
    res = solve_milp(sc, objective=objective, warm_start="none")  # type: ignore[arg-type]
    assert res.status == "optimal" and res.solver.get("floor") is None and floor is not None
    assert 0 < floor <= res.objective + 1e-6  # type: ignore[operator]


def test_farthest_element_bound_needs_nonnegative_costs() -> None:
    """Problem 2 with negative deception costs has no such bound (a walk gains by shuttling)."""
    sc = load("charles-river")
    g = build_graph(sc)
    d = routing_data(sc, g)
    assert farthest_element_bound(sc, d, ShortestPaths.of(d, g), "cost") is None
    assert farthest_element_bound(sc, d, ShortestPaths.of(d, g), "time") is not None


@pytest.mark.parametrize("method", ["milp", "cpsat"])
def test_a_tight_farthest_element_bound_proves_the_start(method: str) -> None:
    """One point far out: its round trip bounds the min–max optimum, the routing start (its
    local descent, without a time limit) meets it within the gap and both exact methods return
    it proven, checked, without a solve (the node and work limits only guard against a solve
    that would not end)."""
    sc = euclidean_instance(30, agents=4, seed=3, far=True)
    if method == "milp":
        res = solve_milp(sc, objective="time", node_limit=100)
    else:
        res = solve_cpsat(sc, objective="time", work_limit=1.0)
    assert res.status == "optimal" and res.solver["incumbent"] == "warm_start"
    assert res.plan is not None and check_plan(sc, res.plan).valid
    far = sc.nodes["c29"]
    depot = sc.nodes["c0"]
    trip = 2 * ((far[0] - depot[0]) ** 2 + (far[1] - depot[1]) ** 2) ** 0.5
    assert res.bound == pytest.approx(trip, rel=1e-6)
    assert res.objective is not None and trip <= res.objective <= trip * (1 + 1e-4)  # the gap


def test_cpsat_returns_a_plan_no_worse_than_the_start(monkeypatch: pytest.MonkeyPatch) -> None:
    """A min–max instance of 40 points and 3 agents that CP-SAT does not prove within its
    work limit (deterministic time, one worker): it returns a checked plan, never one worse
    than the routing start it was handed."""
    import feint.planning.exact.prepare as prepare_mod

    starts = []

    def record(*args: object, **kw: object) -> object:
        starts.append(routing_start(*args, **kw))  # type: ignore[arg-type]
        return starts[-1]

    monkeypatch.setattr(prepare_mod, "routing_start", record)
    sc = euclidean_instance(40, agents=3, seed=2)
    g = build_graph(sc)
    res = solve_cpsat(sc, objective="time", work_limit=0.5, graph=g)
    assert len(starts) == 1 and starts[0] is not None
    start = routes_to_plan(sc, g, Routes.connected(*starts[0]), "x")  # type: ignore[misc]
    assert res.plan is not None and check_plan(sc, res.plan).valid
    assert res.status == "feasible" and res.termination == "iteration_limit"
    assert res.solver["warm_start"] == "hinted"
    assert res.objective is not None and res.objective <= plan_value(sc, start, g, "time") + 1e-6


def test_only_a_start_that_holds_is_kept() -> None:
    """A start is kept only when it breaks no rule but spacing: the routing start holds, a
    start that skips the reference does not; and with an endurance no plan meets there is no
    start, and the model proves infeasibility (exit 4)."""

    from feint.planning.exact.warm_start import start_holds

    sc = load("cross")
    g = build_graph(sc)
    d = routing_data(sc, g)
    start = routing_start(sc, g, d, "time", None)
    assert start is not None and start_holds(sc, start, g)
    home = g.index["H"]
    assert not start_holds(sc, ([[home], [home]], [set(), set()]), g)
    tight = replace(sc, agents=tuple(replace(a, endurance=5.0) for a in sc.agents))
    res = solve_milp(tight, objective="time")
    assert res.status == "infeasible" and res.plan is None


@pytest.mark.parametrize(
    "name, objective",
    [("cross", "time"), ("cross", "cost"), ("fig-2-13", "time"), ("fig-2-13", "cost")],
)
def test_undirected_formulation_proves_the_directed_optimum(name: str, objective: str) -> None:
    """The two formulations model one problem: the same proved optimum, plans that pass the
    checker."""
    sc = load(name)
    runs = [
        solve_milp(sc, objective=objective, formulation=f, warm_start="none")  # type: ignore[arg-type]
        for f in ("directed", "undirected")
    ]
    for res in runs:
        assert res.status == "optimal", res.solver
        assert res.plan is not None and check_plan(sc, res.plan).valid
    assert runs[1].objective == pytest.approx(runs[0].objective, rel=2e-4, abs=1e-3)
    assert runs[1].solver["formulation"] == "undirected"


def test_undirected_formulation_on_a_tour() -> None:
    """One agent through 25 random points, undirected: the tour's length is proved, and
    the routing start is handed over as a MIP start the model accepts."""
    sc = euclidean_instance(25, seed=4)
    res = solve_milp(sc, objective="time", formulation="undirected")
    directed = solve_milp(sc, objective="time", formulation="directed", warm_start="none")
    assert directed.solver["formulation"] == "directed"
    assert res.status == directed.status == "optimal"
    assert res.objective == pytest.approx(directed.objective, rel=2e-4)
    assert res.solver["warm_start"] == "accepted"
    assert res.plan is not None and check_plan(sc, res.plan).valid


def test_options_are_checked() -> None:
    """A value outside an option's choices names the parameter; the undirected model has no
    subtour variants."""
    with pytest.raises(FeintError, match="^warm_start: "):
        MilpParams(warm_start="yes")  # type: ignore[arg-type]
    with pytest.raises(FeintError, match="^formulation: "):
        MilpParams(formulation="columns")  # type: ignore[arg-type]
    with pytest.raises(FeintError, match="^subtours: none needs formulation directed"):
        solve_milp(load("cross"), formulation="undirected", subtours="none")


@pytest.mark.parametrize("method", ["milp", "cpsat"])
def test_a_solver_plan_that_breaks_a_rule_gives_way_to_the_start(
    method: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """When the solver's plan, cheaper than the start, fails the checker once spaced, the
    run returns the start's plan, checked, not the failure (exit 3 only when both fail)."""
    import feint.planning.exact.drive as drive_mod
    from feint.core.result import SolveResult, Status

    calls: list[str] = []
    real = drive_mod.finish

    def broken_first(*args: object, **kw: object) -> SolveResult:
        calls.append(str(kw["termination"]))
        if len(calls) == 1:  # the solver's plan fails the checker
            return SolveResult(method, Status.NOT_FOUND, kw["termination"], stats=kw["stats"])  # type: ignore[arg-type]
        return real(*args, **kw)  # type: ignore[arg-type]

    monkeypatch.setattr(drive_mod, "finish", broken_first)
    sc = load("fig-2-13")
    solve = solve_milp if method == "milp" else solve_cpsat
    res = solve(sc, objective="cost")
    assert len(calls) == 2 and res.solver["incumbent"] == "warm_start"
    assert res.status == "feasible" and res.plan is not None and check_plan(sc, res.plan).valid


def test_one_agent_minimises_its_own_value() -> None:
    """With one agent each model's objective is that agent's value itself (no w and no dense
    row w ≥ T), and an endurance no walk of the model can reach writes no row; two agents
    keep the min–max w."""
    from feint.planning.exact.models.routing import build_routing_model
    from feint.planning.exact.models.undirected import EdgeData, build_undirected_model

    for agents in (1, 2):
        sc = euclidean_instance(8, agents=agents, seed=2)
        d = routing_data(sc, build_graph(sc))
        for m in (build_routing_model(d, "time", "cuts"), build_undirected_model(EdgeData.of(d))):
            assert (m.component("w") is None) == (agents == 1)
            assert len(m.endurance) == 0
    sc = euclidean_instance(8, seed=2)
    bounded = replace(sc, agents=tuple(replace(a, endurance=5000.0) for a in sc.agents))
    m = build_undirected_model(EdgeData.of(routing_data(bounded, build_graph(bounded))), "time")
    assert len(m.endurance) == 1


def test_two_detached_cycles_also_cut_the_walks_far_side() -> None:
    """As the textbook loop cuts every component, the depot's too: with two detached cycles
    holding required nodes the rest beyond the walk gets its own row; with one it would be a
    copy of the cycle's and is not added."""
    from feint.planning.exact.models.undirected import EdgeData, build_undirected_model
    from feint.planning.exact.separation import separate_integer_undirected

    sc = euclidean_instance(9, seed=2)
    d = routing_data(sc, build_graph(sc))
    e = EdgeData.of(d)
    a, b, *c = (i for i in range(d.n) if i != d.source)
    walk = (d.source, a, b, d.source)
    rest = frozenset(c)
    m = build_undirected_model(e, "time")
    two = Routes((walk,), (((*c[:3], c[0]), (*c[3:], c[3])),), (frozenset(),))
    assert separate_integer_undirected(m, e, two) == 3
    assert (None, rest, None) in m.cut_log
    m = build_undirected_model(e, "time")
    one = Routes((walk,), (((*c, c[0]),),), (frozenset(),))
    assert separate_integer_undirected(m, e, one) == 1
    assert [s for _, s, _ in m.cut_log] == [rest]


@pytest.mark.parametrize(
    "case, subtours, expected",
    [
        ("tour", "cuts", "undirected"),
        ("tour", "flow", "directed"),
        ("two-agent tour", "cuts", "directed"),
        ("streets", "cuts", "directed"),
    ],
)
def test_auto_formulation_is_undirected_only_for_one_agents_tour(
    case: str, subtours: str, expected: str
) -> None:
    """``--formulation auto`` (the default) runs the undirected model for one agent over a
    complete arc set with lazy cuts, the directed model otherwise, and records which."""
    from feint.planning.exact.formulations import resolve

    sc = {
        "tour": euclidean_instance(8, seed=3),
        "two-agent tour": euclidean_instance(8, agents=2, seed=3),
        "streets": load("charles-river").with_agent_count(1),
    }[case]
    d = routing_data(sc, build_graph(sc))
    assert resolve("auto", d, subtours) == expected  # type: ignore[arg-type]
    assert resolve("directed", d, subtours) == "directed"  # type: ignore[arg-type]
    if case == "tour":
        res = solve_milp(sc, objective="time", subtours=subtours)  # type: ignore[arg-type]
        assert res.solver["formulation"] == expected
        assert res.status == "optimal" and res.plan is not None and check_plan(sc, res.plan).valid


@pytest.mark.parametrize(
    "case, expected", [("points", 6.0), ("streets", 3.0), ("short", 2.5), ("unbounded", None)]
)
def test_routing_search_budget_by_graph(
    case: str, expected: float | None, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The start's guided local search gets a quarter of the routing time, at most 6 s over
    a complete arc set (where its plan is the answer) and 3 s over streets (where the MILP
    proves it); no limit, no search."""
    from feint.planning.exact import incumbent

    seen: list[float | None] = []

    def record(sc, d, sp, objective, time_limit, floor=None, stall=math.inf):  # type: ignore[no-untyped-def]
        seen.append(time_limit)
        return None

    monkeypatch.setattr(incumbent, "route_elements", record)
    sc = load("charles-river") if case == "streets" else euclidean_instance(10, agents=3, seed=1)
    g = build_graph(sc)
    d = routing_data(sc, g)
    budget = {"points": 40.0, "streets": 40.0, "short": 10.0, "unbounded": None}[case]
    assert incumbent.routing_start(sc, g, d, "time", budget) is None
    assert seen == [expected]


def test_one_agents_short_descent_falls_back_when_it_finds_nothing(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """One agent over a complete arc set descends for DESCENT_ONE_S; when that limit passes
    before a first solution (a large tour), the descent runs once more with DESCENT_S."""
    from ortools.constraint_solver import pywrapcp

    from feint.planning.exact import incumbent

    limits: list[float] = []
    solve = pywrapcp.RoutingModel.SolveWithParameters

    def first_fails(self, params):  # type: ignore[no-untyped-def]
        limits.append(params.time_limit.ToMilliseconds() / 1000)
        return None if len(limits) == 1 else solve(self, params)

    monkeypatch.setattr(pywrapcp.RoutingModel, "SolveWithParameters", first_fails)
    sc = euclidean_instance(12, seed=5)
    g = build_graph(sc)
    d = routing_data(sc, g)
    seqs = incumbent.route_elements(sc, d, incumbent.ShortestPaths.of(d, g), "time", 60.0)
    assert seqs is not None and len(seqs[0]) == 11
    assert limits == [incumbent.DESCENT_ONE_S, incumbent.DESCENT_S]


def test_sum_bound_helpers_accept_one_agents_model() -> None:
    """One agent's model already minimises its own value: the aggregate objective keeps it,
    and the aggregate bound adds its sum row alone (there is no w to bound)."""
    from feint.planning.exact.models import routing

    sc = euclidean_instance(8, seed=2)
    d = routing_data(sc, build_graph(sc))
    m = routing.build_routing_model(d, "time", "cuts")
    routing.define_sum_objective(m, d, "time")
    assert m.objective.active and m.component("sum_objective") is None
    routing.add_sum_bound(m, d, "time", 100.0)
    assert m.component("sum_bound") is not None and m.component("sum_bound_w") is None
