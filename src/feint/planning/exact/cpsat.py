"""The CP-SAT driver: Problems 1 and 2 as OR-Tools CP-SAT models
(:mod:`feint.planning.exact.models.sat`, one ``add_circuit`` per agent), then the spacing step
(thesis Fig 2-18)."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ortools.sat.python import cp_model

from feint.core import clock
from feint.core._io import write_atomic
from feint.core.graph import EnvironmentGraph
from feint.core.params import CpsatParams, Objective, WarmStart
from feint.core.result import SolveResult, Status, Termination
from feint.core.scenario import Scenario
from feint.planning.exact.budget import remaining
from feint.planning.exact.model_files import CPSAT_FORMATS
from feint.planning.exact.models.routing import RoutingData
from feint.planning.exact.models.sat import SCALE, build_cpsat_model
from feint.planning.exact.prepare import prepare
from feint.planning.exact.walks import Routes, routes_to_plan
from feint.planning.exact.warm_start import (
    finish_proven_start,
    finish_start,
    prefer_warm_start,
    start_values_of,
)
from feint.planning.finish import SpacedStats, finish, plan_value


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
            if last and d.source == d.target and node == d.source:
                copies.append(cm.closing)
                continue
            copy = seen.get(node, 0)
            seen[node] = copy + 1
            copies.append(node * u + copy)
        if any(c > u for c in seen.values()):
            continue  # visits a node more often than the model allows
        steps = set(itertools.pairwise(copies))
        if d.source != d.target:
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
) -> SolveResult:
    """Problems 1/2 with OR-Tools CP-SAT (one circuit per agent), then the spacing step.

    CP-SAT runs with one worker and ``linearization_level = 2``: with two workers its default
    portfolio has no LP-based subsolver and the routing bound stays weak. ``write_model``
    (``--write-model``, checked first) writes the CP-SAT model, hints included, as a protocol
    buffer before solving: text for ``.pbtxt``, binary for ``.pb``.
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
    t0, deadline, end, g, start, d = su.started, su.deadline, su.end, su.graph, su.start, su.data
    stats = CpsatStats(
        objective_kind=objective, arcs=len(d.arcs), floor=su.floor, start_s=su.start_s
    )
    # --write-model wants the solver's model: the run solves even when the bound proves the start
    proven_start = (
        None
        if write_model is not None
        else finish_proven_start(
            scenario,
            g,
            objective,
            start,
            su.floor,
            gap,
            method="cpsat",
            stats=stats,
            end=end,
            started=t0,
        )
    )
    if proven_start is not None:
        return proven_start
    cm = build_cpsat_model(d, objective)
    if su.floor is not None:
        # valid for every plan: times are rounded up in the model, costs to the nearest unit
        # per arc (at most n·U arcs a walk)
        slack = 0.0 if objective == "time" else 0.5 * d.n * d.max_visits
        cm.model.add(cm.objective >= math.floor(su.floor * SCALE - slack))
    if start is not None:
        if d.identical_agents:
            # CP-SAT orders identical agents by value, largest first
            # (feint.planning.exact.models.sat)
            values = start_values_of(d, start, objective)
            order = sorted(d.agents, key=lambda k: -values[k])
            start = [start[0][k] for k in order], [start[1][k] for k in order]
        stats.warm_start = hint(cm, d, *start)
    if write_model is not None:
        write_atomic(write_model, lambda tmp: _export_cpsat(cm.model, tmp))
    solver = cp_model.CpSolver()
    solver.parameters.num_workers = 1
    solver.parameters.linearization_level = 2
    # CP-SAT's seed is a 32-bit integer; feint's seeds are any integer >= 0
    solver.parameters.random_seed = seed % (2**31 - 1)
    solver.parameters.relative_gap_limit = gap
    if time_limit is not None:
        solver.parameters.max_time_in_seconds = max(0.1, deadline - clock.now())
    code = solver.solve(cm.model)
    termination = _TERMINATION.get(code, Termination.UNKNOWN)
    stats.branches = solver.num_branches
    stats.conflicts = solver.num_conflicts
    plan = None
    found = code in (cp_model.OPTIMAL, cp_model.FEASIBLE)
    if found:
        loiters = [
            {v for (v, kk), z in cm.loiter.items() if kk == k and solver.value(z)} for k in d.agents
        ]
        routes = Routes.connected((cm.walk(solver, d, k) for k in d.agents), loiters)
        plan = routes_to_plan(scenario, g, routes, "cpsat")
    plan, incumbent = prefer_warm_start(scenario, g, objective, plan, start, "cpsat")
    stats.incumbent = incumbent
    if plan is None:
        infeasible = code == cp_model.INFEASIBLE
        return SolveResult(
            "cpsat",
            Status.INFEASIBLE if infeasible else Status.NOT_FOUND,
            termination,
            wall_s=clock.now() - t0,
            stats=stats,
            message="proven infeasible" if infeasible else "no feasible plan within the budget",
        )
    has_bound = code not in (cp_model.INFEASIBLE, cp_model.MODEL_INVALID)
    bound = solver.best_objective_bound / SCALE if has_bound else None
    if su.floor is not None and (bound is None or bound < su.floor):
        bound = su.floor
    proven = code == cp_model.OPTIMAL and incumbent != "warm_start"
    if bound is not None and (incumbent != "warm_start" or stats.warm_start == "hinted"):
        value = plan_value(scenario, g, plan, objective)
        proven = proven or value - bound <= gap * max(1e-9, abs(value)) + 1e-9
    res = finish(
        scenario,
        g,
        plan,
        method="cpsat",
        termination=termination,
        stats=stats,
        objective=objective,
        model_objective=solver.objective_value / SCALE if found else None,
        bound=bound,
        gap_limit=gap,
        proven=proven,
        time_limit=remaining(end),
        started=t0,
    )
    if not res.status.has_plan and incumbent == "solver" and start is not None:
        res = finish_start(scenario, g, start, "cpsat", res, stats, objective, gap, end, t0)
    return res


def solve(scenario: Scenario, params: CpsatParams, graph: EnvironmentGraph) -> SolveResult:
    """The ``cpsat`` method of :data:`feint.planning.methods.METHODS`."""
    return solve_cpsat(scenario, graph=graph, **params.as_kwargs())
