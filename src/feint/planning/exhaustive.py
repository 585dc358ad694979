"""Exhaustive search over staged walks (thesis §2.3, Fig 2-13): the true min–max of the agents'
totals on instances small enough to enumerate, the answer the recursion of
:mod:`feint.planning.recursive` does not give."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from feint.core import clock
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import ExhaustiveParams, Objective
from feint.core.report import Report
from feint.core.result import SolveResult
from feint.core.scenario import Scenario
from feint.planning.staged import StagedProblem, StagedStats, covered, staged_problem, staged_result

#: Joint walk sets beyond which exhaustive search refuses.
MAX_WALK_SETS = 2_000_000


@dataclass(frozen=True)
class ExhaustiveResult(Report):
    """What exhaustive search found.

    Attributes
    ----------
    feasible : bool
        Whether a staged walk set meets the constraints.
    walk_sets : int
        The joint walk sets enumerated.
    walks : tuple of tuple of int
        Per agent, its node (index in the graph) at each stage, source first, target last.
    loiters : tuple of frozenset of int
        Per agent, the areas of interest it loiters at: each goes to the lowest-numbered agent
        whose walk visits it.
    value : float or None
        The min–max of the agents' totals: cost (``cost``) or airborne time (``time``).
    spread : float or None
        The largest total less the smallest, for the set returned (ties go to the smallest).
    """

    feasible: bool
    walk_sets: int
    walks: tuple[tuple[int, ...], ...] = ()
    loiters: tuple[frozenset[int], ...] = ()
    value: float | None = None
    spread: float | None = None


def solve_exhaustive(
    scenario: Scenario,
    *,
    objective: Objective = "cost",
    graph: EnvironmentGraph | None = None,
) -> ExhaustiveResult:
    """All staged walk sets (one node per stage and agent) that fly each reference edge between
    consecutive stages in its transition and visit every area of interest; the true min–max of
    the agents' totals. Ties go to the most balanced set (smallest max − min), then to the first
    in enumeration order.

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> res = solve_exhaustive(load_scenario("fig-2-13"))
    >>> res.value, res.spread
    (61.0, 0.0)
    """
    graph = graph if graph is not None else build_graph(scenario)
    p = staged_problem(scenario, graph, band=0)
    n_ag = len(scenario.agents)
    per_agent = math.prod(len(b) for b in p.bands)
    total = per_agent**n_ag
    if total > MAX_WALK_SETS:
        raise FeintError(
            "method",
            f"exhaustive search over {total:,} walk sets exceeds its limit of "
            f"{MAX_WALK_SETS:,}; use the milp, recursive or randomized method",
        )
    walks = [list(w) for w in itertools.product(*p.bands)]
    best: tuple[float, float] = (math.inf, math.inf)
    best_set: tuple[list[int], ...] | None = None
    best_owners: list[set[int]] = []
    for combo in itertools.product(range(len(walks)), repeat=n_ag):
        ws = [walks[c] for c in combo]
        if not _meets_the_mission(p, ws):
            continue
        # each area's loiter goes to the first agent (in order) that visits it
        owners: list[set[int]] = [set() for _ in ws]
        for v in p.area_bit:
            k = next(i for i, w in enumerate(ws) if v in w)
            owners[k].add(v)
        totals = [_total(p, objective, w, owners[k]) for k, w in enumerate(ws)]
        key = (max(totals), max(totals) - min(totals))
        if key < best:
            best, best_set, best_owners = key, tuple(ws), owners
    if best_set is None:
        return ExhaustiveResult(False, total)
    return ExhaustiveResult(
        True,
        total,
        walks=tuple(tuple(w) for w in best_set),
        loiters=tuple(frozenset(o) for o in best_owners),
        value=best[0],
        spread=best[1],
    )


def _meets_the_mission(p: StagedProblem, ws: list[list[int]]) -> bool:
    """Whether the walks visit every area of interest and fly each transition's reference
    edges."""
    if p.bits(n for w in ws for n in w) != p.full_mask:
        return False
    return not any(
        p.required[d]
        and not any(bool(covered(p, d, np.array(w[d]), np.array(w[d + 1]))) for w in ws)
        for d in range(len(p.bands) - 1)
    )


def _total(p: StagedProblem, objective: Objective, w: list[int], loiter_at: set[int]) -> float:
    """An agent's total: the cost of its walk, or its airborne time with the loiters it holds."""
    if objective == "cost":
        return float(sum(0.0 if a == b else p.cost[a, b] for a, b in itertools.pairwise(w)))
    fly = sum(p.graph.distance[a, b] for a, b in itertools.pairwise(w)) / p.agent.speed
    return float(fly + sum(p.loiter[v] for v in loiter_at))


def solve(
    scenario: Scenario, params: ExhaustiveParams, graph: EnvironmentGraph
) -> SolveResult[StagedStats]:
    """The ``exhaustive`` method of :data:`feint.planning.methods.METHODS`
    (:func:`solve_exhaustive`), then the spacing step within ``time_limit``."""
    t0 = clock.now()
    out = solve_exhaustive(scenario, objective=params.objective, graph=graph)
    return staged_result(
        scenario,
        graph,
        out,
        method="exhaustive",
        objective=params.objective,
        time_limit=params.time_limit,
        started=t0,
        stats=StagedStats(),
    )


__all__ = ["MAX_WALK_SETS", "ExhaustiveResult", "solve", "solve_exhaustive"]
