"""A plain-Python Algorithm 3.1 (thesis §3.3.2): the test oracle and the benchmark baseline.

It follows the listing of Algorithm 3.1 step by step with Python's :class:`random.Random`:
every draw of a candidate is made up front (fragments, assignment, shuffles, orientations),
then the candidate is timed, checked against T_max, laid out as a :class:`~feint.core.plan.Plan` and
— only when within endurance — checked for spacing and scored by the package's one checker and
one metric. It shares no code with the numba kernel besides those, so agreement between the two
(tests compare their distributions) is evidence that both implement the algorithm.
"""

from __future__ import annotations

import math
import random
from dataclasses import replace
from typing import Any

import numpy as np

from feint.core import clock
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.plan import AgentPath, Plan, Waypoint
from feint.core.result import SolveResult, Status, Termination
from feint.core.scenario import FragmentLengths, Scenario
from feint.evaluation.check import check_plan
from feint.evaluation.metrics import correlations
from feint.evaluation.timing import (
    agent_timing,
    endurance_margins,
    fleet_timing,
    flown_as_stated,
    spacing_margin,
)
from feint.planning.finish import finalize_plan
from feint.planning.randomized.paths import RandomizedStats


def _fragments(
    rnd: random.Random, route: tuple[str, ...], dist: FragmentLengths
) -> list[tuple[str, ...]]:
    """Consecutive disjoint fragments of a route; the last is cut at the route's end."""
    out = []
    k = 0
    n_edges = len(route) - 1
    while k < n_edges:
        f = rnd.choices(dist.lengths, weights=dist.probabilities)[0]
        k2 = min(k + f, n_edges)
        out.append(route[k : k2 + 1])
        k = k2
    return out


def draw_candidate(
    scenario: Scenario, rnd: random.Random
) -> list[list[tuple[str, tuple[str, ...] | str]]]:
    """One candidate: per agent, its sequence of elements, each ``("fragment", nodes in flight
    order)`` or ``("area", node)``."""
    rz = scenario.randomized
    elements: list[tuple[str, tuple[str, ...] | str]] = []
    if scenario.reference_route:
        elements += [
            ("fragment", f)
            for f in _fragments(rnd, scenario.reference_route, rz.reference_fragment_edges)
        ]
    for route in scenario.deception_routes:
        if rnd.random() < rz.deception_probability:
            elements += [
                ("fragment", f) for f in _fragments(rnd, route, rz.deception_fragment_edges)
            ]
    elements += [("area", a.node) for a in scenario.areas_of_interest]
    per_agent: list[list[tuple[str, tuple[str, ...] | str]]] = [[] for _ in scenario.agents]
    for el in elements:
        per_agent[rnd.randrange(len(scenario.agents))].append(el)
    for seq in per_agent:
        rnd.shuffle(seq)
        for k, (kind, what) in enumerate(seq):
            if kind == "fragment" and rnd.random() < 0.5:
                seq[k] = (kind, tuple(reversed(what)))
    return per_agent


def lay_out(
    scenario: Scenario, candidate: list[list[tuple[str, Any]]], graph: EnvironmentGraph
) -> Plan:
    """Timed waypoints of a candidate (:func:`draw_candidate`): launch at 0, full speed, loiter
    at areas of interest (step 4's straight flights; :func:`in_vehicle_time` then times step
    5's legs by the vehicles)."""
    loiter = {a.node: a.loiter for a in scenario.areas_of_interest}
    agents = []
    for agent, seq in zip(scenario.agents, candidate, strict=True):
        stops: list[tuple[str, float]] = [(scenario.source, 0.0)]
        for kind, what in seq:
            if kind == "fragment":
                stops += [(n, 0.0) for n in what]
            else:
                stops.append((what, loiter[what]))
        stops.append((scenario.target, 0.0))
        wps: list[Waypoint] = []
        t = 0.0
        for node, wait in stops:
            x, y = scenario.nodes[node]
            if wps and wps[-1].node == node:
                last = wps[-1]
                wps[-1] = Waypoint(node, x, y, last.arrive, last.depart + wait)
                t = last.depart + wait
                continue
            if wps:
                t += graph.dist(wps[-1].node, node) / agent.speed
            wps.append(Waypoint(node, x, y, t, t + wait))
            t += wait
        agents.append(AgentPath(agent.name, tuple(wps)))
    return Plan(scenario.name, "randomized-oracle", tuple(agents))


def in_vehicle_time(scenario: Scenario, plan: Plan) -> Plan:
    """A laid-out candidate retimed by each agent's vehicle, as the kernel times its legs in
    step 5 (:mod:`feint.evaluation.timing`); a point mass's as it is."""
    return replace(plan, agents=tuple(_retimed(scenario, k, p) for k, p in enumerate(plan.agents)))


def _retimed(scenario: Scenario, agent: int, path: AgentPath) -> AgentPath:
    timing = agent_timing(scenario, agent)
    wps = path.waypoints
    if timing is None or len(wps) < 2:
        return path
    arrive, depart, _ = timing.time_path(
        np.array([(w.x, w.y) for w in wps]), [w.depart - w.arrive for w in wps]
    )
    return replace(
        path,
        waypoints=tuple(
            replace(w, arrive=float(a), depart=float(d))
            for w, a, d in zip(wps, arrive, depart, strict=True)
        ),
    )


def _flies_as_stated(scenario: Scenario, plan: Plan) -> bool:
    """The kernel's test of a best candidate (:meth:`~.common.RandomizedProblem.flies`): its
    vehicles fly it keeping the endurance and ΔT, at its stated times within 1 s."""
    from feint.core.errors import FeintError
    from feint.evaluation.fly import fly_plan

    try:
        return flown_as_stated(fly_plan(scenario, replace(plan, feasible=True)))
    except FeintError:  # a leg too short for the acceptance radius: not flown as planned
        return False


def solve_randomized_oracle(
    scenario: Scenario,
    *,
    seed: int = 0,
    iterations: int = 1000,
    graph: EnvironmentGraph | None = None,
) -> SolveResult[RandomizedStats]:
    """Algorithm 3.1 in plain Python for ``iterations`` candidates, with the counters of thesis
    §4.1 (``stats``, a :class:`~feint.planning.randomized.paths.RandomizedStats`). The best plan
    is finalized like every method's."""
    graph = graph if graph is not None else build_graph(scenario)
    rnd = random.Random(seed)
    counters: dict[str, Any] = {
        "candidates": 0,
        "met_endurance": 0,
        "met_spacing": 0,
        "first_feasible": 0,
        "improvements": 0,
        "correlation": 1.0,
    }
    best: Plan | None = None
    best_score = math.inf
    t0 = clock.now()
    # the kernel's margins where agents have a vehicle block (feint.evaluation.timing)
    timings = fleet_timing(scenario)
    limits = [a.endurance - m for a, m in zip(scenario.agents, endurance_margins(timings))]
    margin = spacing_margin(timings) if scenario.spacing > 0 else 0.0
    spaced = replace(scenario, spacing=scenario.spacing + margin)
    vehicles = None if all(t is None for t in timings) else timings
    for it in range(iterations):
        counters["candidates"] += 1
        per_agent = draw_candidate(scenario, rnd)
        plan = lay_out(scenario, per_agent, graph)
        if any(ap.airborne > t for ap, t in zip(plan.agents, limits, strict=True)):
            continue
        counters["met_endurance"] += 1
        plan = in_vehicle_time(scenario, plan)
        if any(ap.airborne > t for ap, t in zip(plan.agents, limits, strict=True)):
            continue  # the turns take the agent over its endurance (the kernel's step 5)
        report = check_plan(spaced, plan, graph)
        if any(v.kind == "spacing" for v in report.violations):
            continue
        counters["met_spacing"] += 1
        if not counters["first_feasible"]:
            counters["first_feasible"] = it + 1
        score, _ = correlations(scenario, plan, graph)
        if score < best_score and (vehicles is None or _flies_as_stated(scenario, plan)):
            best_score, best = score, plan
            counters["improvements"] += 1
    if best is not None:
        counters["correlation"] = best_score
    stats = RandomizedStats(**counters, workers=1)
    out = SolveResult(
        "randomized-oracle",
        Status.NOT_FOUND,
        Termination.ITERATIONS,
        wall_s=clock.now() - t0,
        stats=stats,
    )
    if best is None:
        return out
    final, _ = finalize_plan(scenario, best, graph)
    status = Status.FEASIBLE if final.feasible else Status.NOT_FOUND
    return replace(out, status=status, objective=best_score).with_plan(final)
