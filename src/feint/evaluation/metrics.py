"""Metrics of a plan (docs/formats.md §3): the eq. 3.1 correlation score and the airborne times.

Observers record ``(s(u), depart_u)`` and ``(s(v), arrive_v)`` whenever an agent flies a route
edge; ρ_r is the Pearson correlation of a route's observations (thesis eq. 3.1, §3.3.3) and the
plan's ``correlation`` is Σ L_r·|ρ_r| / Σ L_r over the routes that qualify. The computation is the
kernel :func:`feint._kernels.correlation.route_correlations`, the same one the randomized planner
scores candidates with.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from feint._kernels.correlation import route_correlations
from feint.core.arrays import plan_arrays
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.plan import Plan
from feint.core.report import Report
from feint.core.scenario import Scenario
from feint.evaluation.observers import disclosure, plan_passes, seen_edges


def correlations(
    scenario: Scenario, plan: Plan, graph: EnvironmentGraph | None = None
) -> tuple[float, dict[str, float]]:
    """The plan's ``correlation`` and ρ_r of every qualifying route (signed).

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> sc = load_scenario("toy-game")
    >>> correlations(sc, Plan(sc.name, "manual", agents=()))
    (1.0, {})
    """
    graph = graph if graph is not None else build_graph(scenario)
    pos, s, length, names = graph.route_arrays()
    arr = plan_arrays(plan, graph)
    if (arr.node < 0).any() or not names:
        return 1.0, {}
    total, rho = route_correlations(arr.node, arr.arrive, arr.depart, arr.start, pos, s, length)
    per_route = {name: float(r) for name, r in zip(names, rho) if not math.isnan(r)}
    return float(total), per_route


def observations(
    scenario: Scenario, plan: Plan, graph: EnvironmentGraph | None = None
) -> dict[str, list[tuple[int, float, float]]]:
    """What the observers record (docs/formats.md §3), per route name: ``(agent, s, t)``, two
    per pass, from :func:`feint.evaluation.observers.plan_passes` (the one observation model)."""
    ps = plan_passes(scenario, plan, graph)
    out: dict[str, list[tuple[int, float, float]]] = {name: [] for name in ps.names}
    for r, a, s_pair, t_pair in zip(ps.route, ps.agent, ps.s, ps.t, strict=True):
        rows = out[ps.names[r]]
        rows.append((int(a), float(s_pair[0]), float(t_pair[0])))
        rows.append((int(a), float(s_pair[1]), float(t_pair[1])))
    return out


def route_costs(
    scenario: Scenario, plan: Plan, graph: EnvironmentGraph | None = None
) -> list[float]:
    """Each agent's Problem 2 cost Σ c_ij over the legs it flies (thesis §2.2); a wait costs 0."""
    graph = graph if graph is not None else build_graph(scenario)
    out = []
    for k, ap in enumerate(plan.agents):
        agent = scenario.agents[k] if k < len(scenario.agents) else scenario.agents[0]
        nodes = [graph.index[w.node] for w in ap.waypoints]
        cost = sum(graph.cost(a, b, agent) for a, b in itertools.pairwise(nodes) if a != b)
        out.append(float(cost))
    return out


@dataclass(frozen=True)
class PlanMetrics(Report):
    """The ``metrics`` of a plan file (docs/formats.md §2–3): the largest and each agent's
    airborne time (s), the largest Problem 2 route cost, the plan's correlation (eq. 3.1) and ρ_r
    of every qualifying route, the share of each route's edges flown, and each static
    adversary's ambush success at q = 1 (thesis §3.2)."""

    max_flight_time: float
    flight_times: tuple[float, ...]
    max_route_cost: float
    correlation: float
    route_correlation: Mapping[str, float]
    route_coverage: Mapping[str, float]
    disclosure: Mapping[str, float]

    def to_dict(self) -> dict[str, Any]:
        """The ``metrics`` mapping a plan file holds, in its key order (numbers as computed:
        the plan file turns a non-finite one into null)."""
        return {
            "max_flight_time": self.max_flight_time,
            "flight_times": list(self.flight_times),
            "max_route_cost": self.max_route_cost,
            "correlation": self.correlation,
            "route_correlation": dict(self.route_correlation),
            "route_coverage": dict(self.route_coverage),
            "disclosure": dict(self.disclosure),
        }


def plan_metrics(
    scenario: Scenario, plan: Plan, graph: EnvironmentGraph | None = None
) -> PlanMetrics:
    """The ``metrics`` of docs/formats.md §2–3 (:class:`PlanMetrics`).

    ``route_coverage`` is the share of each route's edges flown; ``disclosure`` each static
    adversary's ambush success at q = 1 (:func:`feint.evaluation.observers.disclosure`, thesis
    §3.2).

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> sc = load_scenario("toy-game")
    >>> plan_metrics(sc, Plan(sc.name, "manual", agents=())).route_coverage
    {'reference': 0.0, 'deception-1': 0.0}
    """
    graph = graph if graph is not None else build_graph(scenario)
    total, per_route = correlations(scenario, plan, graph)
    ps = plan_passes(scenario, plan, graph)
    share = seen_edges(ps) / [max(int(e), 1) for e in ps.edges]
    airborne = tuple(a.airborne for a in plan.agents)
    known = all(w.node in scenario.nodes for a in plan.agents for w in a.waypoints)
    costs = route_costs(scenario, plan, graph) if known else []
    return PlanMetrics(
        max_flight_time=max(airborne, default=0.0),
        flight_times=airborne,
        max_route_cost=max(costs, default=0.0),
        correlation=total,
        route_correlation=per_route,
        route_coverage={n: float(v) for n, v in zip(ps.names, share, strict=True)},
        disclosure=disclosure(ps),
    )


__all__ = ["PlanMetrics", "correlations", "observations", "plan_metrics", "route_costs"]
