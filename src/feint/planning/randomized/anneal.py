"""The deceptive planner: plans that fly every route with uninformative order, as a mixed
strategy (thesis §3.2–3.3.1), the ``randomized`` method's default score
(``score="disclosure"``).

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
``(seed, k)`` only. ``workers`` threads (one per CPU core the call may use) run a *round* of
runs at a time; the plan is the best run's in run order, so that an iteration budget gives the
same plan on any number of workers. A symmetric run treats every route alike, so the law of its
plans does not depend on which route is the reference: no adversary of
:mod:`feint.evaluation.observers`, the learned one included, can then beat chance, and
``feint evaluate`` measures how close it comes.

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
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar

import numpy as np

from feint._kernels.deceptive import anneal
from feint.core import clock
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import SpacingRule
from feint.core.plan import Plan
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


def _key(name: str, default: int = 0) -> Any:
    """A field written to the plan file under ``name``: the key the randomized method's
    ``solver`` block has there (docs/formats.md §4), whichever generator ran."""
    return field(default=default, metadata={"key": name})


@dataclass
class DeceptiveStats(Stats):
    """What the annealer's search counted and how it ran.

    The first five fields go into the plan file under the keys of the randomized method's
    solver block (given in brackets), which Algorithm 3.1's :class:`RandomizedStats
    <feint.planning.randomized.paths.RandomizedStats>` fills with its own counters.

    Attributes
    ----------
    states : int
        [``candidates``] States evaluated: one per move of every run.
    accepted_within_endurance : int
        [``met_endurance``] Accepted states that were plans but for ΔT: every agent within
        T_max, nothing mandatory parked.
    spacing_passes : int
        [``met_spacing``] Of those, the ones that improved on their run's best and kept ΔT.
    delayed : int
        Of those, the ones that kept it by launch delays (``spacing="delay"``).
    first_feasible_run : int
        [``first_feasible``] The 1-based index of the first run with a plan (0: none).
    improvements : int
        Times the best run's energy dropped, in run order.
    correlation : float
        The eq. 3.1 score of the plan (1.0 with none).
    workers : int or None
        Threads the search ran on, one per CPU core it could use.
    score : str
        ``disclosure``: what the randomized method minimised.
    runs, feasible_runs : int
        Annealing runs, and those that found a plan.
    strict : bool
        Whether the search turned strict (the fleet could not fly every route).
    routes, routes_flown : int
        Candidate routes (the reference and the deception routes), and those the plan flies.
    dropped_routes : list of str
        The routes the plan leaves out.
    """

    HEADLINE: ClassVar[tuple[str, ...]] = (
        "states",
        "accepted_within_endurance",
        "spacing_passes",
        "first_feasible_run",
        "improvements",
    )

    states: int = _key("candidates")
    accepted_within_endurance: int = _key("met_endurance")
    spacing_passes: int = _key("met_spacing")
    first_feasible_run: int = _key("first_feasible")
    improvements: int = 0
    correlation: float = 1.0
    workers: int | None = None
    score: str = "disclosure"
    runs: int = 0
    feasible_runs: int = 0
    strict: bool = False
    routes: int = 0
    routes_flown: int = 0
    dropped_routes: list[str] = field(default_factory=list)
    delayed: int = 0

    def headline(self) -> list[str]:
        """``key value`` of each :data:`HEADLINE` field under its plan-file key, so that the
        randomized method's summary names what its plan file holds whichever generator ran."""
        keys = {f.name: f.metadata.get("key", f.name) for f in dataclasses.fields(self)}
        return [f"{keys[name]} {getattr(self, name)}" for name in self.HEADLINE]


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
    delayed: int = 0


def _one_run(
    prob: RandomizedProblem, seed: int, run: int, moves: int, mean: float, strict: bool
) -> _Run:
    pb = prob.arrays
    cap = pb.max_wp + 2 * int(pb.route_off[-1])
    node = np.zeros(cap, np.int64)
    arrive = np.zeros(cap)
    depart = np.zeros(cap)
    start = np.zeros(prob.n_agents + 1, np.int64)
    energy, m, within, _tests, passes, delayed = anneal(
        run_seed(seed, run), pb, MIN_FRAGMENTS, mean, moves, T_START, T_END,
        W_OVER, W_MAX, W_DROP, W_TIME, strict, math.inf, node, arrive, depart, start,
    )  # fmt: skip
    return _Run(
        run, energy, prob.nodes[node[:m]], arrive[:m], depart[:m], start, moves, within, passes,
        delayed,
    )  # fmt: skip


def _mean_edges(scenario: Scenario) -> float:
    """The mean fragment length in edges: P_d's, for every route alike (a rule that differed
    between the reference and the deception routes would be a tell)."""
    fl = scenario.randomized.deception_fragment_edges
    return float(sum(n * p for n, p in zip(fl.lengths, fl.probabilities)))


@dataclass
class _Search:
    """What the runs of a search found: every run in run order, the best run, the 1-based
    index of the first with a plan, how often the best improved, whether the search turned
    strict, and its wall time."""

    runs: list[_Run]
    best: _Run | None
    first_feasible: int
    improvements: int
    strict: bool
    wall: float


def _runs_of(budget: Budget, moves: int) -> tuple[int, int | None, int]:
    """``(moves, total_runs, patience)`` of a budget: an iteration budget is cut into at least
    two runs (so that it turns strict in time when it must) and bounds the patience; a time
    budget has no run count."""
    if budget.iterations is None:
        return moves, None, PATIENCE
    moves = min(moves, max(1, budget.iterations // 2))
    total_runs = math.ceil(budget.iterations / moves)
    return moves, total_runs, min(PATIENCE, max(1, total_runs // 2))


def _search(
    prob: RandomizedProblem,
    seed: int,
    budget: Budget,
    moves: int,
    mean: float,
    progress: Callable[[float], None] | None,
) -> _Search:
    """Run rounds of annealing runs on ``budget.workers`` threads until the budget is spent,
    turning strict when ``patience`` symmetric runs in a row (or a quarter of a time budget)
    found no plan."""
    moves, total_runs, patience = _runs_of(budget, moves)
    t0 = clock.now()
    deadline = budget.deadline(t0)
    found = _Search([], None, 0, 0, False, 0.0)
    next_run = 0
    fruitless = 0
    with ThreadPoolExecutor(max_workers=budget.workers) as pool:
        while True:
            if total_runs is not None:
                # rounds end where the search may turn strict, whatever the workers
                size = min(ROUND, total_runs - next_run)
                if not found.strict:
                    size = min(size, patience - fruitless)
            else:
                size = budget.workers if clock.now() < deadline else 0
            if size <= 0:
                break
            batch = list(
                pool.map(
                    lambda k, strict=found.strict: _one_run(prob, seed, k, moves, mean, strict),
                    range(next_run, next_run + size),
                )
            )
            next_run += size
            found.runs.extend(batch)
            for r in batch:  # in run order
                if r.node.shape[0] == 0:
                    continue
                if found.first_feasible == 0:
                    found.first_feasible = r.run + 1
                better = found.best is None or r.energy < found.best.energy
                if better and prob.flies(r.node, r.arrive, r.depart, r.start):
                    found.best = r
                    found.improvements += 1
            if found.best is None and not found.strict:
                fruitless += size
                # a time budget also turns strict after a quarter of it
                late = clock.now() - t0 >= (budget.time_limit or math.inf) / 4
                if fruitless >= patience or (total_runs is None and late):
                    found.strict = True
                    log.info("deceptive: no plan flies every route; the reference only must")
            if progress is not None:
                progress(budget.fraction(next_run, total_runs, t0))
    found.wall = clock.now() - t0
    return found


def _stats_of(found: _Search, workers: int, routes: int) -> DeceptiveStats:
    """The counters of a search's runs (the plan's own fields are set once it is checked)."""
    return DeceptiveStats(
        states=sum(r.moves for r in found.runs),
        accepted_within_endurance=sum(r.within for r in found.runs),
        spacing_passes=sum(r.passes for r in found.runs),
        delayed=sum(r.delayed for r in found.runs),
        first_feasible_run=found.first_feasible,
        improvements=found.improvements,
        workers=workers,
        runs=len(found.runs),
        strict=found.strict,
        feasible_runs=sum(1 for r in found.runs if r.node.shape[0] > 0),
        routes=routes,
    )


def solve_deceptive(
    scenario: Scenario,
    *,
    seed: int = 0,
    iterations: int | None = None,
    time_limit: float | None = None,
    workers: int | None = None,
    moves: int = MOVES,
    spacing: SpacingRule = "delay",
    progress: Callable[[float], None] | None = None,
    graph: EnvironmentGraph | None = None,
) -> SolveResult[DeceptiveStats]:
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
        CPU cores the search may use, one thread each running annealing runs (default: all
        cores).
    moves : int
        Moves of one annealing run.
    spacing : {"delay", "reject"}
        How a plan that breaks ΔT is handled: given launch delays (Model 2.3, thesis §2.4;
        :mod:`feint._kernels.delays`) and scored with them, or passed over.
    progress : callable, optional
        Called with the fraction of the budget spent after each round of runs.
    graph : EnvironmentGraph, optional
        The scenario's graph, when the caller has built it.

    Returns
    -------
    SolveResult
        Method ``randomized``, with the checked plan of the best run (status ``feasible``) or
        none (``not_found``); ``stats`` a :class:`DeceptiveStats`.

    Raises
    ------
    FeintError
        For ``moves`` < 1, or a budget, seed or worker count the method's params refuse.

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> res = solve_deceptive(load_scenario("charles-river"), seed=1, iterations=40_000, workers=1)
    >>> res.plan.feasible, sorted(res.plan.metrics["route_correlation"]) == [
    ...     name for name, _ in sorted(load_scenario("charles-river").routes())]
    (True, True)
    """
    if isinstance(moves, bool) or moves < 1:
        raise FeintError("moves", f"must be >= 1, got {moves!r}")
    budget = resolve_budget(
        scenario, seed=seed, iterations=iterations, time_limit=time_limit, workers=workers
    )
    graph = graph if graph is not None else build_graph(scenario)
    prob = randomized_problem(scenario, graph, spacing)
    mean = _mean_edges(scenario)
    # compile (or load from numba's cache) outside the budget
    _one_run(prob, 0, 0, 2, mean, False)
    found = _search(prob, seed, budget, moves, mean, progress)

    stats = _stats_of(found, budget.workers, len(scenario.routes()))
    result = SolveResult(
        "randomized",
        Status.NOT_FOUND,
        budget.termination,
        bound=None,
        wall_s=found.wall,
        stats=stats,
        message=f"no plan within endurance and spacing in {stats.runs} annealing runs",
    )
    best = found.best
    if best is None:
        return result
    plan = plan_from_arrays(
        scenario, graph, best.node, best.arrive, best.depart, best.start, seed=seed
    )
    plan = finish_plan(scenario, plan, graph, generator="deceptive")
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
