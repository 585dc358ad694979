"""Model 2.2 as declared (thesis §2.4.2, `feint.planning.exact.models.routing`): the symmetry scheme
for identical agents, and the LP bound of the model with the arc form of the cutsets."""

from __future__ import annotations

import math
from dataclasses import replace

import networkx as nx
import pytest

from feint.core.graph import build_graph
from feint.core.scenario import load_scenario
from feint.evaluation.check import check_plan
from feint.planning.exact.cut_loops import lp_cut_rounds, make_solver
from feint.planning.exact.formulations import Directed
from feint.planning.exact.milp import MilpStats, solve_milp
from feint.planning.exact.models import routing
from feint.planning.exact.models.routing import build_routing_model, routing_data, symmetry_scheme
from feint.planning.exact.separation import seed_component_cuts
from tests.conftest import cross_scenario as cross
from tests.conftest import load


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
    with_scheme = solve_milp(sc, objective=objective)  # type: ignore[arg-type]
    monkeypatch.setattr(routing, "define_symmetry_constraints", lambda m, d, objective: None)
    without = solve_milp(sc, objective=objective)  # type: ignore[arg-type]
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
    lp_cut_rounds(m, Directed(d), make_solver(), None, math.inf, info)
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
