"""The finishing steps every method shares (thesis Fig 2-18, right-hand side).

* :func:`finalize_plan` — the one checker (:func:`feint.evaluation.check.check_plan`) and the one
  metric (:func:`feint.evaluation.metrics.plan_metrics`) on a method's plan; ``feasible`` and
  ``metrics`` are set from their results, never by a method. Every plan any method returns passes
  through here.
* :func:`finish` — for methods that plan walks launched together (the exact and the staged methods):
  space them in time (Model 2.3, :func:`feint.planning.spacing.solve.space_plan`; with the
  vehicles' margin where agents have a vehicle block, widened while ``feint fly`` finds the flown
  tracks too close), finalize, then derive the status and the gap from the checked plan.

This module sits above both :mod:`feint.evaluation.check` and :mod:`feint.evaluation.metrics`, which
do not import each other.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, replace
from typing import Any, TypeVar

from feint.core import clock
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import Objective
from feint.core.plan import Fleet, Plan
from feint.core.result import SolveResult, Stats, Status, Termination, kept
from feint.core.scenario import Scenario
from feint.evaluation.check import CheckReport, check_plan
from feint.evaluation.fly import fly_plan
from feint.evaluation.metrics import plan_metrics, route_costs
from feint.evaluation.timing import LegTiming, fleet_timing, spacing_margin
from feint.planning.spacing.solve import SpacingResult, space_plan

log = logging.getLogger(__name__)


def finalize_plan(
    scenario: Scenario, plan: Plan, graph: EnvironmentGraph | None = None
) -> tuple[Plan, CheckReport]:
    """Check a method's plan, score it, and set ``feasible``, ``metrics`` and ``fleet`` from the
    results. Methods pass the graph they built; it is built here only when none is given.

    Returns the plan and the checker's report (without the ``flag`` violation: the flag now
    matches the rules).
    """
    graph = graph if graph is not None else build_graph(scenario)
    report = check_plan(scenario, replace(plan, feasible=True), graph)
    feasible = report.rules_hold
    metrics = {**plan.metrics, **plan_metrics(scenario, plan, graph).to_dict()}
    if math.isfinite(report.spacing_margin):
        metrics["spacing_margin"] = report.spacing_margin
    final = replace(plan, feasible=feasible, metrics=metrics, fleet=Fleet.of(scenario))
    kept = tuple(v for v in report.violations if v.kind != "flag")
    return final, replace(report, violations=kept)


def plan_value(
    scenario: Scenario, plan: Plan, graph: EnvironmentGraph, objective: Objective
) -> float:
    """The objective of a plan, recomputed in floats: the max over the agents of the airborne
    time (``time``, Problem 1) or the route cost (``cost``, Problem 2); spacing changes
    neither."""
    per_agent = (
        [ap.airborne for ap in plan.agents]
        if objective == "time"
        else route_costs(scenario, plan, graph)
    )
    return max(per_agent) if per_agent else 0.0


@dataclass
class SpacedStats(Stats):
    """What :func:`finish` adds to a method's record: the model's own objective value beside
    the plan's, the gap asked for, the spacing step's report and the launch delays."""

    objective_kind: str | None = None
    model_objective: float | None = kept()
    gap_limit: float | None = kept()
    spacing: dict[str, Any] | None = None
    launch_delays: list[float] | None = None
    violations: list[str] | None = None
    #: where an agent has a vehicle block: whether its vehicles fly the plan keeping the
    #: endurance and ΔT (``feint fly``)
    flies: bool | None = None
    #: where an agent has a vehicle block: the runs within the endurance its turns leave
    #: (:func:`feint.planning.endurance.solve_in_rounds`)
    endurance_rounds: int | None = None


#: the record of the method :func:`finish` finishes
T = TypeVar("T", bound=SpacedStats)
#: Spacing rounds of :func:`_space_to_fly`: ΔT plus the vehicles' margin, then twice and
#: three times the margin while the flown tracks break ΔT.
FLY_ROUNDS = 3


def _flies(scenario: Scenario, plan: Plan) -> bool:
    """Whether the vehicles fly a valid plan keeping the endurance and ΔT (``feint fly``); a
    leg too short for the acceptance radius is not flown as planned."""
    try:
        return fly_plan(scenario, plan).holds
    except FeintError:
        return False


def _space_to_fly(
    scenario: Scenario,
    plan: Plan,
    graph: EnvironmentGraph,
    timings: tuple[LegTiming | None, ...],
    time_limit: float | None,
) -> tuple[SpacingResult, Plan, CheckReport, bool | None]:
    """Space ``plan`` (Model 2.3) and check it; where an agent has a vehicle block, ΔT is kept
    with the vehicles' margin (:func:`feint.evaluation.timing.spacing_margin`), and while the
    vehicles do not fly the checked plan keeping ΔT (``feint fly``) it is spaced again with
    a wider margin, up to :data:`FLY_ROUNDS` times; the first plan that flies, else the last
    checked one, is kept. Returns the spacing, the plan, its check and whether it flies
    (None for point masses)."""
    margin = spacing_margin(timings) if scenario.spacing > 0 else 0.0
    rounds = FLY_ROUNDS if any(t is not None for t in timings) else 1
    start = clock.now()
    for r in range(rounds):
        left = time_limit  # the first round has it all; a later one what is left
        if r > 0 and time_limit is not None:
            left = max(0.05, time_limit - (clock.now() - start))
        spaced = space_plan(plan, graph, scenario.spacing + (r + 1) * margin, left)
        final, report = finalize_plan(scenario, spaced.plan, graph)
        if rounds == 1:
            return spaced, final, report, None
        flies = final.feasible and _flies(scenario, final)
        if flies or not final.feasible:
            break
    return spaced, final, report, flies


def finish(
    scenario: Scenario,
    plan: Plan,
    graph: EnvironmentGraph,
    *,
    method: str,
    termination: Termination,
    stats: T,
    objective: Objective,
    model_objective: float | None,
    bound: float | None,
    gap_limit: float,
    proven: bool,
    time_limit: float | None,
    started: float,
) -> SolveResult[T]:
    """Space → check → status and gap.

    Parameters
    ----------
    plan : Plan
        The method's walks, every agent launched at t = 0.
    graph : EnvironmentGraph
        The scenario's graph.
    termination : Termination
        Why the method stopped.
    stats : SpacedStats
        The method's record (the result's ``stats``, of its type); its shared fields are filled
        here.
    model_objective, bound : float or None
        The model's objective value of the solution and the best proven bound.
    proven : bool
        Whether the method proved the solution optimal; the status is ``optimal`` only then,
        and only when the checked plan is feasible.
    time_limit : float or None
        Seconds left for the spacing step.
    started : float
        ``clock.now()`` at the start of the solve, for the wall time.

    Returns
    -------
    SolveResult
        ``optimal``/``feasible`` with the checked plan, or ``not_found`` with the checker's
        first violations in ``stats.violations`` and the plan kept as ``draft``.
    """
    timings = fleet_timing(scenario)
    spaced, final, report, flies = _space_to_fly(scenario, plan, graph, timings, time_limit)
    value = plan_value(scenario, final, graph, objective)
    if any(t is not None for t in timings) and objective == "time" and bound is not None:
        # the model timed its legs as straight flights: its proof holds for the vehicle's
        # times only where the plan's own value meets the bound
        proven = proven and value - bound <= gap_limit * max(1e-9, abs(value)) + 1e-9
    status = Status.NOT_FOUND
    if final.feasible:
        status = Status.OPTIMAL if proven else Status.FEASIBLE
    rel_gap = None
    if bound is not None:
        # the gap of the plan returned: a plan patched from a solution with subtours is worth
        # more than the model's objective of that solution
        ref = value if final.agents else model_objective
        if ref is not None:
            rel_gap = abs(ref - bound) / max(1e-9, abs(ref))
    stats.objective_kind = objective
    stats.model_objective = model_objective
    stats.gap_limit = gap_limit
    stats.spacing = spaced.info
    stats.launch_delays = list(spaced.delays)
    stats.flies = flies
    if not report.rules_hold:
        stats.violations = [str(v) for v in report.violations[:5]]
        log.info("%s plan infeasible: %s", method, "; ".join(stats.violations))
    result: SolveResult[T] = SolveResult(
        method=method,
        status=status,
        termination=termination,
        objective=value,
        bound=bound,
        gap=rel_gap,
        wall_s=clock.now() - started,
        stats=stats,
        message="" if status.has_plan else "the plan breaks a rule of docs/formats.md §2",
    )
    return result.with_plan(final)


__all__ = ["SpacedStats", "finalize_plan", "finish", "plan_value"]
