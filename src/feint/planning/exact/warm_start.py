"""``warm_start``: the plan handed to the exact solvers — OR-Tools routing's
(:mod:`.incumbent`, the default) or a randomized one (Algorithm 3.1).

:func:`warm_start` runs the randomized planner briefly and reads its walks;
:func:`start_arcs` widens the model's arc set so that it can hold them (the MILP's MIP start
and CP-SAT's hints are set by their drivers); :func:`prefer_warm_start` keeps the start's
plan when the solver ends with none or a worse one.
"""

from __future__ import annotations

import itertools

from feint.core.graph import EnvironmentGraph
from feint.core.params import Objective
from feint.core.plan import Plan
from feint.core.scenario import Scenario
from feint.planning.exact.agents import carries
from feint.planning.exact.models.routing import RoutingData
from feint.planning.exact.walks import Routes, routes_to_plan
from feint.planning.finish import plan_value

#: A warm start: per agent the walk (node indices) and the areas of interest it loiters at.
Start = tuple[list[list[int]], list[set[int]]]


def warm_start(
    scenario: Scenario,
    graph: EnvironmentGraph,
    *,
    seed: int,
    time_limit: float | None,
    workers: int | None,
) -> Start | None:
    """Walks of a randomized plan (Algorithm 3.1, thesis §3.3.2), searched for a fifth of
    ``time_limit`` (at most 2 s) on ``workers`` threads; an agent's loiters are those long
    enough at areas whose sensor it carries."""
    from feint.planning.randomized.paths import solve_randomized

    res = solve_randomized(
        scenario,
        seed=seed,
        time_limit=min(2.0, (time_limit or 10.0) / 5),
        workers=workers,
        graph=graph,
    )
    if res.plan is None:
        return None
    walks, loiters = [], []
    for ap, agent in zip(res.plan.agents, scenario.agents, strict=True):
        areas = {a.node: a.loiter for a in scenario.areas_of_interest if carries(agent, a.sensor)}
        walks.append([graph.index[w.node] for w in ap.waypoints])
        loiters.append(
            {
                graph.index[w.node]
                for w in ap.waypoints
                if w.node in areas and w.wait >= areas[w.node] - 1e-9
            }
        )
    return walks, loiters


def start_values_of(d: RoutingData, start: Start, objective: Objective) -> list[float]:
    """Per agent, the start's airborne time (``time``) or cost (``cost``) in the model's terms."""
    out = []
    for k, (walk, held) in enumerate(zip(*start, strict=True)):
        hops = [(a, b) for a, b in itertools.pairwise(walk) if a != b]
        if objective == "time":
            value = sum(d.time[a, b, k] for a, b in hops)
            value += sum(d.airborne(k).get(v, 0.0) for v in held)
        else:
            value = sum(d.cost[a, b, k] for a, b in hops)
        out.append(float(value))
    return out


def canonical_start(d: RoutingData, start: Start, objective: Objective) -> Start:
    """The start with identical agents relabelled as the models' symmetry scheme expects
    (:func:`feint.planning.exact.models.routing.symmetry_scheme`): agents in the order of the first
    area of interest each loiters at, those loitering nowhere last and by value, largest first.
    Without the relabelling HiGHS would reject the MIP start."""
    if not d.identical_agents or len(d.agents) < 2:
        return start
    walks, loiters = start
    order = {v: q for q, (v, _) in enumerate(d.areas)}
    values = start_values_of(d, start, objective)

    def key(k: int) -> tuple[int, float]:
        first = min((order[v] for v in loiters[k] if v in order), default=len(order))
        return first, -values[k]

    perm = sorted(d.agents, key=key)
    return [walks[k] for k in perm], [loiters[k] for k in perm]


def start_arcs(start: Start | None) -> list[tuple[int, int]]:
    """The arcs a warm start flies: added to the model's arc set so that it can hold them."""
    return [a for w in (start[0] if start else []) for a in itertools.pairwise(w)]


def start_fits(d: RoutingData, start: Start) -> bool:
    """Whether every agent's walk of the start runs from its own launch node to its own
    recovery node and loiters only where it carries the area's sensor."""
    walks, loiters = start
    return len(walks) == len(d.agents) and all(
        bool(walks[k])
        and (walks[k][0], walks[k][-1]) == (d.start(k), d.end(k))
        and all(d.may_loiter(v, k) for v in loiters[k])
        for k in d.agents
    )


def start_holds(scenario: Scenario, start: Start, graph: EnvironmentGraph) -> bool:
    """Whether the start's plan breaks no rule but spacing (which the spacing step restores:
    at worst the agents launch one after the other). A start that breaks another rule is
    dropped, so that it never stands in for the solver or claims a proof."""
    from feint.evaluation.check import check_plan

    plan = start_plan(scenario, start, graph, "start")
    report = check_plan(scenario, plan, graph)
    return all(v.kind in ("spacing", "flag") for v in report.violations)


def start_plan(scenario: Scenario, start: Start, graph: EnvironmentGraph, method: str) -> Plan:
    """The warm start's walks timed at full speed, launched together."""
    return routes_to_plan(scenario, graph, Routes.connected(*start), method)


def prefer_warm_start(
    scenario: Scenario,
    plan: Plan | None,
    graph: EnvironmentGraph,
    start: Start | None,
    objective: Objective,
    method: str,
) -> tuple[Plan | None, str | None]:
    """The warm start's plan replaces the solver's when the solver has none (stopped before
    its first incumbent, or the start did not fit the model: ``warm_start`` ``incompatible``)
    or when it is worth less: a run with a warm start never returns less than the start.

    Returns the plan and which one it is: ``"warm_start"`` (then it is not proven optimal),
    ``"solver"``, or None without a warm start.
    """
    if start is None:
        return plan, None
    theirs = start_plan(scenario, start, graph, method)
    take = plan is None or plan_value(scenario, theirs, graph, objective) < plan_value(
        scenario, plan, graph, objective
    )
    return (theirs, "warm_start") if take else (plan, "solver")
