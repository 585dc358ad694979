"""The endurance the vehicles' turns leave, for the methods that time walks as straight flights
inside: the exact models (Model 2.2, CP-SAT), the staged recursions and the game.

Their models cannot see a turn: a turn's time depends on two consecutive legs, which no linear
arc time holds. Their plans are timed by the vehicles afterwards
(:func:`feint.planning.exact.walks.routes_to_plan`), and a plan within T_max in straight flights
may not be within it once its turns are flown. :func:`solve_in_rounds` therefore runs a method
with each agent's endurance less its margin
(:attr:`~feint.evaluation.timing.LegTiming.endurance_margin`), and while the plan's own times
break that endurance, again with the endurance of each agent over it lowered by its excess — the
time its turns took — up to :data:`ROUNDS` runs in the method's time limit.

What is proved stays honest. The first run's model is a relaxation of the problem with the
vehicles' times (a walk within the endurance in the vehicle's time is within it in straight
flights), so its bound holds for the plan finally kept; a later run's tighter model proves
nothing for it, so the result is ``optimal`` only when the plan's own value meets the first
run's bound, and a later run's proof of infeasibility is reported as no plan found. The
objective each model optimises is unchanged (straight-flight times or route costs); the
result's objective is the plan's own value in the vehicles' times.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

from feint.core import clock
from feint.core.graph import EnvironmentGraph
from feint.core.params import Objective, Params
from feint.core.result import SolveResult, Status
from feint.core.scenario import Scenario
from feint.core.tolerances import EPS_S
from feint.evaluation.timing import endurance_margins, fleet_timing
from feint.planning.finish import finalize_plan, plan_value

#: Runs of a method at most, each with the endurance lowered by the last plan's excess.
ROUNDS = 4

SolveFn = Callable[[Scenario, Any, EnvironmentGraph], SolveResult]


def _with_endurances(scenario: Scenario, limits: list[float]) -> Scenario:
    agents = tuple(
        dataclasses.replace(a, endurance=float(t))
        for a, t in zip(scenario.agents, limits, strict=True)
    )
    return dataclasses.replace(scenario, agents=agents)


def _left(params: Params, started: float) -> Params:
    """``params`` with the time limit that is left since ``started`` (as given without one)."""
    limit = getattr(params, "time_limit", None)
    if limit is None:
        return params
    return dataclasses.replace(params, time_limit=max(0.05, limit - (clock.now() - started)))  # type: ignore[type-var]


def solve_in_rounds(
    scenario: Scenario, params: Params, graph: EnvironmentGraph, solve: SolveFn
) -> SolveResult:
    """Run ``solve`` (a method's solve function) within the endurance the vehicles' turns leave
    (module docstring); a fleet of point masses runs once, as it is."""
    timings = fleet_timing(scenario)
    if all(t is None for t in timings):
        return solve(scenario, params, graph)
    started = clock.now()
    margins = endurance_margins(timings)
    limits = [a.endurance - float(m) for a, m in zip(scenario.agents, margins, strict=True)]
    first: SolveResult | None = None
    res: SolveResult | None = None
    rounds = 0
    while rounds < ROUNDS and min(limits) > 0:
        rounds += 1
        run_params = params if rounds == 1 else _left(params, started)
        res = solve(_with_endurances(scenario, limits), run_params, graph)
        first = first or res
        plan = res.plan if res.plan is not None else res.draft
        if res.status.has_plan or res.status == Status.INFEASIBLE or plan is None:
            break
        over = [p.airborne - t for p, t in zip(plan.agents, limits, strict=False)]
        if max(over, default=0.0) <= EPS_S:
            break  # the plan breaks another rule: lowering the endurance will not help
        limits = [t - max(0.0, x) - EPS_S for t, x in zip(limits, over, strict=False)] + limits[
            len(over) :
        ]
        limit = getattr(params, "time_limit", None)
        if limit is not None and clock.now() - started >= limit:
            break
    assert res is not None and first is not None
    return _on_the_scenario(scenario, graph, res, first, rounds)


def _on_the_scenario(
    scenario: Scenario,
    graph: EnvironmentGraph,
    res: SolveResult,
    first: SolveResult,
    rounds: int,
) -> SolveResult:
    """The last run's result judged on the scenario itself: its plan checked with the real
    endurance, the first run's bound (the only one proved for the vehicles' times), the status
    and gap from them."""
    if res.stats is not None and hasattr(res.stats, "endurance_rounds"):
        res.stats.endurance_rounds = rounds
    bound = first.bound
    status = res.status
    if res is not first and status == Status.INFEASIBLE:
        status = Status.NOT_FOUND
    plan = res.plan if res.plan is not None else res.draft
    if plan is None:
        return dataclasses.replace(res, status=status, bound=bound)
    final, _ = finalize_plan(scenario, plan, graph)
    if not status.has_plan:
        return dataclasses.replace(res, status=status, bound=bound).with_plan(final)
    kind: Objective = "cost" if getattr(res.stats, "objective_kind", None) == "cost" else "time"
    value = plan_value(scenario, final, graph, kind)
    gap = None if bound is None else abs(value - bound) / max(1e-9, abs(value))
    gap_limit = getattr(res.stats, "gap_limit", None) or 0.0
    if status == Status.OPTIMAL and res is not first:
        proven = bound is not None and value - bound <= gap_limit * max(1e-9, abs(value)) + 1e-9
        status = Status.OPTIMAL if proven else Status.FEASIBLE
    out = dataclasses.replace(
        res,
        status=status,
        bound=bound,
        gap=gap if math.isfinite(gap or 0.0) else None,
        objective=value,
    )
    return out.with_plan(final)


__all__ = ["ROUNDS", "solve_in_rounds"]
