"""The temporal-spacing step of Fig 2-18: Model 2.3 (generalised) run with HiGHS, lazily.

:func:`space_plan` takes a plan whose agents all launch at t = 0 and delays launches so that
every shared point of docs/formats.md §2 keeps ``spacing``. Conflicts come from the one
geometry kernel (:func:`feint._kernels.spacing.shared_offsets`); only the pairs that violate ΔT
are put in the model at first, and after each solve every shared pair is re-checked with the
delays and the violated ones are added, until none is left.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

from feint._kernels.spacing import shared_offsets
from feint.core import clock
from feint.core.arrays import plan_arrays
from feint.core.graph import EnvironmentGraph
from feint.core.plan import Plan, shift_agent
from feint.core.tolerances import EPS_S

if TYPE_CHECKING:
    from feint.planning.spacing.model import Conflict

#: Seconds for Model 2.3 when the caller gives no time limit.
SPACING_TIME_LIMIT = 30.0
#: The shortest HiGHS solve of a round, whatever is left of the budget.
MIN_ROUND_S = 0.2


@dataclass(frozen=True)
class SpacingResult:
    plan: Plan
    delays: tuple[float, ...]
    info: dict[str, Any]


def _violated(conflicts: list[Conflict], delays: list[float], spacing: float) -> list[int]:
    out = []
    for q, (a, b, dmin, dmax) in enumerate(conflicts):
        shift = delays[a] - delays[b]
        lo, hi = dmin + shift, dmax + shift
        gap = lo if lo > 0 else (-hi if hi < 0 else 0.0)
        if gap < spacing - EPS_S:
            out.append(q)
    return out


def space_plan(
    plan: Plan, graph: EnvironmentGraph, spacing: float, time_limit: float | None = None
) -> SpacingResult:
    """Delay agents' launches (Model 2.3) so that ``plan`` keeps temporal ``spacing``, within
    ``time_limit`` seconds (default :data:`SPACING_TIME_LIMIT`). When no delays are found in
    time, the agents launch one after the other (status ``sequential``), which always keeps
    the spacing.

    Returns the shifted plan, the delays and ``info`` (rounds, conflicts modelled, max delay).
    """
    t0 = clock.now()
    n = len(plan.agents)
    info: dict[str, Any] = {"rounds": 0, "conflicts": 0, "max_delay": 0.0}
    if spacing <= 0 or n < 2:
        return SpacingResult(plan, tuple([0.0] * n), info | {"wall_s": 0.0})
    arr = plan_arrays(plan, graph)
    conflicts: list[Conflict] = [
        (a, b, dmin, dmax)
        for a, _, b, _, dmin, dmax, *_ in shared_offsets(
            arr.x, arr.y, arr.arrive, arr.depart, arr.start, graph.exempt_points()
        )
    ]
    delays = [0.0] * n
    pending = _violated(conflicts, delays, spacing)
    info["shared_pairs"] = len(conflicts)
    if not pending:
        return SpacingResult(plan, tuple(delays), info | {"wall_s": clock.now() - t0})
    # Pyomo and HiGHS are needed only when there is a conflict to model: the randomized
    # planner's plans never get here, so it runs without them
    from pyomo.contrib.solver.common.results import SolutionStatus, TerminationCondition
    from pyomo.contrib.solver.solvers.highs import Highs

    from feint.planning.spacing.model import add_conflict, build_spacing_model, spacing_horizon

    horizon = spacing_horizon([a.airborne for a in plan.agents], spacing)
    big_m = horizon + spacing + max(max(abs(c[2]), abs(c[3])) for c in conflicts)
    # a margin above the solver's tolerances, so its delays pass the checker: a binary within
    # HiGHS's integrality tolerance (1e-6) of 0 or 1 relaxes a disjunction by up to 1e-6 big-M
    model = build_spacing_model(n, spacing + 1e-4 + 2e-6 * big_m, horizon, big_m)
    solver = Highs()
    added: set[int] = set()
    budget = SPACING_TIME_LIMIT if time_limit is None else time_limit
    info["status"] = "optimal"
    while pending:
        for q in pending:
            if q not in added:
                add_conflict(model, conflicts[q])
                added.add(q)
        remaining = max(MIN_ROUND_S, budget - (clock.now() - t0))
        res = solver.solve(
            model,
            time_limit=remaining,
            load_solutions=False,
            raise_exception_on_nonoptimal_result=False,
        )
        info["rounds"] += 1
        optimal = res.termination_condition == TerminationCondition.convergenceCriteriaSatisfied
        found = optimal or res.solution_status in (SolutionStatus.feasible, SolutionStatus.optimal)
        if found:
            res.solution_loader.load_vars()
            delays = [max(0.0, float(model.d[k].value or 0.0)) for k in range(n)]
            pending = _violated(conflicts, delays, spacing)
            if optimal and any(q in added for q in pending):
                raise RuntimeError("spacing model returned delays that break a modelled conflict")
        if not found or any(q in added for q in pending):
            # no delays found in time (a solve stopped by its limit may hand back a point that
            # breaks its own rows): launch each agent spacing after the previous one lands,
            # which separates every shared point (the model's horizon H)
            delays = _sequential(plan, spacing)
            info["status"] = "sequential"
            break
        if not optimal:
            info["status"] = "time_limit"
    info["conflicts"] = len(added)
    info["max_delay"] = max(delays)
    info["wall_s"] = clock.now() - t0
    shifted = replace(
        plan, agents=tuple(shift_agent(a, d) for a, d in zip(plan.agents, delays, strict=True))
    )
    return SpacingResult(shifted, tuple(delays), info)


def _sequential(plan: Plan, spacing: float) -> list[float]:
    """Launch delays that fly the agents one after another, each ``spacing`` after the previous
    one lands: every shared point separated, whatever the conflicts."""
    delays, acc = [], 0.0
    for a in plan.agents:
        delays.append(acc)
        acc += a.airborne + spacing
    return delays
