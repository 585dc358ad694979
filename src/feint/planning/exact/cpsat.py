"""The CP-SAT driver: Problems 1 and 2 (thesis §2.2) as OR-Tools CP-SAT models
(:mod:`feint.planning.exact.models.sat`, one ``add_circuit`` per agent), hinted with the warm
start, then the spacing step (thesis Fig 2-18) through :mod:`.drive`."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from ortools.sat.python import cp_model

from feint.core import clock
from feint.core._io import write_atomic
from feint.core.graph import EnvironmentGraph
from feint.core.params import CpsatParams, Objective, WarmStart
from feint.core.result import SolveResult, Termination
from feint.core.scenario import Scenario
from feint.planning.exact.drive import best_bound, finish_exact, finish_proven_start, no_plan
from feint.planning.exact.model_files import CPSAT_FORMATS
from feint.planning.exact.models.routing import RoutingData
from feint.planning.exact.models.sat import SCALE, CpsatModel, build_cpsat_model
from feint.planning.exact.prepare import ExactSetup, prepare
from feint.planning.exact.walks import Routes, routes_to_plan
from feint.planning.exact.warm_start import Start, prefer_warm_start, start_values_of
from feint.planning.finish import SpacedStats


@dataclass
class CpsatStats(SpacedStats):
    """CP-SAT's record: the arc set's size, the search's branches and conflicts, the warm
    start's hints and which plan was kept."""

    arcs: int = 0
    floor: float | None = None
    start_s: float | None = None
    warm_start: str | None = None
    branches: int | None = None
    conflicts: int | None = None
    incumbent: str | None = None


_TERMINATION = {
    cp_model.OPTIMAL: Termination.OPTIMAL,
    cp_model.FEASIBLE: Termination.TIME_LIMIT,
    cp_model.INFEASIBLE: Termination.INFEASIBLE,
    cp_model.MODEL_INVALID: Termination.MODEL_INVALID,
}


def hint(cm: Any, d: RoutingData, walks: list[list[int]], loiters: list[set[int]]) -> str:
    """Hint a warm-start route set to CP-SAT: the k-th visit of a node takes its k-th copy.
    Returns what ``stats.warm_start`` records."""
    u = cm.copies
    hinted = 0
    for k in d.agents:
        walk = walks[k]
        seen: dict[int, int] = {}
        copies = []
        for p, node in enumerate(walk):
            last = p == len(walk) - 1 and p > 0
            if last and not d.path(k) and node == d.start(k):
                copies.append(cm.closing)
                continue
            copy = seen.get(node, 0)
            seen[node] = copy + 1
            copies.append(node * u + copy)
        if any(c > u for c in seen.values()):
            continue  # visits a node more often than the model allows
        steps = set(itertools.pairwise(copies))
        if d.path(k):
            steps.add((copies[-1], cm.closing))
        for tail, heads in cm.succ[k].items():
            for head, lit in heads:
                if tail != head and tail != cm.closing:
                    cm.model.add_hint(lit, (tail, head) in steps)
        for (v, kk), z in cm.loiter.items():
            if kk == k:
                cm.model.add_hint(z, v in loiters[k])
        hinted += 1
    return "hinted" if hinted == len(d.agents) else f"hinted {hinted} of {len(d.agents)} agents"


def _export_cpsat(model: cp_model.CpModel, path: Path) -> None:
    if not model.export_to_file(str(path)):
        raise OSError(f"CP-SAT could not write its model to {path}")


def solve_cpsat(
    scenario: Scenario,
    *,
    objective: Objective = "cost",
    time_limit: float | None = None,
    gap: float = 1e-4,
    warm_start: WarmStart = "routing",
    seed: int = 0,
    workers: int | None = None,
    graph: EnvironmentGraph | None = None,
    write_model: str | Path | None = None,
    work_limit: float | None = None,
) -> SolveResult[CpsatStats]:
    """Problems 1/2 with OR-Tools CP-SAT (one circuit per agent), then the spacing step
    (thesis §2.2, Fig 2-18).

    Parameters
    ----------
    workers : int, optional
        The CPU cores the call may use: CP-SAT's search workers and the randomized warm
        start's threads. Without it CP-SAT runs one worker (deterministic, and with
        ``linearization_level = 2`` the strongest routing bound: with two workers its default
        portfolio has no LP-based subsolver) and the warm start every core.
    write_model : path, optional
        Write the CP-SAT model, hints included, as a protocol buffer before solving: text for
        ``.pbtxt``, binary for ``.pb`` (checked first, before any work).
    work_limit : float, optional
        Stop the search after this much of CP-SAT's deterministic time (its measure of work,
        ``max_deterministic_time``; termination ``iteration_limit``): a budget that, with one
        worker, ends at the same point on any machine.

    Returns
    -------
    SolveResult
        ``optimal`` (proved within ``gap``), ``feasible``, ``not_found`` or ``infeasible``
        (proved); ``stats`` a :class:`CpsatStats`.
    """
    su = prepare(
        scenario,
        method="cpsat",
        formats=CPSAT_FORMATS,
        objective=objective,
        time_limit=time_limit,
        warm_start_kind=warm_start,
        seed=seed,
        workers=workers,
        graph=graph,
        write_model=write_model,
    )
    d = su.data
    stats = CpsatStats(
        objective_kind=objective, arcs=len(d.arcs), floor=su.floor, start_s=su.start_s
    )
    # write_model wants the solver's model: the run solves even when the bound proves the start
    if write_model is None:
        proven_start = finish_proven_start(
            scenario, su, objective, gap, method="cpsat", stats=stats
        )
        if proven_start is not None:
            return proven_start
    cm = build_cpsat_model(d, objective)
    if su.floor is not None:
        # valid for every plan: times are rounded up in the model, costs to the nearest unit
        # per arc (at most n·U arcs a walk)
        slack = 0.0 if objective == "time" else 0.5 * d.n * d.max_visits
        cm.model.add(cm.objective >= math.floor(su.floor * SCALE - slack))
    if su.start is not None:
        start = hinted_order(d, su.start, objective)
        su = replace(su, start=start)
        stats.warm_start = hint(cm, d, *start)
    if write_model is not None:
        write_atomic(write_model, lambda tmp: _export_cpsat(cm.model, tmp))
    solver = cpsat_solver(
        seed=seed,
        gap=gap,
        workers=workers,
        seconds=None if time_limit is None else max(0.1, su.deadline - clock.now()),
        work_limit=work_limit,
    )
    code = solver.solve(cm.model)
    termination = _TERMINATION.get(code, Termination.UNKNOWN)
    stopped = code in (cp_model.FEASIBLE, cp_model.UNKNOWN)
    if stopped and work_limit is not None and solver.deterministic_time >= work_limit:
        termination = Termination.ITERATION_LIMIT
    stats.branches = solver.num_branches
    stats.conflicts = solver.num_conflicts
    return _finish_cpsat(scenario, su, cm, solver, code, termination, stats, objective, gap)


def hinted_order(d: RoutingData, start: Start, objective: Objective) -> Start:
    """The warm start with identical agents in the order the CP-SAT model expects: by value,
    largest first (:func:`feint.planning.exact.models.sat.define_symmetry_constraints`)."""
    if not d.identical_agents:
        return start
    values = start_values_of(d, start, objective)
    order = sorted(d.agents, key=lambda k: -values[k])
    return [start[0][k] for k in order], [start[1][k] for k in order]


def cpsat_solver(
    *,
    seed: int,
    gap: float,
    workers: int | None,
    seconds: float | None,
    work_limit: float | None,
) -> cp_model.CpSolver:
    """A CP-SAT solver with feint's settings: ``workers`` search workers (one without it),
    ``linearization_level = 2``, the seed, the gap and the limits."""
    solver = cp_model.CpSolver()
    solver.parameters.num_workers = 1 if workers is None else workers
    solver.parameters.linearization_level = 2
    # CP-SAT's seed is a 32-bit integer; feint's seeds are any integer >= 0
    solver.parameters.random_seed = seed % (2**31 - 1)
    solver.parameters.relative_gap_limit = gap
    if seconds is not None:
        solver.parameters.max_time_in_seconds = seconds
    if work_limit is not None:
        solver.parameters.max_deterministic_time = work_limit
    return solver


def _finish_cpsat(
    scenario: Scenario,
    su: ExactSetup,
    cm: CpsatModel,
    solver: cp_model.CpSolver,
    code: Any,
    termination: Termination,
    stats: CpsatStats,
    objective: Objective,
    gap: float,
) -> SolveResult[CpsatStats]:
    """Read CP-SAT's solution, keep it or the warm start's plan, and finish the run."""
    d = su.data
    plan = None
    found = code in (cp_model.OPTIMAL, cp_model.FEASIBLE)
    if found:
        loiters = [
            {v for (v, kk), z in cm.loiter.items() if kk == k and solver.value(z)} for k in d.agents
        ]
        routes = Routes.connected((cm.walk(solver, d, k) for k in d.agents), loiters)
        plan = routes_to_plan(scenario, su.graph, routes, "cpsat")
    plan, incumbent = prefer_warm_start(scenario, plan, su.graph, su.start, objective, "cpsat")
    stats.incumbent = incumbent
    if plan is None:
        return no_plan("cpsat", su, stats, termination)
    has_bound = code not in (cp_model.INFEASIBLE, cp_model.MODEL_INVALID)
    bound = best_bound(solver.best_objective_bound / SCALE if has_bound else None, su.floor)
    return finish_exact(
        scenario,
        su,
        plan,
        method="cpsat",
        termination=termination,
        stats=stats,
        objective=objective,
        model_objective=solver.objective_value / SCALE if found else None,
        bound=bound,
        gap=gap,
        solved=code == cp_model.OPTIMAL,
        # a start that CP-SAT was hinted is a solution of its model
        in_model=incumbent != "warm_start" or stats.warm_start == "hinted",
        incumbent=incumbent,
    )


def solve(
    scenario: Scenario, params: CpsatParams, graph: EnvironmentGraph
) -> SolveResult[CpsatStats]:
    """The ``cpsat`` method of :data:`feint.planning.methods.METHODS`."""
    return solve_cpsat(scenario, graph=graph, **params.as_kwargs())


__all__ = ["CpsatStats", "cpsat_solver", "hint", "solve", "solve_cpsat"]
