"""Algorithm 3.1 scored by eq. 3.1 (thesis §3.3.2–3.3.3), seeded and parallel: the randomized
method with ``score="thesis"``.

The search is split into *chunks* of ``chunk_size`` candidates; chunk ``c`` is one stream of the
numba kernel :func:`feint._kernels.randomized.run_chunk` seeded from ``(seed, c)`` only.
``workers`` threads (one per CPU core the call may use; the kernel releases the GIL) take chunks
in order and keep only their own best candidate, so memory stays flat whatever the budget. The
merge reads chunks in index order, which makes an iteration budget's result identical for the
same seed whatever the number of workers; a time budget runs as many chunks as fit.

Counters (docs/formats.md §4, thesis §4.1): ``candidates`` C_N, ``met_endurance`` C_Tmax,
``met_spacing`` C_ΔT, ``first_feasible`` C_c (1-based index of the first feasible candidate in
chunk order, 0 when there is none), ``improvements`` C_s (times the best score dropped, in chunk
order), and ``correlation`` ρ_ST (1.0 with no feasible plan, as in §4.1).
"""

from __future__ import annotations

import dataclasses
import logging
import math
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from typing import Any, ClassVar

import numpy as np

from feint._kernels.randomized import run_chunk
from feint.core import clock
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import SpacingRule
from feint.core.result import SolveResult, Stats, Status
from feint.core.scenario import Scenario
from feint.planning.randomized.common import (
    Budget,
    RandomizedProblem,
    finish_plan,
    plan_from_arrays,
    randomized_problem,
    resolve_budget,
)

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
    """One chunk's counters (as :class:`RandomizedStats`'s, over the chunk) and the successive
    scores of its own best candidate (``records``)."""

    chunk: int
    candidates: int
    met_endurance: int
    met_spacing: int
    first_feasible: int
    records: tuple[float, ...]
    delayed: int = 0


def _run_one(
    prob: RandomizedProblem, seed: int, chunk: int, iterations: int, best: _Best
) -> ChunkStats:
    cap = prob.max_waypoints
    node = np.zeros(cap, np.int64)
    arrive = np.zeros(cap)
    depart = np.zeros(cap)
    start = np.zeros(prob.n_agents + 1, np.int64)
    records = np.zeros(_RECORDS)
    n, met_end, met_spc, delayed, first, n_rec, score, m = run_chunk(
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
    # the kernel numbers nodes locally; the plan is built on the graph's indices
    if (
        m > 0
        and score < best.score
        and prob.flies(prob.nodes[node[:m]], arrive[:m], depart[:m], start)
    ):
        best.score, best.chunk = score, chunk
        best.node = prob.nodes[node[:m]]
        best.arrive, best.depart, best.start = arrive[:m], depart[:m], start
    return ChunkStats(
        chunk, n, met_end, met_spc, first, tuple(records[: min(n_rec, _RECORDS)].tolist()), delayed
    )


#: The counters of thesis §4.1, in the order of Table 4.1's data columns.
COUNTERS = (
    "candidates",
    "met_endurance",
    "met_spacing",
    "first_feasible",
    "improvements",
    "correlation",
)


@dataclass
class RandomizedStats(Stats):
    """What an Algorithm 3.1 search counted (thesis §4.1) and how it ran.

    Attributes
    ----------
    candidates : int
        C_N, candidates drawn.
    met_endurance : int
        C_Tmax, of them within every agent's endurance.
    met_spacing : int
        C_ΔT, of those also keeping the temporal spacing: the feasible candidates.
    delayed : int
        Of those, the ones that keep it by launch delays (``spacing="delay"``); with
        ``spacing="reject"`` none, and C_ΔT is the thesis's count.
    first_feasible : int
        C_c, the 1-based index of the first feasible candidate in chunk order (0: none).
    improvements : int
        C_s, times the best score dropped, in chunk order.
    correlation : float
        ρ_ST, the eq. 3.1 score of the plan (1.0 with no feasible candidate).
    workers : int or None
        Threads the search ran on, one per CPU core it could use.
    chunk_size : int or None
        Candidates per chunk.
    chunks : list of ChunkStats
        Each chunk's counters and records, in chunk order (not part of the plan file).
    """

    HEADLINE: ClassVar[tuple[str, ...]] = COUNTERS[:-1]

    candidates: int = 0
    met_endurance: int = 0
    met_spacing: int = 0
    first_feasible: int = 0
    improvements: int = 0
    correlation: float = 1.0
    delayed: int = 0
    workers: int | None = None
    chunk_size: int | None = None
    chunks: list[ChunkStats] = dataclasses.field(
        default_factory=list, repr=False, metadata={"serialize": False}
    )

    @property
    def counters(self) -> dict[str, Any]:
        """The six counters of thesis §4.1 by name (the sweep's columns)."""
        return {k: getattr(self, k) for k in COUNTERS}


def _warm_up(prob: RandomizedProblem) -> None:
    """Compile the kernel (or load it from numba's cache) outside the time budget."""
    _run_one(prob, 0, 0, 1, _Best())


def _search(
    prob: RandomizedProblem,
    seed: int,
    budget: Budget,
    chunk_size: int,
    progress: Callable[[float], None] | None,
) -> tuple[list[ChunkStats], list[_Best], float]:
    """Run the chunks of a budget on ``budget.workers`` threads: every chunk's stats (in the
    order they ended), each worker's best, and the wall time."""
    iterations = budget.iterations
    n_chunks = math.ceil(iterations / chunk_size) if iterations is not None else None
    lock = threading.Lock()
    next_chunk = [0]
    stats: list[ChunkStats] = []
    t0 = clock.now()
    deadline = budget.deadline(t0)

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
                progress(budget.fraction(done, n_chunks, t0))
        return best

    with ThreadPoolExecutor(max_workers=budget.workers) as pool:
        bests = list(pool.map(lambda _: worker(), range(budget.workers)))
    return stats, bests, clock.now() - t0


def solve_randomized(
    scenario: Scenario,
    *,
    seed: int = 0,
    iterations: int | None = None,
    time_limit: float | None = None,
    workers: int | None = None,
    chunk_size: int = CHUNK_SIZE,
    spacing: SpacingRule = "delay",
    progress: Callable[[float], None] | None = None,
    graph: EnvironmentGraph | None = None,
) -> SolveResult[RandomizedStats]:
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
        CPU cores the search may use, one thread each running chunks (default: all cores).
    chunk_size : int
        Candidates per chunk (module docstring).
    spacing : {"delay", "reject"}
        How a candidate that breaks ΔT is handled: given launch delays (Model 2.3, thesis
        §2.4; :mod:`feint._kernels.delays`) or thrown away, as step 5 of Algorithm 3.1 does.
    progress : callable, optional
        Called with the fraction of the budget spent after each chunk.
    graph : EnvironmentGraph, optional
        The scenario's graph, when the caller has built it.

    Returns
    -------
    SolveResult
        With the checked plan of the lowest-scoring feasible candidate (status ``feasible``), or
        none (``not_found``); ``stats`` a :class:`RandomizedStats`.

    Raises
    ------
    FeintError
        For a budget, seed or worker count the method's params refuse, or ``chunk_size`` < 1.

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> res = solve_randomized(load_scenario("toy-game"), seed=3, iterations=1000, workers=1)
    >>> res.plan.feasible, res.stats.candidates
    (True, 1000)
    """
    budget = resolve_budget(
        scenario, seed=seed, iterations=iterations, time_limit=time_limit, workers=workers
    )
    if isinstance(chunk_size, bool) or chunk_size < 1:
        raise FeintError("chunk_size", f"must be >= 1, got {chunk_size!r}")
    graph = graph if graph is not None else build_graph(scenario)
    prob = randomized_problem(scenario, graph, spacing)
    _warm_up(prob)
    chunks, bests, wall = _search(prob, seed, budget, chunk_size, progress)

    chunks.sort(key=lambda s: s.chunk)
    counters = merge_counters(chunks, chunk_size)
    stats = RandomizedStats(
        **counters, workers=budget.workers, chunk_size=chunk_size, chunks=chunks
    )
    result = SolveResult(
        "randomized",
        Status.NOT_FOUND,
        budget.termination,
        bound=None,
        wall_s=wall,
        stats=stats,
        message=f"no feasible plan in {counters['candidates']} candidates "
        f"({counters['met_endurance']} met endurance)",
    )
    log.info("randomized: %s", counters)
    winner = min(
        (b for b in bests if b.node is not None), key=lambda b: (b.score, b.chunk), default=None
    )
    if winner is None:
        return result
    assert winner.node is not None and winner.arrive is not None
    assert winner.depart is not None and winner.start is not None
    plan = plan_from_arrays(
        scenario, graph, winner.node, winner.arrive, winner.depart, winner.start, seed=seed
    )
    plan = finish_plan(scenario, plan, graph, generator="randomized")
    stats.correlation = plan.metrics["correlation"]
    return replace(
        result, status=Status.FEASIBLE, objective=stats.correlation, message=""
    ).with_plan(plan)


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
        "delayed": sum(s.delayed for s in stats),
        "first_feasible": first,
        "improvements": improvements,
        "correlation": best if math.isfinite(best) else 1.0,
    }
