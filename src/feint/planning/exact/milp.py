"""The MILP driver: Model 2.2 (:mod:`feint.planning.exact.models.routing`) run by HiGHS through
Pyomo, then the spacing step (thesis §2.4, Fig 2-18).

Subtour elimination (``subtours``):

* ``cuts`` (default) — cutset inequalities added lazily (:mod:`.separation`): a root loop on
  the LP relaxation, the cutsets of the LP point's likely subtours, then a MIP loop on each
  incumbent (:mod:`.cut_loops`).
* ``flow`` — the compact single-commodity flow of :mod:`feint.planning.exact.models.routing`.
* ``none`` — the thesis's Model 2.2 as it was: solutions may hold cycles detached from the
  route (Fig 2-19). Such a solution cannot be flown: it is reported ``not_found``, with the
  cycles in ``stats.subtours_found`` and the plan of the routes alone as the result's
  ``draft``.

When a limit stops the cut loop with subtours left, they are patched into the agents' walks
(:func:`feint.planning.exact.walks.patch_walk`) and the plan is kept if the checker accepts
it. ``sum_bound`` first solves the aggregate problem min Σ_k v_k (:func:`aggregate_bound`).
The proof, the finishing step and the warm start standing in are :mod:`.drive`'s, shared with
the CP-SAT driver.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

import pyomo.environ as pyo
from pyomo.contrib.solver.common.results import SolutionStatus
from pyomo.contrib.solver.solvers.highs import Highs

from feint.core import clock
from feint.core._io import write_atomic
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import Formulation as Formulation_
from feint.core.params import MilpParams, Objective, Subtours, WarmStart
from feint.core.result import SolveResult, Stats, Status, Termination, kept
from feint.core.scenario import Scenario
from feint.planning.exact.budget import LP_SHARE
from feint.planning.exact.cut_loops import (
    CutLoopStats,
    highs_threads,
    lp_cut_rounds,
    make_solver,
    mip_cut_rounds,
    termination_of,
)
from feint.planning.exact.drive import best_bound, finish_exact, finish_proven_start, no_plan
from feint.planning.exact.formulations import Directed, Formulation
from feint.planning.exact.formulations import formulation as make_formulation
from feint.planning.exact.formulations import resolve as resolve_formulation
from feint.planning.exact.model_files import MILP_FORMATS, check_model_file
from feint.planning.exact.models.routing import build_shortest_path_model, routing_data
from feint.planning.exact.prepare import ExactSetup, prepare
from feint.planning.exact.walks import Routes, routes_to_plan
from feint.planning.exact.warm_start import prefer_warm_start
from feint.planning.finish import SpacedStats, finalize_plan


@dataclass
class SumPhaseStats(Stats):
    """``sum_bound``'s aggregate solve (every key written, null or not)."""

    termination: str | None = kept()
    objective: float | None = kept()
    bound: float | None = kept()
    lp_bound: float | None = kept()
    cut_rounds: int = 0
    cuts_added: int = 0
    wall_s: float = 0.0


@dataclass
class MilpStats(SpacedStats):
    """The MILP's record: the subtour handling, the cut loops' counters, the warm start, the
    subtours found in the last solution and ``sum_bound``'s phase."""

    formulation: str | None = None
    subtours: str | None = None
    floor: float | None = None
    start_s: float | None = None
    cut_rounds: int = 0
    cuts_added: int = 0
    lp_rounds: int = 0
    arcs: int = 0
    lp_bound: float | None = None
    seed_cuts: int | None = None
    warm_start: str | None = None
    incumbent: str | None = None
    subtours_found: list[list[list[str]]] | None = None
    sum_bound: float | None = None
    sum_phase: SumPhaseStats | None = field(default=None)


def aggregate_bound(
    form: Formulation,
    objective: Objective,
    subtours: Subtours,
    gap: float,
    threads: int | None,
    deadline: float,
    stats: MilpStats,
    node_limit: int | None = None,
) -> tuple[float, Any] | Literal["infeasible"] | None:
    """``sum_bound``: solve the aggregate problem min Σ_k v_k (``define_sum_objective``)
    with the same subtour handling (lazy cuts, without the seeded ones) until ``deadline``; its
    best proven bound S gives the min–max model Σ_k v_k ≥ S and w ≥ S / N (``add_sum_bound``):
    max_k v_k ≥ (1/N) Σ_k v_k for every plan.

    Returns (S, the aggregate model, whose cut log holds the cuts it found, each valid for
    every agent) — S less a relative 1e-6 for the solver's tolerances — or ``"infeasible"``
    (the constraints are the min–max model's, so it is infeasible too), or None when no bound
    above -inf was proved."""
    t0 = clock.now()
    ms = form.sum_model(objective, subtours)
    solver = make_solver()
    sub = CutLoopStats()
    if subtours == "cuts" and form.lp_rounds:
        lp_cut_rounds(ms, form, solver, threads, deadline, sub)
    termination, value, bound, _ = mip_cut_rounds(
        ms, form, solver, threads, deadline, gap, subtours, sub, node_limit=node_limit
    )
    stats.sum_phase = SumPhaseStats(
        termination=str(termination),
        objective=value,
        bound=bound,
        lp_bound=sub.lp_bound,
        cut_rounds=sub.cut_rounds,
        cuts_added=sub.cuts_added,
        wall_s=clock.now() - t0,
    )
    if termination == Termination.INFEASIBLE:
        return "infeasible"
    if bound is None:
        return None
    lb = bound - 1e-6 * max(1.0, abs(bound))
    stats.sum_bound = lb
    return lb, ms


def write_routing_model(m: pyo.ConcreteModel, path: str | Path) -> None:
    """Write a routing model (Model 2.2 with its cutsets) as MPS (``.mps``) or CPLEX LP
    (``.lp``), with the model's names (``x(i_j_k)`` for x_ijk, node indices in
    ``EnvironmentGraph.ids`` order), atomically. The file is the MILP HiGHS solved last, for
    another solver or a re-solve: a cut found on the last incumbent after the deadline is not
    in it, and ``sum_bound``'s aggregate model is not written (its bound rows are)."""
    check_model_file(path, MILP_FORMATS, "milp")
    fmt = Path(path).suffix.lower()[1:]  # Pyomo's writer names: mps, lp
    write_atomic(
        path,
        lambda tmp: m.write(str(tmp), format=fmt, io_options={"symbolic_solver_labels": True}),
    )


def solve_milp(
    scenario: Scenario,
    *,
    objective: Objective = "cost",
    formulation: Formulation_ = "auto",
    subtours: Subtours = "cuts",
    time_limit: float | None = None,
    gap: float = 1e-4,
    warm_start: WarmStart = "routing",
    seed: int = 0,
    workers: int | None = None,
    graph: EnvironmentGraph | None = None,
    sum_bound: bool = False,
    write_model: str | Path | None = None,
    node_limit: int | None = None,
) -> SolveResult[MilpStats]:
    """Problems 1/2 by Model 2.2 with Pyomo + HiGHS, then the spacing step (thesis §2.4,
    Fig 2-18).

    ``formulation`` picks the model (:mod:`.formulations`): ``directed`` (the thesis's arcs,
    :mod:`feint.planning.exact.models.routing`; the only one with ``subtours`` ``flow`` and
    ``none``), ``undirected`` (edge multiplicities with parity,
    :mod:`feint.planning.exact.models.undirected`) or ``auto`` (:func:`.formulations.resolve`;
    ``stats.formulation`` says which ran). ``warm_start`` (:mod:`.prepare`) gives the MIP start;
    with the farthest-element bound it may prove the start optimal before HiGHS runs
    (``stats.incumbent`` ``warm_start``).

    ``write_model`` (``.mps`` or ``.lp``, checked before solving) writes the routing model as
    HiGHS solved it last, every cut found included (:func:`write_routing_model`), once the
    routing has stopped, whatever it found.

    ``sum_bound`` first solves the aggregate problem min Σ_k v_k (at most half of
    ``time_limit``) and adds its bound S as Σ_k v_k ≥ S and w ≥ S / N, with its cuts
    (:func:`aggregate_bound`).

    ``workers`` is the CPU cores the call may use: HiGHS's threads and the randomized warm
    start's. ``node_limit`` bounds the branch-and-bound nodes of every MIP solve (HiGHS's
    ``mip_max_nodes``): a budget that ends at the same point on any machine.

    Returns
    -------
    SolveResult
        ``status`` ``optimal`` (proved within ``gap``), ``feasible`` (a limit stopped it, with
        a plan), ``not_found`` or ``infeasible`` (proved); ``stats`` a :class:`MilpStats`.
    """
    if formulation == "undirected" and subtours != "cuts":
        raise FeintError("subtours", f"{subtours} needs formulation directed")
    su = prepare(
        scenario,
        method="milp",
        formats=MILP_FORMATS,
        objective=objective,
        time_limit=time_limit,
        warm_start_kind=warm_start,
        seed=seed,
        workers=workers,
        graph=graph,
        write_model=write_model,
    )
    d = su.data
    chosen = resolve_formulation(formulation, d, subtours)
    form = make_formulation(chosen, d)
    stats = MilpStats(
        objective_kind=objective,
        formulation=chosen,
        subtours=subtours,
        arcs=len(d.arcs),
        floor=su.floor,
        start_s=su.start_s,
    )
    # write_model wants the solver's model: the run solves even when the bound proves the start
    if write_model is None:
        proven_start = finish_proven_start(scenario, su, objective, gap, method="milp", stats=stats)
        if proven_start is not None:
            return proven_start

    m = form.build(objective, subtours, su.floor if subtours != "none" else None)
    threads = highs_threads(workers)
    if sum_bound and len(d.agents) > 1:
        sum_deadline = su.deadline if time_limit is None else su.started + 0.5 * time_limit
        found = aggregate_bound(
            form, objective, subtours, gap, threads, sum_deadline, stats, node_limit
        )
        if found == "infeasible":
            if write_model is not None:
                write_routing_model(m, write_model)  # its constraints are the aggregate's
            return no_plan("milp", su, stats, Termination.INFEASIBLE)
        if found is not None:
            lb, ms = found
            form.add_sum_bound(m, objective, lb, ms)
    run = route(m, form, su, objective, subtours, gap, threads, stats, node_limit)
    if write_model is not None:
        write_routing_model(m, write_model)
    return _finish_milp(scenario, su, run, objective, subtours, gap, stats)


@dataclass(frozen=True)
class Routing:
    """What the routing solve of :func:`route` ended with: why it stopped, the model's value
    of its last solution, the best proved bound, the routes (None without a solution) and the
    MIP start's values (None without a start, or when the model could not hold it)."""

    termination: Termination
    objective: float | None
    bound: float | None
    routes: Routes | None
    start_values: list[tuple[Any, float]] | None


def route(
    m: pyo.ConcreteModel,
    form: Formulation,
    su: ExactSetup,
    objective: Objective,
    subtours: Subtours,
    gap: float,
    threads: int | None,
    stats: MilpStats,
    node_limit: int | None = None,
) -> Routing:
    """The routing solve: with ``cuts``, the root loop of fractional cutsets (for at most
    :data:`~.budget.LP_SHARE` of the routing time left) and the seeded cutsets of the LP
    point's likely subtours; then the MIP from the warm start, cut loop and all, until the
    routing deadline. The bound is the best of the MIP's and the root loop's LP."""
    solver = make_solver()
    if subtours == "cuts" and form.lp_rounds:
        lp_deadline = clock.now() + LP_SHARE * (su.deadline - clock.now())
        lp_cut_rounds(m, form, solver, threads, lp_deadline, stats)
        stats.seed_cuts = form.seed_cuts(m)
        stats.cuts_added += stats.seed_cuts
    values = None
    if su.start is not None:
        values = form.start_values(m, *su.start, objective)
        stats.warm_start = "incompatible" if values is None else "given"
    termination, value, bound, routes = mip_cut_rounds(
        m, form, solver, threads, su.deadline, gap, subtours, stats, values, node_limit=node_limit
    )
    # the cut loop's LP relaxation bounds the model too, when the MIP stopped without a bound
    return Routing(termination, value, best_bound(bound, stats.lp_bound), routes, values)


def _finish_milp(
    scenario: Scenario,
    su: ExactSetup,
    run: Routing,
    objective: Objective,
    subtours: Subtours,
    gap: float,
    stats: MilpStats,
) -> SolveResult[MilpStats]:
    """The plan of the routing's solution (its subtours patched), or the warm start's when it
    is better, finished (:func:`~.drive.finish_exact`); ``none``'s solution with subtours is
    reported ``not_found`` with its plan as the draft (Fig 2-19)."""
    d, routes = su.data, run.routes
    # the farthest element bounds every plan, but not `none`'s model, which allows subtours
    bound = best_bound(run.bound, su.floor if subtours != "none" else None)
    plan, has_cycles = None, False
    if routes is not None:
        has_cycles = any(routes.cycles)
        stats.subtours_found = [[[d.ids[i] for i in c] for c in cs] for cs in routes.cycles]
        patch = has_cycles and subtours != "none"
        plan = routes_to_plan(scenario, su.graph, routes, "milp", patch=patch, objective=objective)
    incumbent = None
    if subtours != "none":  # `none` shows the model's own solution, cycles and all (Fig 2-19)
        plan, incumbent = prefer_warm_start(scenario, plan, su.graph, su.start, objective, "milp")
        stats.incumbent = incumbent
    if plan is None:
        infeasible = run.termination == Termination.INFEASIBLE
        return no_plan("milp", su, stats, run.termination, bound=None if infeasible else bound)
    res = finish_exact(
        scenario,
        su,
        plan,
        method="milp",
        termination=run.termination,
        stats=stats,
        objective=objective,
        model_objective=run.objective,
        bound=bound,
        gap=gap,
        solved=run.termination == Termination.OPTIMAL and not has_cycles,
        in_model=not has_cycles and (incumbent != "warm_start" or run.start_values is not None),
        incumbent=incumbent,
    )
    if subtours == "none" and has_cycles:
        assert routes is not None
        return _unflyable(res, sum(len(cs) for cs in routes.cycles))
    return res


def _unflyable(res: SolveResult[MilpStats], n_cycles: int) -> SolveResult[MilpStats]:
    """``none``'s solution is the route plus detached cycles: it cannot be flown. The plan of
    the routes alone is kept as the draft for inspection (Fig 2-19), not as the answer."""
    draft = res.plan if res.plan is not None else res.draft
    assert draft is not None
    not_found = replace(
        res,
        status=Status.NOT_FOUND,
        message=f"the solution holds {n_cycles} subtours (cycles detached from the route, "
        "thesis Fig 2-19): it cannot be flown",
    )
    return not_found.with_plan(draft)


def solve(
    scenario: Scenario, params: MilpParams, graph: EnvironmentGraph
) -> SolveResult[MilpStats]:
    """The ``milp`` method of :data:`feint.planning.methods.METHODS`."""
    return solve_milp(scenario, graph=graph, **params.as_kwargs())


def solve_shortest_path_baseline(
    scenario: Scenario, graph: EnvironmentGraph | None = None
) -> SolveResult:
    """Model 2.1 (thesis §2.4), the baseline: min–max shortest paths with no coverage, so the
    plan it yields skips the costly reference edges and is infeasible for the mission (the
    result's ``draft``)."""
    t0 = clock.now()
    graph = graph if graph is not None else build_graph(scenario)
    d = routing_data(scenario, graph)
    m = build_shortest_path_model(d)
    res = Highs().solve(m, load_solutions=False, raise_exception_on_nonoptimal_result=False)
    termination = termination_of(res.termination_condition)
    if res.solution_status not in (SolutionStatus.feasible, SolutionStatus.optimal):
        return SolveResult("model-2.1", Status.INFEASIBLE, termination)
    res.solution_loader.load_vars()
    routes = Directed(d).routes(m)
    plan = routes_to_plan(scenario, graph, routes, "model-2.1")
    final, _ = finalize_plan(scenario, plan, graph)
    out = SolveResult(
        "model-2.1",
        Status.FEASIBLE if final.feasible else Status.NOT_FOUND,
        termination,
        objective=float(res.incumbent_objective),
        wall_s=clock.now() - t0,
    )
    return out.with_plan(final)
