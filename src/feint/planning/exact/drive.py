"""What both exact drivers (:mod:`.milp`, :mod:`.cpsat`) do around their solver, written once:
the warm start proved optimal by the farthest-element bound before any solve, the proof of
the plan kept, and the finishing step (thesis Fig 2-18: space, check, score) with the warm
start standing in when the solver's plan fails the checker.

Every function takes the driver's :class:`~.prepare.ExactSetup` (clock, deadlines, graph,
warm start, bound) and its record, a :class:`~feint.planning.finish.SpacedStats` with an
``incumbent`` field.
"""

from __future__ import annotations

from typing import Any, TypeVar

from feint.core import clock
from feint.core.params import Objective
from feint.core.plan import Plan
from feint.core.result import SolveResult, Status, Termination
from feint.core.scenario import Scenario
from feint.planning.exact.budget import remaining
from feint.planning.exact.prepare import ExactSetup
from feint.planning.exact.warm_start import start_plan
from feint.planning.finish import SpacedStats, finish, plan_value

#: the driver's record (:class:`~.milp.MilpStats`, :class:`~.cpsat.CpsatStats`)
T = TypeVar("T", bound=SpacedStats)


def meets_bound(value: float, bound: float, gap: float) -> bool:
    """Whether a plan worth ``value`` is optimal within the relative ``gap`` of a proved lower
    ``bound`` (with an absolute 1e-9 for values near zero)."""
    return value - bound <= gap * max(1e-9, abs(value)) + 1e-9


def best_bound(*bounds: float | None) -> float | None:
    """The largest of the proved lower bounds given (None when none is)."""
    known = [b for b in bounds if b is not None]
    return max(known) if known else None


def no_plan(
    method: str, su: ExactSetup, stats: T, termination: Termination, **kw: Any
) -> SolveResult[T]:
    """The result of a run that ends without a plan: ``infeasible`` when the solver proved it
    (``termination`` infeasible), ``not_found`` otherwise; ``kw`` goes to the result
    (``bound``)."""
    infeasible = termination == Termination.INFEASIBLE
    result: SolveResult[T] = SolveResult(
        method,
        Status.INFEASIBLE if infeasible else Status.NOT_FOUND,
        termination,
        wall_s=clock.now() - su.started,
        stats=stats,
        message="proven infeasible" if infeasible else "no feasible plan within the budget",
        **kw,
    )
    return result


def finish_proven_start(
    scenario: Scenario, su: ExactSetup, objective: Objective, gap: float, *, method: str, stats: T
) -> SolveResult[T] | None:
    """The finished run when the farthest-element bound already proves the warm start
    optimal within ``gap`` (its value meets a bound valid for every plan over the model's
    arcs): the start spaced, checked and reported ``optimal`` with ``incumbent``
    ``warm_start``, without a solve. None when there is no start or no bound, or the bound
    does not meet the start."""
    if su.start is None or su.floor is None:
        return None
    plan = start_plan(scenario, su.start, su.graph, method)
    value = plan_value(scenario, plan, su.graph, objective)
    if not meets_bound(value, su.floor, gap):
        return None
    _kept_the_start(stats)
    return finish(
        scenario,
        plan,
        su.graph,
        method=method,
        termination=Termination.OPTIMAL,
        stats=stats,
        objective=objective,
        model_objective=value,
        bound=su.floor,
        gap_limit=gap,
        proven=True,
        time_limit=remaining(su.end),
        started=su.started,
    )


def _kept_the_start(stats: Any) -> None:
    """Record that the run returns the warm start's plan (each driver's record has an
    ``incumbent`` field, in its own place in the plan file)."""
    stats.incumbent = "warm_start"


def finish_exact(
    scenario: Scenario,
    su: ExactSetup,
    plan: Plan,
    *,
    method: str,
    termination: Termination,
    stats: T,
    objective: Objective,
    model_objective: float | None,
    bound: float | None,
    gap: float,
    solved: bool,
    in_model: bool,
    incumbent: str | None,
) -> SolveResult[T]:
    """Prove, space, check and score the plan a driver keeps (the solver's or the warm
    start's: ``incumbent``, :func:`~.warm_start.prefer_warm_start`).

    The plan is proved optimal within ``gap`` when the solver ``solved`` its model to
    optimality and the plan is the solver's own, or when the plan is one of the model's
    (``in_model``: the solver's, or a start the model held) and its value meets the proved
    ``bound`` — the solver's, its LP's or the farthest element's — whatever stopped the
    solver. When the solver's plan, cheaper than the start, fails the checker once spaced,
    the start is finished instead (:func:`finish_start`).
    """
    proven = solved and incumbent != "warm_start"
    if in_model and bound is not None and not proven:
        proven = meets_bound(plan_value(scenario, plan, su.graph, objective), bound, gap)
    res = finish(
        scenario,
        plan,
        su.graph,
        method=method,
        termination=termination,
        stats=stats,
        objective=objective,
        model_objective=model_objective,
        bound=bound,
        gap_limit=gap,
        proven=proven,
        time_limit=remaining(su.end),
        started=su.started,
    )
    if not res.status.has_plan and incumbent == "solver" and su.start is not None:
        res = finish_start(
            scenario, su, res, method=method, stats=stats, objective=objective, gap=gap
        )
    return res


def finish_start(
    scenario: Scenario,
    su: ExactSetup,
    failed: SolveResult[T],
    *,
    method: str,
    stats: T,
    objective: Objective,
    gap: float,
) -> SolveResult[T]:
    """When the solver's plan, cheaper than the start, still breaks a rule once spaced and
    checked (a patched walk, a spacing the step could not keep), finish the start instead:
    a run with a start never ends without a plan the start would have given. The failed
    plan's violations stay in ``stats.violations``; ``incumbent`` becomes ``warm_start``.
    Returns ``failed`` when the start fails too."""
    assert su.start is not None
    violations = stats.violations
    _kept_the_start(stats)
    res = finish(
        scenario,
        start_plan(scenario, su.start, su.graph, method),
        su.graph,
        method=method,
        termination=failed.termination,
        stats=stats,
        objective=objective,
        model_objective=None,
        bound=failed.bound,
        gap_limit=gap,
        proven=False,
        time_limit=remaining(su.end),
        started=su.started,
    )
    if not res.status.has_plan:
        return failed
    stats.violations = violations
    return res


__all__ = [
    "best_bound",
    "finish_exact",
    "finish_proven_start",
    "finish_start",
    "meets_bound",
    "no_plan",
]
