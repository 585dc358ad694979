"""``--warm-start``: a randomized plan (Algorithm 3.1) handed to the exact solvers.

:func:`warm_start` runs the randomized planner briefly and reads its walks;
:func:`start_arcs` widens the model's arc set so that it can hold them (the MILP's MIP start
and CP-SAT's hints are set by their drivers); :func:`prefer_warm_start` keeps the randomized
plan when the solver ends with none or a worse one.
"""

from __future__ import annotations

import itertools

from feint.graph import EnvironmentGraph
from feint.params import Objective
from feint.plan import Plan
from feint.scenario import Scenario
from feint.solvers.exact.walks import Routes, routes_to_plan
from feint.solvers.finish import plan_value

#: A warm start: per agent the walk (node indices) and the areas of interest it loiters at.
Start = tuple[list[list[int]], list[set[int]]]


def warm_start(
    scenario: Scenario,
    g: EnvironmentGraph,
    *,
    seed: int,
    time_limit: float | None,
    workers: int | None,
) -> Start | None:
    """Walks of a randomized plan, searched for a fifth of ``time_limit`` (at most 2 s)."""
    from feint.solvers.randomized import solve_randomized

    res = solve_randomized(
        scenario,
        seed=seed,
        time_limit=min(2.0, (time_limit or 10.0) / 5),
        workers=workers,
        graph=g,
    )
    if res.plan is None:
        return None
    walks, loiters = [], []
    areas = {a.node: a.loiter for a in scenario.areas_of_interest}
    for ap in res.plan.agents:
        walks.append([g.index[w.node] for w in ap.waypoints])
        loiters.append(
            {
                g.index[w.node]
                for w in ap.waypoints
                if w.node in areas and w.wait >= areas[w.node] - 1e-9
            }
        )
    return walks, loiters


def start_arcs(start: Start | None) -> list[tuple[int, int]]:
    """The arcs a warm start flies: added to the model's arc set so that it can hold them."""
    return [a for w in (start[0] if start else []) for a in itertools.pairwise(w)]


def prefer_warm_start(
    scenario: Scenario,
    g: EnvironmentGraph,
    objective: Objective,
    plan: Plan | None,
    start: Start | None,
    method: str,
) -> tuple[Plan | None, str | None]:
    """With ``--warm-start``, the randomized planner's plan replaces the solver's when the
    solver has none (stopped before its first incumbent, or the start did not fit the model:
    ``warm_start`` ``incompatible``) or when it is worth less: a run with a warm start never
    returns less than the randomized planner found.

    Returns the plan and which one it is: ``"warm_start"`` (then it is not proven optimal),
    ``"solver"``, or None without a warm start.
    """
    if start is None:
        return plan, None
    start_plan = routes_to_plan(scenario, g, Routes.connected(*start), method)
    take = plan is None or plan_value(scenario, g, start_plan, objective) < plan_value(
        scenario, g, plan, objective
    )
    return (start_plan, "warm_start") if take else (plan, "solver")
