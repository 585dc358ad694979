"""The deceptive planner: plans that fly every route with uninformative order, as a mixed
strategy (thesis §3.2–3.3.1), the ``randomized`` method's default score (``--score
disclosure``).

A route left unflown tells an observer that it is not the reference (thesis §3.2, Game One;
docs/formats.md §3), and eq. 3.1 over the observed routes alone rewards exactly that. This
planner therefore flies every candidate route — the reference and every deception route —
whenever the fleet can, and searches for the plan whose observations are least ordered and
least telling in time on every route: the energy of :mod:`feint._kernels.deceptive` (eq. 3.1
over all routes, the worst route's |ρ_r|, how far each route's mean observation time lies from
the mission's middle, the excess over T_max).

The search is a sequence of seeded annealing *runs* of the kernel
:func:`feint._kernels.deceptive.anneal` (one run: a random fragmenting of every route, then
simulated annealing over assignment, sequence and orientation). Run ``k`` is seeded from
``(seed, k)`` only. ``workers`` threads run a *round* of runs at a time; the plan is the best
run's in run order, so that an iteration budget gives the same plan on any number of workers.
A symmetric run treats every route alike, so the law of its plans does not depend on which
route is the reference: no adversary of :mod:`feint.evaluation.observers`, the learned one included,
can then beat chance, and ``feint evaluate`` measures how close it comes.

A fragment may also be *parked* (not flown), at a cost to the energy above anything parking can
gain. The runs are *symmetric* first: every route is treated alike and a plan must fly them all.
When ``PATIENCE`` runs in a row (fewer when an iteration budget holds fewer runs; at most a
quarter of a time budget) find no such plan, the fleet cannot fly every route within T_max, and
the search goes on *strict*: the reference's fragments and the areas of interest are the mission
and must be flown, deception routes may be given away. Such a plan discloses the routes it
leaves out (they cannot be the reference); its ``dropped_routes`` say which.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace

import numpy as np

from feint._kernels.deceptive import anneal
from feint.core import clock
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import RandomizedSearchParams
from feint.core.plan import Plan
from feint.core.result import SolveResult, Status, Termination
from feint.core.scenario import Scenario
from feint.planning.finish import finalize_plan
from feint.planning.randomized.paths import (
    RandomizedProblem,
    RandomizedStats,
    plan_from_arrays,
    randomized_problem,
)

log = logging.getLogger(__name__)

#: Moves of one annealing run: long enough to reach low scores, short enough that a time budget
#: holds many runs.
MOVES = 20_000
#: Symmetric runs without a plan, in a row, before the search turns strict.
PATIENCE = 4
#: Runs per round with an iteration budget (spread over the workers; a time budget runs one
#: per worker at a time, so that it overruns its deadline by one run at most).
ROUND = 8
#: Temperatures of the cooling (on the scale of the eq. 3.1 score, 0..1).
T_START, T_END = 0.05, 5e-4
#: Weights of the excess over T_max (as a share of it; also per mandatory element parked), of
#: the worst route's |ρ_r| and of the routes' length share given away by parking.
W_OVER, W_MAX, W_DROP = 5.0, 0.2, 2.0
#: Weight of how far the routes' mean observation times lie from the mission's middle.
W_TIME = 0.5
#: Fewest fragments per route (a route of fewer edges is cut into single edges): with three
#: fragments flown one after another the rank correlation of their order cannot fall below 0.5,
#: with four it can reach 0.
MIN_FRAGMENTS = 4


#: Version of what a seed draws: raised whenever a change to the annealer makes a seed give
#: other plans, so that stored evaluations say which planner made them.
STREAM = 1


def run_seed(seed: int, run: int) -> int:
    """The kernel seed of run ``run``: a function of (seed, run) only."""
    ss = np.random.SeedSequence(entropy=int(seed), spawn_key=(0xDEC, int(run)))
    return int(ss.generate_state(1, np.uint32)[0])


@dataclass
class DeceptiveStats(RandomizedStats):
    """The search's counters in the randomized method's terms — ``candidates``: states
    evaluated (one per move), ``met_endurance``: of them within T_max, ``met_spacing``: improving
    ones that also met ΔT, ``first_feasible``: 1-based index of the first run with a feasible
    plan, ``improvements``: times the best run's energy dropped, in run order — and its own:
    annealing ``runs``, whether the search turned ``strict`` (the fleet could not fly every
    route), ``routes_flown`` of ``routes``, and ``dropped_routes``."""

    score: str = "disclosure"
    runs: int = 0
    feasible_runs: int = 0
    strict: bool = False
    routes: int = 0
    routes_flown: int = 0
    dropped_routes: list[str] = dataclasses.field(default_factory=list)


@dataclass
class _Run:
    run: int
    energy: float
    node: np.ndarray
    arrive: np.ndarray
    depart: np.ndarray
    start: np.ndarray
    moves: int
    within: int
    passes: int


def _one_run(
    prob: RandomizedProblem, seed: int, run: int, moves: int, mean: float, strict: bool
) -> _Run:
    pb = prob.arrays
    cap = pb.max_wp + 2 * int(pb.route_off[-1])
    node = np.zeros(cap, np.int64)
    arrive = np.zeros(cap)
    depart = np.zeros(cap)
    start = np.zeros(prob.n_agents + 1, np.int64)
    energy, m, within, _tests, passes = anneal(
        run_seed(seed, run), pb, MIN_FRAGMENTS, mean, moves, T_START, T_END,
        W_OVER, W_MAX, W_DROP, W_TIME, strict, math.inf, node, arrive, depart, start,
    )  # fmt: skip
    return _Run(
        run, energy, prob.nodes[node[:m]], arrive[:m], depart[:m], start, moves, within, passes
    )


def _mean_edges(scenario: Scenario) -> float:
    """The mean fragment length in edges: P_d's, for every route alike (a rule that differed
    between the reference and the deception routes would be a tell)."""
    fl = scenario.randomized.deception_fragment_edges
    return float(sum(n * p for n, p in zip(fl.lengths, fl.probabilities)))


def solve_deceptive(
    scenario: Scenario,
    *,
    seed: int = 0,
    iterations: int | None = None,
    time_limit: float | None = None,
    workers: int | None = None,
    moves: int = MOVES,
    progress: Callable[[float], None] | None = None,
    graph: EnvironmentGraph | None = None,
) -> SolveResult:
    """Plan every route with uninformative order (module docstring; thesis §3.3.1).

    Parameters
    ----------
    scenario : Scenario
        The mission; ``randomized.deception_fragment_edges`` sets the mean fragment length.
    seed : int
        Master seed; with an iteration budget the plan depends on it alone.
    iterations, time_limit : int or float, optional
        The budget: states to evaluate (rounded up to whole runs of ``moves``), or seconds of
        search. At most one; neither means the scenario's ``randomized.budget`` (its
        ``iterations`` as states).
    workers : int, optional
        Threads running annealing runs in parallel (default: all cores).
    moves : int
        Moves of one annealing run.

    Returns
    -------
    SolveResult
        Method ``randomized``, with the checked plan of the best run (status ``feasible``) or
        none (``not_found``); ``stats`` a :class:`DeceptiveStats`.

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> res = solve_deceptive(load_scenario("charles-river"), seed=1, iterations=40_000, workers=1)
    >>> res.plan.feasible, sorted(res.plan.metrics["route_correlation"]) == [
    ...     name for name, _ in sorted(load_scenario("charles-river").routes())]
    (True, True)
    """
    if moves < 1:
        raise FeintError("moves", f"must be >= 1, got {moves!r}")
    # the same checks as the method's params (one set of rules and messages)
    RandomizedSearchParams(seed=seed, time_limit=time_limit, iterations=iterations, workers=workers)
    if iterations is None and time_limit is None:
        rz = scenario.randomized
        iterations, time_limit = rz.budget_iterations, rz.budget_seconds
    n_workers = workers if workers is not None else (os.cpu_count() or 1)
    g = graph if graph is not None else build_graph(scenario)
    prob = randomized_problem(scenario, g)
    mean = _mean_edges(scenario)
    # compile (or load from numba's cache) outside the budget
    _one_run(prob, 0, 0, 2, mean, False)

    total_runs = None
    patience = PATIENCE
    if iterations is not None:
        # at least two runs, so that a budget turns strict in time when it must
        moves = min(moves, max(1, iterations // 2))
        total_runs = math.ceil(iterations / moves)
        patience = min(PATIENCE, max(1, total_runs // 2))
    t0 = clock.now()
    deadline = t0 + time_limit if time_limit is not None else math.inf
    runs: list[_Run] = []
    best: _Run | None = None
    first_feasible = 0
    improvements = 0
    next_run = 0
    strict = False
    fruitless = 0
    with ThreadPoolExecutor(max_workers=n_workers) as pool:
        while True:
            if total_runs is not None:
                # rounds end where the search may turn strict, whatever the workers
                size = min(ROUND, total_runs - next_run)
                if not strict:
                    size = min(size, patience - fruitless)
            else:
                size = n_workers if clock.now() < deadline else 0
            if size <= 0:
                break
            batch = list(
                pool.map(
                    lambda k, strict=strict: _one_run(prob, seed, k, moves, mean, strict),
                    range(next_run, next_run + size),
                )
            )
            next_run += size
            runs.extend(batch)
            for r in batch:  # in run order
                if r.node.shape[0] == 0:
                    continue
                if first_feasible == 0:
                    first_feasible = r.run + 1
                if best is None or r.energy < best.energy:
                    best = r
                    improvements += 1
            if best is None and not strict:
                fruitless += size
                # a time budget also turns strict after a quarter of it
                late = clock.now() - t0 >= (time_limit or math.inf) / 4
                if fruitless >= patience or (total_runs is None and late):
                    strict = True
                    log.info("deceptive: no plan flies every route; the reference only must")
            if progress is not None:
                frac = (
                    next_run / total_runs
                    if total_runs is not None
                    else min(1.0, (clock.now() - t0) / (time_limit or 1.0))
                )
                progress(frac)
    wall = clock.now() - t0

    stats = DeceptiveStats(
        candidates=sum(r.moves for r in runs),
        met_endurance=sum(r.within for r in runs),
        met_spacing=sum(r.passes for r in runs),
        first_feasible=first_feasible,
        improvements=improvements,
        workers=n_workers,
        runs=len(runs),
        strict=strict,
        feasible_runs=sum(1 for r in runs if r.node.shape[0] > 0),
        routes=len(scenario.routes()),
    )
    termination = Termination.ITERATIONS if total_runs is not None else Termination.TIME_LIMIT
    result = SolveResult(
        "randomized",
        Status.NOT_FOUND,
        termination,
        bound=None,
        wall_s=wall,
        stats=stats,
        message=f"no plan within endurance and spacing in {stats.runs} annealing runs",
    )
    if best is None:
        return result
    plan = plan_from_arrays(scenario, g, best.node, best.arrive, best.depart, best.start, seed=seed)
    plan, report = finalize_plan(scenario, plan, g)
    if not report.rules_hold:  # the kernel and the checker share their tests: a bug
        raise RuntimeError(
            "deceptive kernel accepted a plan the checker refuses: "
            + "; ".join(map(str, report.violations[:3]))
        )
    stats.correlation = plan.metrics["correlation"]
    dropped = unflown_routes(plan)
    stats.routes_flown = stats.routes - len(dropped)
    stats.dropped_routes = dropped
    message = (
        f"the fleet could not fly every route: {', '.join(dropped)} not flown" if dropped else ""
    )
    result = replace(result, status=Status.FEASIBLE, objective=stats.correlation, message=message)
    return result.with_plan(plan)


def unflown_routes(plan: Plan) -> list[str]:
    """The routes of which a checked plan leaves an edge unflown (its ``route_coverage`` below
    1): an observer who sees that knows the route is not the reference."""
    return [name for name, share in plan.metrics.get("route_coverage", {}).items() if share < 1.0]
