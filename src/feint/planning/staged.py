"""What the staged methods share (thesis §2.3): the stages and bands of a scenario as a
:class:`StagedProblem`, the value of a move under either objective, the areas an agent loiters
at, and the plan and result of a set of staged walks.

Stages d = 0 … n_d − 1 come from the scenario or are derived (:meth:`EnvironmentGraph.stages`).
Every agent is at one node per step; from step d to d + 1 each agent flies straight to a node of
the next step's band (or stays). A move's value is its cost (Problem 2: c = a_r·t on p_r, a_d·t
on E_d, t elsewhere, or the scenario's explicit ``edge_costs``) or its airborne time (Problem 1:
the flight, plus the loiter at an area of interest reached for the first time); staying is worth
0. Walks start at the source and end at the target, which must lie in the first and last stage.

Each reference edge between consecutive stages d, d + 1 must be flown, in either direction, by
some agent in the transition d → d + 1 (as in the thesis). Every area of interest must be
visited: the thesis constrains states and controls only locally; feint makes this exact with a
bit mask of the areas visited so far as part of the state. In the recursion an area is loitered
at by the agent that reaches it first (the lowest-numbered one when several reach it at the same
step: :func:`first_visits`); exhaustive search gives it to the lowest-numbered agent whose walk
visits it.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any

import numpy as np

from feint.core import clock
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph
from feint.core.params import Objective
from feint.core.result import SolveResult, Status, Termination
from feint.core.scenario import Agent, Scenario
from feint.planning.exact.walks import Routes, routes_to_plan
from feint.planning.finish import SpacedStats, finish

#: States (positions × masks × times, summed over steps) beyond which the recursion refuses.
MAX_STATES = 40_000_000


@dataclass(frozen=True)
class StagedProblem:
    """Stages, bands and per-transition requirements on node indices of ``graph``."""

    graph: EnvironmentGraph
    stages: tuple[tuple[int, ...], ...]
    bands: tuple[tuple[int, ...], ...]
    required: tuple[tuple[tuple[int, int], ...], ...]  # per transition d -> d + 1
    area_bit: dict[int, int]
    loiter: dict[int, float]  # airborne loiter: 0 at the source and the target
    agent: Agent

    @cached_property
    def cost(self) -> np.ndarray:
        """Problem 2 costs among the graph's nodes, built on first use: after the state count
        has been checked, so a scenario too large for the recursion is refused first."""
        return self.graph.cost_among(self.agent, range(self.graph.n))

    @cached_property
    def flight_time(self) -> np.ndarray:
        """Seconds of the straight flight between every two of the graph's nodes."""
        out: np.ndarray = self.graph.distance.among(range(self.graph.n)) / self.agent.speed
        return out

    def moves(self, objective: Objective) -> np.ndarray:
        """The value of a move between every two nodes, loiter aside: its cost (``cost``) or
        its flight time (``time``); staying is worth 0."""
        table = self.cost if objective == "cost" else self.flight_time
        out = np.array(table, dtype=float)
        np.fill_diagonal(out, 0.0)
        return out

    def area_loiter(self, objective: Objective) -> np.ndarray:
        """Per node, what a first visit adds to the visitor's value: its airborne loiter under
        ``time`` (0 at nodes that are no area of interest), nothing under ``cost``."""
        out = np.zeros(self.graph.n)
        if objective == "time":
            for v in self.area_bit:
                out[v] = self.loiter.get(v, 0.0)
        return out

    @property
    def full_mask(self) -> int:
        return (1 << len(self.area_bit)) - 1

    def bits(self, nodes: Iterable[int]) -> int:
        m = 0
        for n in nodes:
            m |= 1 << self.area_bit[n] if n in self.area_bit else 0
        return m


def staged_problem(scenario: Scenario, graph: EnvironmentGraph, band: int) -> StagedProblem:
    """Stages and requirements; refuses (exit 2) what a staged walk cannot satisfy."""
    stages = tuple(tuple(graph.index[n] for n in st) for st in graph.stages())
    where = {n: d for d, st in enumerate(stages) for n in st}
    if graph.source not in stages[0]:
        raise FeintError("stages", f"the source {scenario.source!r} must be in the first stage")
    if graph.target not in stages[-1]:
        raise FeintError("stages", f"the target {scenario.target!r} must be in the last stage")
    for n in range(graph.n):
        if n not in where and (n in (graph.source, graph.target) or n in dict(graph.areas)):
            raise FeintError("stages", f"node {graph.ids[n]!r} is in no stage")
    required: list[list[tuple[int, int]]] = [[] for _ in range(len(stages) - 1)]
    for u, v in scenario.reference_edges:
        a, b = graph.index[u], graph.index[v]
        da, db = where.get(a), where.get(b)
        if da is None or db is None or abs(da - db) != 1:
            raise FeintError("stages", f"reference edge {u}-{v} is not between consecutive stages")
        required[min(da, db)].append((a, b))
    last = len(stages) - 1
    bands: list[tuple[int, ...]] = []
    for d in range(len(stages)):
        if d == 0:
            bands.append((graph.source,))
        elif d == last:
            bands.append((graph.target,))
        else:
            lo, hi = max(0, d - band), min(last, d + band)
            bands.append(tuple(n for st in stages[lo : hi + 1] for n in st))
    return StagedProblem(
        graph=graph,
        stages=stages,
        bands=tuple(bands),
        required=tuple(tuple(r) for r in required),
        area_bit={v: q for q, (v, _) in enumerate(graph.areas)},
        loiter=graph.airborne_loiter,
        agent=scenario.agents[0],
    )


def check_agents(n_agents: int, states: int, what: str) -> None:
    """Refuse a team the recursion does not handle (2 or 3 agents) or a state space beyond
    :data:`MAX_STATES`."""
    if n_agents not in (2, 3):
        raise FeintError(
            "agents",
            f"the recursive method handles 2 or 3 agents, got {n_agents} "
            f"({states:,} states); use the milp or randomized method",
        )
    if states > MAX_STATES:
        raise FeintError(
            "method",
            f"{what} needs {states:,} states (limit {MAX_STATES:,}); use the milp or "
            "randomized method",
        )


def covered(p: StagedProblem, d: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Whether a move a → b (node index arrays) flies a required edge of transition d."""
    out = np.zeros(np.broadcast(a, b).shape, dtype=bool)
    for u, v in p.required[d]:
        out |= ((a == u) & (b == v)) | ((a == v) & (b == u))
    return out


def fresh(p: StagedProblem, node: int, masks: np.ndarray) -> np.ndarray:
    """Per mask: whether ``node`` is an area of interest not visited yet."""
    if node not in p.area_bit:
        return np.zeros(masks.shape, dtype=bool)
    out: np.ndarray = ((masks >> p.area_bit[node]) & 1) == 0
    return out


def first_visits(p: StagedProblem, walks: Sequence[Sequence[int]]) -> list[set[int]]:
    """Per agent, the areas of interest it loiters at: those it reaches first, step by step,
    the lowest-numbered agent first when several reach one at the same step."""
    owners: list[set[int]] = [set() for _ in walks]
    seen: set[int] = set()
    for step in range(max((len(w) for w in walks), default=0)):
        for k, w in enumerate(walks):
            if step < len(w) and w[step] in p.area_bit and w[step] not in seen:
                seen.add(w[step])
                owners[k].add(w[step])
    return owners


@dataclass
class StagedStats(SpacedStats):
    """The staged methods' record: the variant and band, the method's own value beside the
    checked plan's (``plan_objective``), and the size of what was searched."""

    variant: str | None = None
    band: int | None = None
    value: float | None = None
    plan_objective: float | None = None
    stage_sum: float | None = None
    per_agent: list[float] | None = None
    spread: float | None = None
    states: int | None = None
    walk_sets: int | None = None


def staged_result(
    scenario: Scenario,
    graph: EnvironmentGraph,
    solution: Any,
    *,
    method: str,
    objective: Objective,
    time_limit: float | None,
    started: float,
    stats: StagedStats,
) -> SolveResult[StagedStats]:
    """The result of a staged method's ``solution`` (a
    :class:`~feint.planning.recursive.RecursionResult` or
    :class:`~feint.planning.exhaustive.ExhaustiveResult`): its walks timed, spaced within
    ``time_limit`` (Model 2.3) and checked; the objective is the method's own value, the
    flown plan's beside it in ``stats.plan_objective``."""
    for key in ("value", "stage_sum", "per_agent", "spread", "states", "walk_sets"):
        value = getattr(solution, key, None)
        if value is not None:
            setattr(stats, key, list(value) if isinstance(value, tuple) else value)
    if not solution.feasible:
        return SolveResult(
            method,
            Status.INFEASIBLE,
            Termination.COMPLETED,
            wall_s=clock.now() - started,
            stats=stats,
            message="no staged walk set meets the constraints",
        )
    routes = Routes.connected(solution.walks, solution.loiters)
    plan = routes_to_plan(scenario, graph, routes, method)
    res = finish(
        scenario,
        plan,
        graph,
        method=method,
        termination=Termination.COMPLETED,
        stats=stats,
        objective=objective,
        model_objective=solution.value,
        bound=None,
        gap_limit=0.0,
        proven=False,
        time_limit=time_limit,
        started=started,
    )
    stats.plan_objective = res.objective
    res = replace(res, objective=solution.value)
    if not res.status.has_plan:
        res = replace(
            res, message="the recursive walks break a rule of docs/formats.md §2 (see feint check)"
        )
    planned = res.plan if res.plan is not None else res.draft
    assert planned is not None
    return res.with_plan(planned)


__all__ = [
    "MAX_STATES",
    "StagedProblem",
    "StagedStats",
    "check_agents",
    "covered",
    "first_visits",
    "fresh",
    "staged_problem",
    "staged_result",
]
