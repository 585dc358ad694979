"""What the two generators of the randomized method share: the scenario on the kernels' arrays,
the budget, the plan of a kernel's waypoints and the finish that checks it.

Algorithm 3.1 (:mod:`~feint.planning.randomized.paths`) and the annealer
(:mod:`~feint.planning.randomized.anneal`) read the same :class:`RandomizedProblem`, resolve
their budget by the same rules (:func:`resolve_budget`), report progress as the same fraction
(:meth:`Budget.fraction`) and turn their best waypoints into a checked plan the same way
(:func:`plan_from_arrays`, :func:`finish_plan`).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from feint._kernels.problem import Problem, build_problem
from feint.core import clock
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import RandomizedSearchParams, SpacingRule, usable_cores
from feint.core.plan import AgentPath, Plan, Waypoint
from feint.core.result import Termination
from feint.core.scenario import FragmentLengths, Scenario
from feint.evaluation.timing import (
    LegTiming,
    endurance_margins,
    fleet_timing,
    flown_as_stated,
    spacing_margin,
)
from feint.planning.finish import finalize_plan


@dataclass(frozen=True, eq=False)
class RandomizedProblem:
    """A scenario and its Algorithm 3.1 parameters on plain arrays, built once per search.

    The kernels work on the *local* nodes only — the routes', the areas of interest, the source
    and the target, the only nodes a candidate visits — so their arrays grow with the routes,
    not with the graph; ``nodes[k]`` is the graph index of local node ``k``.
    """

    graph: EnvironmentGraph
    nodes: np.ndarray
    arrays: Problem
    #: the scenario, for the flight of a candidate (:meth:`flies`)
    scenario: Scenario | None = None

    @property
    def n_agents(self) -> int:
        return int(self.arrays.speed.shape[0])

    @property
    def max_waypoints(self) -> int:
        """The most waypoints a candidate can have: the size of the kernel's best-plan buffers."""
        return self.arrays.max_wp

    def flies(
        self, node: np.ndarray, arrive: np.ndarray, depart: np.ndarray, start: np.ndarray
    ) -> bool:
        """Whether the vehicles fly a kernel's candidate (graph node indices) keeping the
        endurance and ΔT on the flown timing and tracks (:func:`~feint.evaluation.fly.fly_plan`,
        what ``feint fly`` judges) and at its stated times within
        :data:`~feint.evaluation.timing.STATED_SLIP`
        (:func:`~feint.evaluation.timing.flown_as_stated`): the generators keep a best
        candidate only if they do. True where no agent has a vehicle block (a point mass flies
        its plan as stated)."""
        sc = self.scenario
        if sc is None or self.arrays.turn_of.max() < 0:
            return True
        from feint.core.errors import FeintError
        from feint.evaluation.fly import fly_plan

        plan = plan_from_arrays(sc, self.graph, node, arrive, depart, start, seed=0)
        try:
            return flown_as_stated(fly_plan(sc, replace(plan, feasible=True)))
        except FeintError:  # a leg too short for the acceptance radius: not flown as planned
            return False


def _cdf(dist: FragmentLengths) -> tuple[np.ndarray, np.ndarray]:
    vals = np.array(dist.lengths, dtype=np.int64)
    cdf = np.cumsum(np.array(dist.probabilities, dtype=np.float64))
    cdf[-1] = 1.0
    return vals, cdf


def _route_allowed(scenario: Scenario) -> np.ndarray:
    """(R, N) bool: the agents that may fly route r's fragments, routes in
    ``Scenario.routes`` order (the reference first): only carriers of ``reference_sensor``
    on the reference (thesis §5.2), every agent on a deception route."""
    rows = [
        [
            not (kind == "reference" and scenario.reference_sensor is not None)
            or scenario.reference_sensor in agent.sensors
            for agent in scenario.agents
        ]
        for kind, _ in scenario.routes()
    ]
    return np.array(rows, dtype=np.bool_).reshape(len(rows), scenario.agent_count)


def problem_arguments(
    scenario: Scenario, graph: EnvironmentGraph
) -> tuple[np.ndarray, dict[str, Any]]:
    """A scenario over its local nodes: their graph indices, and the keyword arguments of
    :func:`~feint._kernels.problem.build_problem` for them."""
    routes = [[graph.index[nid] for nid in r] for _, r in scenario.routes()]
    areas = [i for i, _ in graph.areas]
    n_agents = scenario.agent_count
    launch = [graph.index[scenario.launch_of(k)] for k in range(n_agents)]
    recovery = [graph.index[scenario.recovery_of(k)] for k in range(n_agents)]
    ends = (graph.source, graph.target, *launch, *recovery)
    nodes = np.unique(np.array([*itertools.chain(*routes), *areas, *ends], np.int64))
    local = {int(v): k for k, v in enumerate(nodes)}
    # the same formula as build_graph's, so that the distances (and the draws) are bit-identical
    xy = np.ascontiguousarray(graph.xy[nodes])
    dist = np.sqrt(((xy[:, None, :] - xy[None, :, :]) ** 2).sum(axis=2))
    route_nodes: list[int] = []
    cum: list[float] = []
    off = [0]
    for route in routes:
        acc = 0.0
        for p, v in enumerate(route):
            if p:
                acc += float(dist[local[route[p - 1]], local[v]])
            route_nodes.append(local[v])
            cum.append(acc)
        off.append(len(route_nodes))
    rz = scenario.randomized
    timings = fleet_timing(scenario)
    arguments = {
        "dist": dist,
        "xy": xy,
        "route_nodes": np.array(route_nodes, dtype=np.int64),
        "route_off": np.array(off, dtype=np.int64),
        "route_cum": np.array(cum, dtype=np.float64),
        "has_reference": bool(scenario.reference_route),
        "reference_lengths": _cdf(rz.reference_fragment_edges),
        "deception_lengths": _cdf(rz.deception_fragment_edges),
        "p_n": rz.deception_probability,
        "aoi_nodes": np.array([local[i] for i in areas], dtype=np.int64),
        "aoi_loiter": np.array([t for _, t in graph.areas], dtype=np.float64),
        "speed": np.array([a.speed for a in scenario.agents], dtype=np.float64),
        "endurance": np.array([a.endurance for a in scenario.agents], dtype=np.float64)
        - endurance_margins(timings),
        "launch": np.array([local[v] for v in launch], dtype=np.int64),
        "recovery": np.array([local[v] for v in recovery], dtype=np.int64),
        "route_allowed": _route_allowed(scenario),
        "aoi_allowed": np.array(
            [
                [area.sensor is None or area.sensor in agent.sensors for agent in scenario.agents]
                for area in scenario.areas_of_interest
            ],
            dtype=np.bool_,
        ).reshape(len(areas), n_agents),
        "spacing": scenario.spacing + (spacing_margin(timings) if scenario.spacing > 0 else 0.0),
        "exempt": graph.exempt_points(),
        **turn_arguments(timings, [t for _, t in graph.areas]),
    }
    return nodes, arguments


def turn_arguments(
    timings: Sequence[LegTiming | None], loiters: Sequence[float]
) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """The keyword argument of :func:`~feint._kernels.problem.build_problem` for the
    vehicles' leg times (:mod:`feint.evaluation.timing`): every distinct timing's turn table
    (padded to the most waits), each agent's table (-1: a point mass) and each area's wait
    table; none when every agent is a point mass."""
    distinct: list[LegTiming] = []
    for t in timings:
        if t is not None and all(t is not d for d in distinct):
            distinct.append(t)
    if not distinct:
        return {}
    n_w = max(t.table.shape[0] for t in distinct)
    tabs = [
        np.concatenate([t.table, np.repeat(t.table[:1], n_w - t.table.shape[0], axis=0)])
        for t in distinct
    ]
    waits = next((t for t in distinct if t.table.shape[0] == n_w), distinct[0])
    turn_of = [
        -1 if t is None else next(k for k, d in enumerate(distinct) if d is t) for t in timings
    ]
    return {
        "turns": (
            np.stack(tabs),
            np.stack([t.grid for t in distinct]),
            np.array(turn_of, dtype=np.int64),
            np.array([waits.wait_index(w) for w in loiters], dtype=np.int64),
        )
    }


def randomized_problem(
    scenario: Scenario, graph: EnvironmentGraph | None = None, spacing: SpacingRule = "delay"
) -> RandomizedProblem:
    """Lay a scenario out on arrays for the kernels, over its local nodes (``graph``: the
    scenario's, built when not given), keeping ΔT by launch delays or by rejection
    (``spacing``, :class:`~feint.core.params.RandomizedSearchParams`)."""
    if spacing not in ("delay", "reject"):
        raise FeintError("spacing", f"must be delay or reject, got {spacing!r}")
    graph = graph if graph is not None else build_graph(scenario)
    nodes, arguments = problem_arguments(scenario, graph)
    arrays = build_problem(**arguments, delay=spacing == "delay")
    return RandomizedProblem(graph=graph, nodes=nodes, arrays=arrays, scenario=scenario)


@dataclass(frozen=True)
class Budget:
    """A search's budget: ``iterations`` (the generator's own unit) or ``time_limit`` seconds,
    exactly one of them set, and the CPU cores (``workers``, one thread each) it may use."""

    iterations: int | None
    time_limit: float | None
    workers: int

    @property
    def termination(self) -> Termination:
        """Why a search on this budget stops."""
        return Termination.ITERATIONS if self.iterations is not None else Termination.TIME_LIMIT

    def deadline(self, t0: float) -> float:
        """The clock reading at which a time budget started at ``t0`` runs out (inf for an
        iteration budget)."""
        return t0 + self.time_limit if self.time_limit is not None else math.inf

    def fraction(self, done: int, total: int | None, t0: float) -> float:
        """The share of the budget spent, for a progress bar: ``done`` of ``total`` units for
        an iteration budget (``total`` set), else the seconds since ``t0`` of the time limit
        (reading the clock only then)."""
        if total is not None:
            return done / total
        return min(1.0, (clock.now() - t0) / (self.time_limit or 1.0))


def resolve_budget(
    scenario: Scenario,
    *,
    seed: int,
    iterations: int | None,
    time_limit: float | None,
    workers: int | None,
) -> Budget:
    """The budget of a search: checked by the method's params (one set of rules and messages),
    the scenario's ``randomized.budget`` when neither ``iterations`` nor ``time_limit`` is
    given, and all the machine's cores when ``workers`` is not."""
    RandomizedSearchParams(seed=seed, time_limit=time_limit, iterations=iterations, workers=workers)
    if iterations is None and time_limit is None:
        rz = scenario.randomized
        iterations, time_limit = rz.budget_iterations, rz.budget_seconds
    return Budget(iterations, time_limit, workers if workers is not None else usable_cores())


def plan_from_arrays(
    scenario: Scenario,
    graph: EnvironmentGraph,
    node: np.ndarray,
    arrive: np.ndarray,
    depart: np.ndarray,
    start: np.ndarray,
    *,
    seed: int,
) -> Plan:
    """The plan of a kernel's timed waypoints (``node``: graph node indices; agent ``k`` flies
    ``start[k]:start[k + 1]``)."""
    agents = []
    for k, ag in enumerate(scenario.agents):
        wps = tuple(
            Waypoint(
                graph.ids[int(node[i])],
                float(graph.xy[node[i], 0]),
                float(graph.xy[node[i], 1]),
                float(arrive[i]),
                float(depart[i]),
            )
            for i in range(int(start[k]), int(start[k + 1]))
        )
        agents.append(AgentPath(ag.name, wps))
    return Plan(scenario=scenario.name, method="randomized", agents=tuple(agents), seed=seed)


def finish_plan(scenario: Scenario, plan: Plan, graph: EnvironmentGraph, *, generator: str) -> Plan:
    """The generator's best plan finalized like every method's (checked, metrics set).

    Raises
    ------
    RuntimeError
        When the checker refuses a plan the kernel accepted: the two share their tests, so this
        is a bug, never bad input.
    """
    plan, report = finalize_plan(scenario, plan, graph)
    if not report.rules_hold:
        raise RuntimeError(
            f"{generator} kernel accepted a plan the checker refuses: "
            + "; ".join(map(str, report.violations[:3]))
        )
    return plan
