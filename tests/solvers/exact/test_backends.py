"""Exact methods (thesis §2.4): a known-optimum battery on every backend and subtour mode,
Fig 2-19's cycles, Model 2.1, Model 2.3, and a property test across backends."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace
from pathlib import Path

import networkx as nx
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pyomo.contrib.solver.solvers.highs import Highs

from feint.check import check_plan
from feint.graph import build_graph
from feint.metrics import route_costs
from feint.models import routing
from feint.models.routing import build_routing_model, routing_data, symmetry_scheme
from feint.result import SolveResult, Termination
from feint.scenario import Scenario, load_scenario, parse_scenario
from feint.solvers.exact.cpsat import solve_cpsat
from feint.solvers.exact.milp import (
    MilpStats,
    lp_cut_rounds,
    solve_milp,
    solve_shortest_path_baseline,
)
from feint.solvers.exact.separation import seed_component_cuts
from feint.solvers.exact.walks import splice
from feint.solvers.randomized import solve_randomized
from feint.solvers.spacing import space_plan
from tests.conftest import CROSS_YAML, make_plan

BACKENDS = ["milp-cuts", "milp-flow", "cpsat"]


def solve(backend: str, sc: Scenario, objective: str, **kw: object) -> SolveResult:
    if backend == "cpsat":
        return solve_cpsat(sc, objective=objective, **kw)  # type: ignore[arg-type]
    return solve_milp(sc, objective=objective, subtours=backend.split("-")[1], **kw)  # type: ignore[arg-type]


def cross() -> Scenario:
    return parse_scenario(CROSS_YAML)


# (scenario, objective, optimum, why)
BATTERY = [
    ("toy-game", "time", 2.0, "one agent must fly Y: two unit edges at 1 m/s"),
    (
        "toy-game",
        "cost",
        3.0,
        "Y at a_r = 2 costs 4; endurance 4 leaves two edges: z-t there and back at a_d = -0.5",
    ),
    (
        "cross",
        "time",
        2 * math.sqrt(5) * 10 + 20,
        "someone flies H-N-H (2 x 223.6 m) and loiters 20 s",
    ),
    (
        "fig-2-13",
        "time",
        (2 * math.hypot(100, 50) + 200) / 10,
        "top row s-1-3-5-t, bottom s-2-4-6-t",
    ),
]


def load(name: str) -> Scenario:
    return cross() if name == "cross" else load_scenario(name)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize(
    "name, objective, optimum, why", BATTERY, ids=[b[0] + "-" + b[1] for b in BATTERY]
)
def test_known_optimum_battery(
    backend: str, name: str, objective: str, optimum: float, why: str
) -> None:
    """Every backend proves the hand-computed optimum, and its plan passes the checker."""
    sc = load(name)
    res = solve(backend, sc, objective, time_limit=60)
    assert res.status == "optimal", (why, res.solver)
    assert res.solver["objective"] == pytest.approx(optimum, abs=2e-3 * max(1.0, optimum) / 10), why
    assert res.plan is not None and res.plan.feasible
    assert check_plan(sc, res.plan).valid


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
    plain = solve_milp(sc, objective=objective, subtours=subtours, time_limit=60)  # type: ignore[arg-type]
    res = solve_milp(
        sc,
        objective=objective,
        subtours=subtours,
        time_limit=60,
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


def test_symmetry_scheme_fixes_areas_and_orders_the_rest() -> None:
    """Identical agents: the j-th area of interest goes to an agent k ≤ j, and the agents
    that can loiter nowhere (k ≥ |V_A|) are ordered by value; different agents: nothing."""
    sc = cross()
    n_areas = len(sc.areas_of_interest)
    four = replace(sc, agents=tuple(replace(sc.agents[0], name=f"u{i}") for i in range(4)))
    d = routing_data(four, build_graph(four))
    fixed, ordered = symmetry_scheme(d)
    areas = [v for v, _ in d.areas]
    assert sorted(fixed) == sorted((areas[j], k) for j in range(n_areas) for k in range(j + 1, 4))
    assert ordered == [(k, k + 1) for k in range(n_areas, 3)]
    slow = replace(sc.agents[1], speed=sc.agents[1].speed / 2)
    mixed = replace(sc, agents=(sc.agents[0], slow))
    assert symmetry_scheme(routing_data(mixed, build_graph(mixed))) == ([], [])


@pytest.mark.parametrize(
    "name, objective", [("cross", "time"), ("cross", "cost"), ("fig-2-13", "cost")]
)
def test_symmetry_breaking_keeps_the_optimum(
    monkeypatch: pytest.MonkeyPatch, name: str, objective: str
) -> None:
    """The optimum with the symmetry scheme is the optimum without it, for three identical
    agents (more agents than one area: fixings and value order both apply)."""
    sc = load(name)
    sc = replace(sc, agents=tuple(replace(sc.agents[0], name=f"u{i}") for i in range(3)))
    with_scheme = solve_milp(sc, objective=objective, time_limit=60)  # type: ignore[arg-type]
    monkeypatch.setattr(routing, "define_symmetry_constraints", lambda m, d, objective: None)
    without = solve_milp(sc, objective=objective, time_limit=60)  # type: ignore[arg-type]
    assert with_scheme.status == without.status == "optimal"
    a, b = with_scheme.solver["model_objective"], without.solver["model_objective"]
    assert a == pytest.approx(b, rel=2e-4, abs=1e-3)
    assert with_scheme.plan is not None and check_plan(sc, with_scheme.plan).valid


def test_arc_cutsets_lift_the_root_bound_and_seed_the_mip() -> None:
    """charles-river, Problem 2, N = 2: the LP cut loop with the arc form of the cutsets (and
    y_t = 1) reaches 336.9; with y_ik on the right-hand side alone it stopped at 304.2. The
    LP stays a relaxation: below the proven optimum 381.43. No deadline, so the loop runs to
    its end whatever the machine's speed."""
    sc = load_scenario("charles-river")
    g = build_graph(sc)
    d = routing_data(sc, g)
    m = build_routing_model(d, "cost", "cuts")
    info = MilpStats()
    lp_cut_rounds(m, d, Highs(), None, math.inf, info)
    assert info.lp_bound is not None and 330.0 < info.lp_bound <= 381.43
    assert info.lp_rounds > 1 and info.cuts_added == len(m.cut_log)
    assert any(isinstance(rhs, tuple) for _, _, rhs in m.cut_log)  # arc right-hand sides used
    # then the seeds: sets flown in full by the LP point, away from the source and the target
    before = len(m.cut_log)
    added = seed_component_cuts(m, d)
    seeded = m.cut_log[before:]
    assert added == len(seeded) > 0
    arcs = nx.Graph(list(d.arcs))
    for _, inside, node in seeded:
        assert d.source not in inside and d.target not in inside and node in inside
        assert nx.is_connected(arcs.subgraph(inside))
    routes = [frozenset(g.index[v] for v in route) for route in sc.deception_routes]
    assert any(r <= inside for r in routes for _, inside, _ in seeded)  # out-and-back routes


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
    res = solve_milp(sc, objective="time", time_limit=30)
    assert res.plan is not None
    assert max(res.solver["launch_delays"]) > 0
    assert res.plan.metrics["max_flight_time"] == pytest.approx(res.solver["objective"])


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("target, area", [("H", "H"), ("E", "E"), ("E", "H")])
def test_loiter_at_the_source_or_target_is_not_airborne(
    backend: str, target: str, area: str
) -> None:
    """docs/formats.md §2 counts airborne time from the first depart to the last arrive, so the plan
    loiters at an area of interest at the source before the take-off and at one at the target
    after the landing. The models count no airborne time for it: the `time` optimum is the one
    without the area, the model's value is the plan's, and the area is covered (the checker
    passes). The old models counted the loiter, overstating the optimum by up to t_v."""
    base = replace(cross(), target=target)
    with_area = replace(base, areas_of_interest=(replace(base.areas_of_interest[0], node=area),))
    without = replace(base, areas_of_interest=())
    res = solve(backend, with_area, "time", time_limit=30)
    ref = solve(backend, without, "time", time_limit=30)
    assert res.status == ref.status == "optimal", res.solver
    assert res.solver["objective"] == pytest.approx(ref.solver["objective"], abs=0.02)
    assert res.solver["model_objective"] == pytest.approx(res.solver["objective"], abs=0.02)
    assert res.plan is not None and check_plan(with_area, res.plan).valid
    loiter = with_area.areas_of_interest[0].loiter
    ends = [ap.waypoints[0 if area != target else -1] for ap in res.plan.agents]
    assert any(w.node == area and w.depart - w.arrive >= loiter - 1e-6 for w in ends)


def test_thread_counts_may_change_between_solves(cross: Scenario) -> None:
    """HiGHS sizes one thread scheduler per process at its first solve; a later run asking for
    another thread count (``--workers 1`` after a default run, as in a notebook or a test
    session) used to stop with status unknown and no plan. Every run here proves the optimum,
    lazy cuts (LP rounds first, then the MIP) included."""
    values = []
    for workers in (None, 1, 2, 1):
        res = solve_milp(cross, objective="time", subtours="cuts", time_limit=30, workers=workers)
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
    res = solve_milp(sc, objective="cost", subtours="none", time_limit=60)
    cycles = [cyc for per_agent in res.solver["subtours_found"] for cyc in per_agent]
    assert cycles, "expected the thesis's trivial cycles"
    for cyc in cycles:
        assert all(n.startswith("d") for n in cyc)
        nodes = [g.index[n] for n in (*cyc, cyc[0])]
        assert sum(c[a, b] for a, b in itertools.pairwise(nodes)) < 0
    assert res.status == "not_found"
    assert res.plan is None


def test_min_cuts_match_networkx() -> None:
    """The separation's SciPy min cuts (`MinCuts`) against `networkx.minimum_cut` on random
    digraphs with capacities in thousandths: the same cut value and the same (smallest) sink
    side, for every sink."""
    import random

    from feint.solvers.exact.separation import MinCuts

    rnd = random.Random(4)
    for _ in range(40):
        n = rnd.randint(3, 9)
        x = {
            (i, j): rnd.randint(1, 1000) / 1000
            for i in range(n)
            for j in range(n)
            if i != j and rnd.random() < 0.35
        }
        cuts = MinCuts(n, x)
        g = nx.DiGraph()
        g.add_nodes_from(range(n))
        g.add_edges_from((i, j, {"capacity": c}) for (i, j), c in x.items())
        for t in range(1, n):
            value, sink = cuts.cut(0, t)
            ref_value, (_, ref_sink) = nx.minimum_cut(g, 0, t)
            assert value == pytest.approx(ref_value, abs=1e-5)
            assert sink == frozenset(ref_sink), (x, t)


def test_splicing_a_subtour_keeps_the_reference_edges() -> None:
    """A detached cycle is spliced in where it is cheapest, but never in place of a reference
    hop: on a line 0 - 1 - 2 with the cycle (5, 6) next to the middle of 0 - 1, replacing that
    hop would be cheapest and would drop the edge (charles-river N = 3, a 60-s run: the plan
    lost r1-r2 and the checker refused it); with {0, 1} kept, the detour leaves from a node and
    comes back."""
    pts = {0: (0.0, 0.0), 1: (10.0, 0.0), 2: (20.0, 0.0), 5: (5.0, 1.0), 6: (5.0, 2.0)}
    dist = {(a, b): math.dist(pts[a], pts[b]) for a in pts for b in pts}
    free = splice([0, 1, 2], (5, 6), dist)
    assert free == [0, 5, 6, 5, 1, 2]  # the hop 0 → 1 replaced: 0 no longer next to 1
    kept = splice([0, 1, 2], (5, 6), dist, frozenset({frozenset((0, 1))}))
    assert any({a, b} == {0, 1} for a, b in itertools.pairwise(kept))
    # next cheapest: in place of the free hop 1 → 2 (+10.1), before out-and-back from 0 (+10.2)
    assert kept == [0, 1, 5, 6, 5, 2]


@pytest.mark.parametrize(
    "objective, endurance, loiters, flies_n",
    [
        ("time", 200.0, frozenset(), False),  # optional loop: only adds airborne time
        ("cost", 200.0, frozenset(), True),  # C-N-C at a_d < 0 lowers the cost: spliced
        ("cost", 60.0, frozenset(), False),  # ... unless it breaks the endurance
        ("time", 200.0, frozenset({"N"}), True),  # holds the agent's area of interest
    ],
)
def test_patching_splices_required_cycles_and_weighs_optional_ones(
    cross: Scenario, objective: str, endurance: float, loiters: frozenset[str], flies_n: bool
) -> None:
    """A time-limited incumbent's walk H-W-C-H with detached cycles C-E-C (reference edge C-E:
    required) and C-N-C (deception edge at a_d = -0.5, area N): the required cycle is always
    spliced, the other by the objective, the endurance and whether the agent loiters at N."""
    from feint.solvers.exact.walks import patch_walk

    sc = replace(cross, cost_deception=-0.5)
    g = build_graph(sc)
    ix = g.index
    agent = replace(sc.agents[0], endurance=endurance)
    reference = frozenset(frozenset((ix[u], ix[v])) for u, v in sc.reference_edges)
    walk = patch_walk(
        [ix["H"], ix["W"], ix["C"], ix["H"]],
        ((ix["C"], ix["E"]), (ix["C"], ix["N"])),
        frozenset(ix[v] for v in loiters),
        g,
        agent,
        reference,
        objective,  # type: ignore[arg-type]
    )
    hops = {frozenset(h) for h in itertools.pairwise(walk)}
    assert walk[0] == walk[-1] == ix["H"]
    assert {frozenset((ix["W"], ix["C"])), frozenset((ix["C"], ix["E"]))} <= hops
    assert (ix["N"] in walk) is flies_n


@pytest.mark.parametrize("subtours", ["cuts", "flow"])
def test_subtour_elimination_removes_the_cycles(subtours: str) -> None:
    sc = load_scenario("charles-river")
    res = solve_milp(sc, objective="time", subtours=subtours, time_limit=60)  # type: ignore[arg-type]
    assert res.status == "optimal" and not any(res.solver["subtours_found"])
    assert res.plan is not None and check_plan(sc, res.plan).valid


def test_model_2_1_skips_the_reference() -> None:
    """Model 2.1, the shortest-path baseline, leaves reference edges unflown."""
    sc = load_scenario("charles-river")
    res = solve_shortest_path_baseline(sc)
    assert res.plan is None and res.draft is not None and not res.draft.feasible
    report = check_plan(sc, replace(res.draft, feasible=True))
    assert any(v.kind == "reference" for v in report.violations)


def test_proven_infeasible(tmp_path: Path) -> None:
    """An endurance below the reference's flight time is proved infeasible by both solvers;
    also by ``--sum-bound``'s aggregate phase, after which ``--write-model`` still writes the
    (infeasible) min–max model."""
    import highspy

    sc = load_scenario("toy-game")
    tight = replace(sc, agents=tuple(replace(a, endurance=1.5) for a in sc.agents))
    assert solve_milp(tight, objective="time").status == "infeasible"
    assert solve_cpsat(tight, objective="time").status == "infeasible"
    two = tight.with_agent_count(2)
    res = solve_milp(two, objective="time", sum_bound=True, write_model=tmp_path / "m.lp")
    assert res.status == "infeasible" and res.solver["sum_phase"]["termination"] == "infeasible"
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.readModel(str(tmp_path / "m.lp"))
    h.run()
    assert h.getModelStatus() == highspy.HighsModelStatus.kInfeasible


@pytest.mark.parametrize("solve_exact, suffix", [(solve_milp, ".mps"), (solve_cpsat, ".pb")])
def test_write_model_checked_before_solving(
    solve_exact: object, suffix: str, tmp_path: Path
) -> None:
    """The Python API checks ``write_model`` as the CLI does, before any solving."""
    from feint.errors import FeintError

    sc = load_scenario("toy-game")
    for bad, what in ((tmp_path / "m.txt", "writes"), (tmp_path / "no" / f"m{suffix}", "folder")):
        with pytest.raises(FeintError, match=what):
            solve_exact(sc, objective="time", write_model=bad)  # type: ignore[operator]
    assert not list(tmp_path.rglob("*"))


def test_spacing_model_delays_only_as_needed(cross: Scenario) -> None:
    """Model 2.3 on three shared points: C (uav1 at 20 s, uav2 at 25 s), (0, -50) where uav1's
    E->H leg crosses S-C (41.18 s vs 20 s) and (-50, 0) where uav2's N->H leg crosses W-C
    (15 s vs 66.18 s). With delta = d1 - d2, ΔT = 30 needs |delta + D| >= 30 for D in
    {-5, 21.18, -51.18}: no delta >= 0 works below 81.18, and delta = -51.18 (uav2 launched
    51.18 s later) is the smallest, binding at (0, -50)."""
    p = make_plan(
        cross,
        [
            [("H", 0, 0), ("W", 10, 10), ("C", 20, 20), ("E", 30, 30), ("H", 52.36, 52.36)],
            [("H", 0, 0), ("S", 15, 15), ("C", 25, 25), ("N", 35, 55), ("H", 77.36, 77.36)],
        ],
        feasible=False,
    )
    g = build_graph(cross)
    spaced = space_plan(p, g, cross.spacing)
    assert spaced.delays[0] == 0.0
    assert spaced.delays[1] == pytest.approx(30 + 30 + math.hypot(100, 50) / 10 - 20, abs=1e-3)
    report = check_plan(cross, replace(spaced.plan, feasible=True))
    assert not [v for v in report.violations if v.kind == "spacing"]
    assert report.spacing_margin >= cross.spacing - 1e-6


def test_spacing_without_delays_in_time_launches_one_after_another(
    cross: Scenario, monkeypatch: pytest.MonkeyPatch
) -> None:
    """When HiGHS returns no delays within the budget, the agents launch in turn, each
    ΔT after the previous one lands: status ``sequential``, and the plan keeps the spacing."""
    from types import SimpleNamespace

    import pyomo.contrib.solver.solvers.highs as highs_mod
    from pyomo.contrib.solver.common.results import SolutionStatus, TerminationCondition

    class OutOfTime:
        def solve(self, *args: object, **kw: object) -> SimpleNamespace:
            return SimpleNamespace(
                termination_condition=TerminationCondition.maxTimeLimit,
                solution_status=SolutionStatus.noSolution,
            )

    monkeypatch.setattr(highs_mod, "Highs", OutOfTime)  # imported by space_plan
    p = make_plan(
        cross,
        [
            [("H", 0, 0), ("W", 10, 10), ("C", 20, 20), ("E", 30, 30), ("H", 52.36, 52.36)],
            [("H", 0, 0), ("S", 15, 15), ("C", 25, 25), ("N", 35, 55), ("H", 77.36, 77.36)],
        ],
        feasible=False,
    )
    spaced = space_plan(p, build_graph(cross), cross.spacing, time_limit=0.5)
    assert spaced.info["status"] == "sequential"
    assert spaced.delays == pytest.approx((0.0, 52.36 + cross.spacing), abs=1e-3)
    report = check_plan(cross, replace(spaced.plan, feasible=True))
    assert not [v for v in report.violations if v.kind == "spacing"]


def test_time_limit_is_shared_between_routing_and_spacing() -> None:
    """``--time-limit`` bounds the whole run: the routing solve ends at 90 % of it and the
    spacing step gets what is left of the whole, at least a floor of 0.05 s."""
    from feint.solvers.exact import budget

    routing, end = budget.deadlines(100.0, 6.0)
    assert routing == pytest.approx(100.0 + (1 - budget.SPACING_SHARE) * 6.0) and end == 106.0
    assert budget.deadlines(100.0, None) == (math.inf, math.inf)
    assert budget.remaining(math.inf) is None
    assert budget.remaining(0.0) == 0.05  # a deadline in the past leaves the floor


@pytest.mark.parametrize("method", ["milp", "cpsat"])
def test_time_limit_keeps_a_share_for_spacing(method: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """A run stopped by its time limit (charles-river N = 2 `cost` is not proved in 6 s; the
    warm start gives it a plan) hands the spacing step a budget within the limit, once, and
    the plan passes the checker. (That the limit holds in wall time is measured in
    ``benchmarks/bench_exact.py``, not asserted here.)"""
    import feint.solvers.finish as finish_mod

    calls: list[float | None] = []  # the spacing budget
    real = finish_mod.space_plan

    def spy(plan: object, g: object, spacing: float, time_limit: float | None = None) -> object:
        calls.append(time_limit)
        return real(plan, g, spacing, time_limit)  # type: ignore[arg-type]

    monkeypatch.setattr(finish_mod, "space_plan", spy)
    sc = load_scenario("charles-river")
    limit = 6.0
    solve_fn = solve_milp if method == "milp" else solve_cpsat
    res = solve_fn(sc, objective="cost", time_limit=limit, warm_start=True)
    assert res.status == "feasible", res.solver
    assert res.solver["incumbent"] in {"solver", "warm_start"}
    assert len(calls) == 1 and calls[0] is not None and calls[0] <= limit
    assert res.plan is not None and check_plan(sc, res.plan).valid


def test_warm_start_plan_stands_in_when_the_solver_has_none(
    cross: Scenario, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A MILP run whose MIP ends with no incumbent and no bound (here: stubbed to end at the
    time limit) returns the warm start's plan, checked and not proven, with the cut loop's LP
    bound and the plan's gap; without a warm start it finds none (exit 3)."""
    import feint.solvers.exact.milp as milp_mod

    monkeypatch.setattr(
        milp_mod, "mip_cut_rounds", lambda *a, **kw: (Termination.TIME_LIMIT, None, None, None)
    )
    res = solve_milp(cross, objective="time", warm_start=True, time_limit=30)
    assert res.status == "feasible" and res.solver["incumbent"] == "warm_start"
    assert res.plan is not None and check_plan(cross, res.plan).valid
    value = max(ap.airborne for ap in res.plan.agents)
    assert res.solver["objective"] == pytest.approx(value)
    lp = res.solver["lp_bound"]
    assert res.solver["bound"] == lp and 0 < lp <= 2 * math.sqrt(5) * 10 + 20 + 1e-6
    assert res.solver["gap"] == pytest.approx((value - lp) / value)
    bare = solve_milp(cross, objective="time", time_limit=30)
    assert bare.status == "not_found" and bare.plan is None
    monkeypatch.undo()
    # unstubbed: the start (one agent stays on the ground at H = s = t, which crashed the
    # start's visit count) is handed over and the optimum proved
    full = solve_milp(cross, objective="time", warm_start=True, time_limit=30)
    assert full.status == "optimal" and full.solver["incumbent"] == "solver"
    assert full.solver["objective"] == pytest.approx(2 * math.sqrt(5) * 10 + 20, abs=1e-3)


def test_warm_start_runs_and_reports() -> None:
    """--warm-start hands the randomized plan to HiGHS (MIP start) and CP-SAT (hints)."""
    sc = load_scenario("charles-river")
    res = solve_milp(sc, objective="time", warm_start=True, time_limit=60)
    assert res.solver["warm_start"] in {"accepted", "rejected", "incompatible"}
    assert res.status == "optimal" and res.solver["incumbent"] == "solver"
    small = load_scenario("fig-2-13")
    cp = solve_cpsat(small, objective="time", warm_start=True, time_limit=30)
    assert cp.solver["warm_start"].startswith("hinted") and cp.status == "optimal"
    ref = solve_milp(small, objective="time", time_limit=30)
    assert cp.solver["objective"] == pytest.approx(ref.solver["objective"], rel=1e-3)


@pytest.mark.slow
def test_cpsat_proves_charles_river_time() -> None:
    """CP-SAT proves the same Problem 1 optimum as the MILP on charles-river (about a minute)."""
    sc = load_scenario("charles-river")
    cp = solve_cpsat(sc, objective="time", time_limit=300)
    milp = solve_milp(sc, objective="time", time_limit=300)
    assert cp.status == milp.status == "optimal"
    assert cp.solver["objective"] == pytest.approx(milp.solver["objective"], abs=0.05)


# ---------------------------------------------------------------------------------------------


@st.composite
def small_scenarios(draw: st.DrawFn) -> Scenario:
    n = draw(st.integers(4, 6))
    pts = draw(
        st.lists(
            st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=n, max_size=n, unique=True
        )
    )
    ids = [f"v{i}" for i in range(n)]
    ref_len = draw(st.integers(1, 2))
    ref = ids[: ref_len + 1]
    areas = draw(st.lists(st.sampled_from(ids[ref_len + 1 :]), max_size=2, unique=True))
    agents = draw(st.integers(1, 2))
    lines = ["format: feint-scenario/1", "name: random", "nodes:"]
    lines += [f"  {i}: [{x * 100}, {y * 100}]" for i, (x, y) in zip(ids, pts)]
    lines += [
        f"streets: [{{nodes: [{', '.join(ref)}], military: true}}]",
        f"reference: [{', '.join(ref)}]",
    ]
    if areas:
        lines.append(
            "areas_of_interest: [" + ", ".join(f"{{node: {a}, loiter: 15}}" for a in areas) + "]"
        )
    lines.append(f"target: {draw(st.sampled_from(ids))}")
    lines.append(f"agents: {{count: {agents}, speed: 10, endurance: 10000}}")
    lines.append("costs: {reference: 2.0, deception: 0}")
    return parse_scenario("\n".join(lines))


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(sc=small_scenarios(), objective=st.sampled_from(["time", "cost"]))
def test_backends_agree_and_bound_the_randomized_planner(sc: Scenario, objective: str) -> None:
    """milp (cuts), milp (flow) and cpsat prove the same optimum; every plan passes the
    checker; the randomized planner's best plan is never better than the proven optimum."""
    results = {b: solve(b, sc, objective, time_limit=30) for b in BACKENDS}
    values = []
    for b, res in results.items():
        assert res.status == "optimal", (b, res.solver)
        assert res.plan is not None and check_plan(sc, res.plan).valid, b
        values.append(res.solver["objective"])
    # CP-SAT's integer times are rounded up to the millisecond
    assert max(values) - min(values) <= 0.02 + 1e-6 * abs(max(values))
    rnd = solve_randomized(sc, seed=1, iterations=3000, workers=1)
    if rnd.plan is not None:
        per_agent = (
            [ap.airborne for ap in rnd.plan.agents]
            if objective == "time"
            else route_costs(sc, rnd.plan)
        )
        assert max(per_agent) >= min(values) - 0.02


def test_written_model_is_the_one_solved_last(tmp_path: Path) -> None:
    """``--write-model``: the MILP file of ``cuts`` (MPS or LP) holds every cutset found, so
    HiGHS re-solving it alone reaches the reported optimum, with exactly ``cuts_added`` rows
    more than the file of ``none``, whose optimum is the thesis's model with its detached
    cycles (Fig 2-19), below the optimum. CP-SAT's binary and text files hold the same model,
    and re-solving it gives the same optimum."""
    import highspy
    from google.protobuf import text_format
    from ortools.sat import cp_model_pb2
    from ortools.sat.python import cp_model

    from feint.models.cpsat import SCALE

    def resolve(path: Path) -> tuple[float, int]:
        h = highspy.Highs()
        h.setOptionValue("output_flag", False)
        assert h.readModel(str(path)) == highspy.HighsStatus.kOk
        h.run()
        assert h.getModelStatus() == highspy.HighsModelStatus.kOptimal
        return h.getInfo().objective_function_value, h.getNumRow()

    sc = cross()
    rows, values = {}, {}
    for subtours, suffix in (("cuts", "mps"), ("cuts", "lp"), ("none", "mps")):
        path = tmp_path / f"{subtours}.{suffix}"
        res = solve_milp(sc, objective="cost", subtours=subtours, write_model=path)  # type: ignore[arg-type]
        values[subtours], rows[subtours, suffix] = resolve(path)
        assert values[subtours] == pytest.approx(res.solver["model_objective"], abs=1e-6)
        if subtours == "cuts":
            assert res.status == "optimal" and res.solver["cuts_added"] > 0
            cuts_added = res.solver["cuts_added"]
        else:
            assert res.solver["subtours_found"] and values["none"] < values["cuts"] - 1
    assert rows["cuts", "mps"] == rows["cuts", "lp"] == rows["none", "mps"] + cuts_added

    res = solve_cpsat(sc, objective="cost", write_model=tmp_path / "m.pb")
    solve_cpsat(sc, objective="cost", write_model=tmp_path / "m.pbtxt")
    binary, text = cp_model_pb2.CpModelProto(), cp_model_pb2.CpModelProto()
    binary.ParseFromString((tmp_path / "m.pb").read_bytes())
    text_format.Parse((tmp_path / "m.pbtxt").read_text(), text)
    assert binary == text and len(binary.variables) > 0
    model = cp_model.CpModel()
    assert model.proto.parse_text_format((tmp_path / "m.pbtxt").read_text())
    solver = cp_model.CpSolver()
    assert solver.solve(model) == cp_model.OPTIMAL
    assert solver.objective_value / SCALE == pytest.approx(res.solver["model_objective"], abs=1e-6)
