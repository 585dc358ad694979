"""The randomized planner: Algorithm 3.1 scored by eq. 3.1 (thesis §3.3), seeded and parallel.

The search is split into *chunks* of ``chunk_size`` candidates; chunk ``c`` is one stream of the
numba kernel :func:`feint._kernels.randomized.run_chunk` seeded from ``(seed, c)`` only.
``workers`` threads (the kernel releases the GIL) take chunks in order and keep only their own
best candidate, so memory stays flat whatever the budget. The merge reads chunks in index
order, which makes an iteration budget's result identical for the same seed whatever the
number of workers; a time budget runs as many chunks as fit.

Counters (docs/formats.md §4, thesis §4.1): ``candidates`` C_N, ``met_endurance`` C_Tmax,
``met_spacing`` C_ΔT, ``first_feasible`` C_c (1-based index of the first feasible candidate in
chunk order, 0 when there is none), ``improvements`` C_s (times the best score dropped, in chunk
order), and ``correlation`` ρ_ST (1.0 with no feasible plan, as in §4.1).
"""

from __future__ import annotations

import dataclasses
import itertools
import logging
import math
import os
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from feint._kernels.randomized import Problem, build_problem, run_chunk
from feint.core import clock
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import RandomizedSearchParams
from feint.core.plan import AgentPath, Plan, Waypoint
from feint.core.result import SolveResult, Stats, Status, Termination
from feint.core.scenario import FragmentLengths, Scenario
from feint.planning.finish import finalize_plan

log = logging.getLogger(__name__)

#: Candidates per chunk: a short piece of work, so that a time budget is honoured closely.
CHUNK_SIZE = 1 << 16
#: Version of the random stream: what a seed draws. Raised whenever a change to the kernel makes
#: a seed give other candidates (equally distributed, but not the same rows), so that stored
#: results say which stream drew them (``feint sweep --resume`` refuses to mix streams).
#: Stream 4 draws the agents' element counts first, then their elements and order as one
#: shuffle of all elements.
STREAM = 4
_RECORDS = 1024


@dataclass(frozen=True, eq=False)
class RandomizedProblem:
    """A scenario and its Algorithm 3.1 parameters on plain arrays, built once per search.

    The kernel works on the *local* nodes only — the routes', the areas of interest, the source
    and the target, the only nodes a candidate visits — so its arrays grow with the routes, not
    with the graph; ``nodes[k]`` is the graph index of local node ``k``.
    """

    graph: EnvironmentGraph
    nodes: np.ndarray
    arrays: Problem

    @property
    def n_agents(self) -> int:
        return int(self.arrays.speed.shape[0])

    @property
    def max_waypoints(self) -> int:
        """The most waypoints a candidate can have: the size of the kernel's best-plan buffers."""
        return self.arrays.max_wp


def _cdf(dist: FragmentLengths) -> tuple[np.ndarray, np.ndarray]:
    vals = np.array(dist.lengths, dtype=np.int64)
    cdf = np.cumsum(np.array(dist.probabilities, dtype=np.float64))
    cdf[-1] = 1.0
    return vals, cdf


def randomized_problem(
    scenario: Scenario, graph: EnvironmentGraph | None = None
) -> RandomizedProblem:
    """Lay a scenario out on arrays for the kernel, over its local nodes."""
    g = graph if graph is not None else build_graph(scenario)
    routes = [[g.index[nid] for nid in r] for _, r in scenario.routes()]
    areas = [i for i, _ in g.areas]
    nodes = np.unique(np.array([*itertools.chain(*routes), *areas, g.source, g.target], np.int64))
    local = {int(v): k for k, v in enumerate(nodes)}
    # the same formula as build_graph's, so that the distances (and the draws) are bit-identical
    xy = np.ascontiguousarray(g.xy[nodes])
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
    arrays = build_problem(
        dist=dist,
        xy=xy,
        route_nodes=np.array(route_nodes, dtype=np.int64),
        route_off=np.array(off, dtype=np.int64),
        route_cum=np.array(cum, dtype=np.float64),
        has_reference=bool(scenario.reference_route),
        reference_lengths=_cdf(rz.reference_fragment_edges),
        deception_lengths=_cdf(rz.deception_fragment_edges),
        p_n=rz.deception_probability,
        aoi_nodes=np.array([local[i] for i in areas], dtype=np.int64),
        aoi_loiter=np.array([t for _, t in g.areas], dtype=np.float64),
        speed=np.array([a.speed for a in scenario.agents], dtype=np.float64),
        endurance=np.array([a.endurance for a in scenario.agents], dtype=np.float64),
        source=local[g.source],
        target=local[g.target],
        spacing=scenario.spacing,
        exempt=g.exempt_points(),
    )
    return RandomizedProblem(graph=g, nodes=nodes, arrays=arrays)


def chunk_seed(seed: int, chunk: int) -> int:
    """The kernel seed of chunk ``chunk``: a function of (seed, chunk) only."""
    ss = np.random.SeedSequence(entropy=int(seed), spawn_key=(int(chunk),))
    return int(ss.generate_state(1, np.uint32)[0])


@dataclass
class _Best:
    """A worker's best candidate so far: score, chunk, and its waypoints (graph node
    indices, times) and agents' starts."""

    score: float = math.inf
    chunk: int = -1
    node: np.ndarray | None = None
    arrive: np.ndarray | None = None
    depart: np.ndarray | None = None
    start: np.ndarray | None = None
    # this worker's counts so far: the kernel picks the cheaper layout from them
    met_endurance: int = 0
    met_spacing: int = 0


@dataclass(frozen=True)
class ChunkStats:
    chunk: int
    candidates: int
    met_endurance: int
    met_spacing: int
    first_feasible: int
    records: tuple[float, ...]


def _run_one(
    prob: RandomizedProblem, seed: int, chunk: int, iterations: int, best: _Best
) -> ChunkStats:
    cap = prob.max_waypoints
    node = np.zeros(cap, np.int64)
    arrive = np.zeros(cap)
    depart = np.zeros(cap)
    start = np.zeros(prob.n_agents + 1, np.int64)
    records = np.zeros(_RECORDS)
    n, met_end, met_spc, first, n_rec, score, m = run_chunk(
        chunk_seed(seed, chunk),
        iterations,
        prob.arrays,
        best.score,
        best.met_endurance,
        best.met_spacing,
        node,
        arrive,
        depart,
        start,
        records,
    )
    best.met_endurance += met_end
    best.met_spacing += met_spc
    if m > 0 and score < best.score:
        best.score, best.chunk = score, chunk
        # the kernel numbers nodes locally; the plan is built on the graph's indices
        best.node = prob.nodes[node[:m]]
        best.arrive, best.depart, best.start = arrive[:m], depart[:m], start
    return ChunkStats(
        chunk, n, met_end, met_spc, first, tuple(records[: min(n_rec, _RECORDS)].tolist())
    )


@dataclass
class RandomizedStats(Stats):
    """The counters of thesis §4.1: ``candidates`` C_N, ``met_endurance`` C_Tmax,
    ``met_spacing`` C_ΔT, ``first_feasible`` C_c, ``improvements`` C_s and the final
    ``correlation`` ρ_ST; and how the search ran."""

    candidates: int = 0
    met_endurance: int = 0
    met_spacing: int = 0
    first_feasible: int = 0
    improvements: int = 0
    correlation: float = 1.0
    workers: int | None = None
    chunk_size: int | None = None
    #: each chunk's counters and records, in chunk order (not part of the plan file)
    chunks: list[ChunkStats] = dataclasses.field(
        default_factory=list, repr=False, metadata={"serialize": False}
    )

    @property
    def counters(self) -> dict[str, Any]:
        """The six counters of thesis §4.1 by name (the sweep's columns)."""
        return {k: getattr(self, k) for k in COUNTERS}


#: The counters of thesis §4.1, in the order of Table 4.1's data columns.
COUNTERS = (
    "candidates",
    "met_endurance",
    "met_spacing",
    "first_feasible",
    "improvements",
    "correlation",
)


def _warm_up(prob: RandomizedProblem) -> None:
    """Compile the kernel (or load it from numba's cache) outside the time budget."""
    _run_one(prob, 0, 0, 1, _Best())


def solve_randomized(
    scenario: Scenario,
    *,
    seed: int = 0,
    iterations: int | None = None,
    time_limit: float | None = None,
    workers: int | None = None,
    chunk_size: int = CHUNK_SIZE,
    progress: Callable[[float], None] | None = None,
    graph: EnvironmentGraph | None = None,
) -> SolveResult:
    """Algorithm 3.1 with the eq. 3.1 score (thesis §3.3.2–3.3.3).

    Parameters
    ----------
    scenario : Scenario
        The mission; its ``randomized`` block gives P_r, P_d, p_n and the default budget.
    seed : int
        Master seed; with an iteration budget the result depends on it alone.
    iterations, time_limit : int or float, optional
        The budget: a number of candidates, or seconds of search (T_c). At most one; neither
        means the scenario's ``randomized.budget``.
    workers : int, optional
        Threads running chunks in parallel (default: all cores).
    progress : callable, optional
        Called with the fraction of the budget spent after each chunk.

    Returns
    -------
    SolveResult
        With the checked plan of the lowest-scoring feasible candidate (status ``feasible``), or
        none (``not_found``); ``stats`` a :class:`RandomizedStats`.

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> res = solve_randomized(load_scenario("toy-game"), seed=3, iterations=1000, workers=1)
    >>> res.plan.feasible, res.stats.candidates
    (True, 1000)
    """
    # the same checks as the method's params (one set of rules and messages)
    RandomizedSearchParams(seed=seed, time_limit=time_limit, iterations=iterations, workers=workers)
    if iterations is None and time_limit is None:
        rz = scenario.randomized
        iterations, time_limit = rz.budget_iterations, rz.budget_seconds
    n_workers = workers if workers is not None else (os.cpu_count() or 1)
    g = graph if graph is not None else build_graph(scenario)
    prob = randomized_problem(scenario, g)
    _warm_up(prob)

    n_chunks = math.ceil(iterations / chunk_size) if iterations is not None else None
    lock = threading.Lock()
    next_chunk = [0]
    stats: list[ChunkStats] = []
    t0 = clock.now()
    deadline = t0 + time_limit if time_limit is not None else math.inf

    def take() -> int | None:
        with lock:
            c = next_chunk[0]
            if n_chunks is not None and c >= n_chunks:
                return None
            if clock.now() >= deadline:
                return None
            next_chunk[0] += 1
            return c

    def worker() -> _Best:
        best = _Best()
        while (c := take()) is not None:
            size = chunk_size
            if iterations is not None:
                size = min(chunk_size, iterations - c * chunk_size)
            st = _run_one(prob, seed, c, size, best)
            with lock:
                stats.append(st)
                done = len(stats)
            if progress is not None:
                frac = (
                    done / n_chunks
                    if n_chunks is not None
                    else min(1.0, (clock.now() - t0) / (time_limit or 1.0))
                )
                progress(frac)
        return best

    with ThreadPoolExecutor(max_workers=n_workers) as pool:
        bests = list(pool.map(lambda _: worker(), range(n_workers)))
    wall = clock.now() - t0

    stats.sort(key=lambda s: s.chunk)
    counters = merge_counters(stats, chunk_size)
    winner = min(
        (b for b in bests if b.node is not None), key=lambda b: (b.score, b.chunk), default=None
    )
    termination = Termination.ITERATIONS if iterations is not None else Termination.TIME_LIMIT
    stats_out = RandomizedStats(**counters, workers=n_workers, chunk_size=chunk_size, chunks=stats)
    result = SolveResult(
        "randomized",
        Status.NOT_FOUND,
        termination,
        bound=None,
        wall_s=wall,
        stats=stats_out,
        message=f"no feasible plan in {counters['candidates']} candidates "
        f"({counters['met_endurance']} met endurance)",
    )
    if winner is not None:
        assert winner.node is not None and winner.arrive is not None
        assert winner.depart is not None and winner.start is not None
        plan = plan_from_arrays(
            scenario, g, winner.node, winner.arrive, winner.depart, winner.start, seed=seed
        )
        plan, report = finalize_plan(scenario, plan, g)
        if not report.rules_hold:  # the kernel and the checker share their tests: a bug
            raise RuntimeError(
                "randomized kernel accepted a plan the checker refuses: "
                + "; ".join(map(str, report.violations[:3]))
            )
        stats_out.correlation = plan.metrics["correlation"]
        result = replace(
            result, status=Status.FEASIBLE, objective=stats_out.correlation, message=""
        ).with_plan(plan)
    log.info("randomized: %s", counters)
    return result


def merge_counters(stats: list[ChunkStats], chunk_size: int) -> dict[str, Any]:
    """Counters of the whole search from its chunks, read in chunk order."""
    first = 0
    best = math.inf
    improvements = 0
    for st in stats:
        if first == 0 and st.first_feasible >= 0:
            first = st.chunk * chunk_size + st.first_feasible + 1
        for r in st.records:
            if r < best:
                best = r
                improvements += 1
    return {
        "candidates": sum(s.candidates for s in stats),
        "met_endurance": sum(s.met_endurance for s in stats),
        "met_spacing": sum(s.met_spacing for s in stats),
        "first_feasible": first,
        "improvements": improvements,
        "correlation": best if math.isfinite(best) else 1.0,
    }


def plan_from_arrays(
    scenario: Scenario,
    g: EnvironmentGraph,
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
                g.ids[int(node[i])],
                float(g.xy[node[i], 0]),
                float(g.xy[node[i], 1]),
                float(arrive[i]),
                float(depart[i]),
            )
            for i in range(int(start[k]), int(start[k + 1]))
        )
        agents.append(AgentPath(ag.name, wps))
    return Plan(scenario=scenario.name, method="randomized", agents=tuple(agents), seed=seed)


def solve(
    scenario: Scenario, params: RandomizedSearchParams, graph: EnvironmentGraph
) -> SolveResult:
    """The ``randomized`` method of :data:`feint.planning.methods.METHODS`: with ``--score thesis``
    Algorithm 3.1 as the thesis wrote it (:func:`solve_randomized`), with ``--score
    disclosure`` (the default) the deceptive planner that flies every route
    (:func:`feint.planning.randomized.anneal.solve_deceptive`)."""
    kw = params.as_kwargs()
    if kw.pop("score") == "thesis":
        return solve_randomized(scenario, graph=graph, **kw)
    from feint.planning.randomized.anneal import solve_deceptive

    return solve_deceptive(scenario, graph=graph, **kw)
