"""The MILP driver: Model 2.2 (:mod:`feint.planning.exact.models.routing`) run by HiGHS through
Pyomo, then the spacing step (thesis §2.4, Fig 2-18).

Subtour elimination (``subtours``):

* ``cuts`` (default) — cutset inequalities added lazily (:mod:`.separation`): a root loop on
  the LP relaxation (:func:`lp_cut_rounds`), the cutsets of the LP point's likely subtours,
  then a MIP loop on each incumbent (:func:`mip_cut_rounds`). highspy has no working
  lazy-constraint callback, so "lazy" is a re-solve loop on the persistent Pyomo/HiGHS model.
* ``flow`` — the compact single-commodity flow of :mod:`feint.planning.exact.models.routing`.
* ``none`` — the thesis's Model 2.2 as it was: solutions may hold cycles detached from the
  route (Fig 2-19). Such a solution cannot be flown: it is reported ``not_found``, with the
  cycles in ``stats.subtours_found`` and the plan of the routes alone as the result's
  ``draft``.

When the time limit stops the cut loop with subtours left, they are patched into the agents'
walks (:func:`feint.planning.exact.walks.patch_walk`) and the plan is kept if the checker
accepts it. ``sum_bound`` first solves the aggregate problem min Σ_k v_k
(:func:`aggregate_bound`).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

import pyomo.environ as pyo
from pyomo.contrib.solver.common.results import SolutionStatus, TerminationCondition
from pyomo.contrib.solver.solvers.highs import Highs

from feint.core import clock
from feint.core._io import write_atomic
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import Formulation as Formulation_
from feint.core.params import MilpParams, Objective, Subtours, WarmStart
from feint.core.result import SolveResult, Stats, Status, Termination, kept
from feint.core.scenario import Scenario
from feint.planning.exact.budget import LP_SHARE, remaining
from feint.planning.exact.formulations import Directed, Formulation
from feint.planning.exact.formulations import formulation as make_formulation
from feint.planning.exact.formulations import resolve as resolve_formulation
from feint.planning.exact.model_files import MILP_FORMATS, check_model_file
from feint.planning.exact.models.routing import build_shortest_path_model, routing_data
from feint.planning.exact.prepare import prepare
from feint.planning.exact.walks import Routes, routes_to_plan
from feint.planning.exact.warm_start import finish_proven_start, finish_start, prefer_warm_start
from feint.planning.finish import SpacedStats, finalize_plan, finish, plan_value

log = logging.getLogger(__name__)


@dataclass
class CutLoopStats(Stats):
    """Counters of one cut loop (the min–max model's, or ``--sum-bound``'s aggregate one)."""

    cut_rounds: int = 0
    cuts_added: int = 0
    lp_rounds: int = 0
    lp_bound: float | None = None


@dataclass
class SumPhaseStats(Stats):
    """``--sum-bound``'s aggregate solve (every key written, null or not)."""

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
    subtours found in the last solution and ``--sum-bound``'s phase."""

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


def _mip_start(solver: Highs, values: list[tuple[Any, float]]) -> bool:
    """Hand a start solution to HiGHS (setSolution on the persistent highspy model)."""
    try:
        import highspy

        h = solver._solver_model
        var_map = solver._pyomo_var_to_solver_var_map
        sol = highspy.HighsSolution()
        col = [0.0] * h.getNumCol()
        for var, val in values:
            col[var_map[id(var)]] = val
        sol.col_value = col
        sol.value_valid = True
        return bool(h.setSolution(sol) == highspy.HighsStatus.kOk)
    except Exception as exc:  # internals of the persistent interface may move
        log.warning("MIP start not passed: %s", exc)
        return False


def make_solver() -> Highs:
    """A persistent Pyomo/HiGHS solver that, between solves of one model, looks only for new
    or removed constraints (the cuts): the drivers change nothing else after the first
    solve, and checking every variable each round costs more than HiGHS's own work on
    a few hundred nodes."""
    solver = Highs()
    au = solver.config.auto_updates
    au.check_for_new_or_removed_vars = False
    au.check_for_new_or_removed_params = False
    au.check_for_new_objective = False
    au.update_constraints = False
    au.update_vars = False
    au.update_parameters = False
    au.update_named_expressions = False
    au.update_objective = False
    return solver


class Relaxed:
    """The LP relaxation of the model on the persistent HiGHS instance, by switching its
    columns to continuous in highspy and back (the Pyomo variables keep their domains, so
    no update is sent)."""

    def __init__(self, solver: Highs, m: pyo.ConcreteModel) -> None:
        import numpy as np

        if solver._model is not m:
            solver.set_instance(m)
        self.h = solver._solver_model
        self.n = self.h.getNumCol()
        self.kept = np.array(self.h.getLp().integrality_, dtype=np.uint8)
        if len(self.kept) < self.n:
            self.kept = np.zeros(self.n, dtype=np.uint8)
        self.index = np.arange(self.n, dtype=np.int32)

    def __enter__(self) -> Relaxed:
        import numpy as np

        self.h.changeColsIntegrality(self.n, self.index, np.zeros(self.n, dtype=np.uint8))
        return self

    def __exit__(self, *exc: object) -> None:
        self.h.changeColsIntegrality(self.n, self.index, self.kept)


def highs_threads(workers: int | None) -> int | None:
    """The ``threads`` option for every HiGHS solve of one run. HiGHS keeps one thread
    scheduler per process, sized by the first solve; a later solve asking for another size
    fails ("the scheduler has already been initialized"), so an explicit thread count resets
    it first (no other solve runs in this process meanwhile: the sweep uses processes)."""
    if workers is None:
        return None
    import highspy

    highspy.Highs.resetThreadScheduler(False)
    return workers


_TERMINATION: dict[TerminationCondition, Termination] = {
    TerminationCondition.convergenceCriteriaSatisfied: Termination.OPTIMAL,
    TerminationCondition.maxTimeLimit: Termination.TIME_LIMIT,
    TerminationCondition.provenInfeasible: Termination.INFEASIBLE,
    TerminationCondition.infeasibleOrUnbounded: Termination.INFEASIBLE,
    TerminationCondition.iterationLimit: Termination.ITERATION_LIMIT,
    TerminationCondition.interrupted: Termination.INTERRUPTED,
    TerminationCondition.unbounded: Termination.UNBOUNDED,
    TerminationCondition.error: Termination.ERROR,
}


def termination_of(tc: TerminationCondition) -> Termination:
    """Pyomo's termination condition as feint's."""
    return _TERMINATION.get(tc, Termination.UNKNOWN)


def lp_cut_rounds(
    m: pyo.ConcreteModel,
    form: Formulation,
    solver: Highs,
    threads: int | None,
    deadline: float,
    stats: CutLoopStats | MilpStats,
) -> None:
    """The root loop of ``cuts``: solve the LP relaxation, add the violated fractional cutset
    inequalities, repeat until none is violated (or 100 rounds, or the deadline)."""
    with Relaxed(solver, m):
        for _ in range(100):
            if clock.now() > deadline:
                break
            res = solver.solve(
                m,
                time_limit=remaining(deadline),
                load_solutions=False,
                raise_exception_on_nonoptimal_result=False,
                threads=threads,
            )
            if res.termination_condition != TerminationCondition.convergenceCriteriaSatisfied:
                break
            res.solution_loader.load_vars()
            stats.lp_rounds += 1
            stats.lp_bound = float(res.incumbent_objective)
            n_cuts = form.separate_fractional(m)
            stats.cuts_added += n_cuts
            if not n_cuts:
                break


def mip_cut_rounds(
    m: pyo.ConcreteModel,
    form: Formulation,
    solver: Highs,
    threads: int | None,
    deadline: float,
    gap: float,
    subtours: Subtours,
    stats: CutLoopStats | MilpStats,
    start: list[tuple[Any, float]] | None = None,
) -> tuple[Termination, float | None, float | None, Routes | None]:
    """Solve the MIP; with ``cuts``, add the cutsets of the incumbent's detached components
    and solve again until it has none (or the deadline). ``start`` is a MIP start for the
    first solve.

    Returns (termination, objective, bound, routes), routes None when proved ``infeasible``
    or when no round found a solution; the bound is the best over the rounds, each round's
    model being a relaxation of the full one."""
    termination = Termination.UNKNOWN
    objective_value = bound = None
    routes: Routes | None = None
    while True:
        if start is not None and stats.cut_rounds == 0 and isinstance(stats, MilpStats):
            if solver._model is not m:
                solver.set_instance(m)
            else:
                solver.update()
            stats.warm_start = "accepted" if _mip_start(solver, start) else "rejected"
        res = solver.solve(
            m,
            time_limit=remaining(deadline),
            rel_gap=gap,
            load_solutions=False,
            raise_exception_on_nonoptimal_result=False,
            threads=threads,
        )
        stats.cut_rounds += 1
        termination = termination_of(res.termination_condition)
        if termination == Termination.INFEASIBLE:
            return termination, None, None, None
        if res.objective_bound is not None and math.isfinite(res.objective_bound):
            bound = max(float(res.objective_bound), -math.inf if bound is None else bound)
        if res.solution_status not in (SolutionStatus.feasible, SolutionStatus.optimal):
            break
        res.solution_loader.load_vars()
        objective_value = float(res.incumbent_objective)
        routes = form.routes(m)
        if subtours != "cuts" or clock.now() >= deadline:
            break
        n_cuts = form.separate_integer(m, routes)
        stats.cuts_added += n_cuts
        if not n_cuts:
            break
    return termination, objective_value, bound, routes


def aggregate_bound(
    form: Formulation,
    objective: Objective,
    subtours: Subtours,
    gap: float,
    threads: int | None,
    deadline: float,
    stats: MilpStats,
) -> tuple[float, Any] | Literal["infeasible"] | None:
    """``--sum-bound``: solve the aggregate problem min Σ_k v_k (``define_sum_objective``)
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
        ms, form, solver, threads, deadline, gap, subtours, sub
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
    in it, and ``--sum-bound``'s aggregate model is not written (its bound rows are)."""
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
) -> SolveResult:
    """Problems 1/2 by Model 2.2 with Pyomo + HiGHS, then the spacing step (Fig 2-18).

    ``formulation`` picks the model (:mod:`.formulations`): ``directed`` (the thesis's arcs,
    :mod:`feint.planning.exact.models.routing`; the only one with ``subtours`` ``flow`` and
    ``none``), ``undirected`` (edge multiplicities with parity,
    :mod:`feint.planning.exact.models.undirected`) or ``auto`` (:func:`.formulations.resolve`;
    ``stats.formulation`` says which ran). ``warm_start`` (:mod:`.prepare`) gives the MIP start;
    with the farthest-element bound it may prove the start optimal before HiGHS runs
    (``stats.incumbent`` ``warm_start``).

    ``write_model`` (``--write-model``, ``.mps`` or ``.lp``, checked before solving) writes
    the routing model as HiGHS solved it last, every cut found included
    (:func:`write_routing_model`), once the routing has stopped, whatever it found.

    ``sum_bound`` first solves the aggregate problem min Σ_k v_k (at most half of
    ``time_limit``) and adds its bound S as Σ_k v_k ≥ S and w ≥ S / N, with its cuts
    (:func:`aggregate_bound`).

    Returns
    -------
    SolveResult
        ``status`` ``optimal`` (proved within ``gap``), ``feasible`` (time limit, with a plan),
        ``not_found`` or ``infeasible`` (proved); ``stats`` a :class:`MilpStats`.
    """
    if formulation == "undirected" and subtours != "cuts":
        raise FeintError("--subtours", f"{subtours} needs --formulation directed")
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
    t0, deadline, end, g, start, d = su.started, su.deadline, su.end, su.graph, su.start, su.data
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

    def result(status: Status, termination: Termination, **kw: Any) -> SolveResult:
        return SolveResult(
            "milp", status, termination, wall_s=clock.now() - t0, stats=stats, **kw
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
            method="milp",
            stats=stats,
            end=end,
            started=t0,
        )
    )
    if proven_start is not None:
        return proven_start

    m = form.build(objective, subtours, su.floor if subtours != "none" else None)
    solver = make_solver()
    threads = highs_threads(workers)

    if sum_bound and len(d.agents) > 1:
        sum_deadline = deadline if time_limit is None else t0 + 0.5 * time_limit
        found = aggregate_bound(form, objective, subtours, gap, threads, sum_deadline, stats)
        if found == "infeasible":
            if write_model is not None:
                write_routing_model(m, write_model)  # its constraints are the aggregate's
            return result(Status.INFEASIBLE, Termination.INFEASIBLE, message="proven infeasible")
        if found is not None:
            lb, ms = found
            form.add_sum_bound(m, objective, lb, ms)

    if subtours == "cuts" and form.lp_rounds:
        lp_deadline = clock.now() + LP_SHARE * (deadline - clock.now())
        lp_cut_rounds(m, form, solver, threads, lp_deadline, stats)
        stats.seed_cuts = form.seed_cuts(m)
        stats.cuts_added += stats.seed_cuts

    values = None
    if start is not None:
        values = form.start_values(m, *start, objective)
        stats.warm_start = "incompatible" if values is None else "given"
    termination, objective_value, bound, routes = mip_cut_rounds(
        m, form, solver, threads, deadline, gap, subtours, stats, values
    )
    if write_model is not None:
        write_routing_model(m, write_model)

    if stats.lp_bound is not None and (bound is None or bound < stats.lp_bound):
        bound = stats.lp_bound  # the cut loop's LP relaxation, when the MIP stopped without one
    if su.floor is not None and subtours != "none" and (bound is None or bound < su.floor):
        bound = su.floor
    plan, has_cycles = None, False
    if routes is not None:
        has_cycles = any(routes.cycles)
        stats.subtours_found = [[[d.ids[i] for i in c] for c in cs] for cs in routes.cycles]
        patch = has_cycles and subtours != "none"
        plan = routes_to_plan(scenario, g, routes, "milp", patch=patch, objective=objective)
    incumbent = None
    if subtours != "none":  # `none` shows the model's own solution, cycles and all (Fig 2-19)
        plan, incumbent = prefer_warm_start(scenario, g, objective, plan, start, "milp")
        stats.incumbent = incumbent
    if plan is None:
        if termination == Termination.INFEASIBLE:
            return result(Status.INFEASIBLE, termination, message="proven infeasible")
        return result(
            Status.NOT_FOUND, termination, bound=bound, message="no feasible plan within the budget"
        )
    in_model = not has_cycles and (incumbent != "warm_start" or values is not None)
    proven = termination == Termination.OPTIMAL and not has_cycles and incumbent != "warm_start"
    if in_model and bound is not None:
        # a plan of the model (the solver's, or a start it held) whose value meets a proved
        # bound — the MIP's, its LP's or the farthest element's — is optimal within the gap,
        # whatever stopped HiGHS
        value = plan_value(scenario, g, plan, objective)
        proven = proven or value - bound <= gap * max(1e-9, abs(value)) + 1e-9
    res = finish(
        scenario,
        g,
        plan,
        method="milp",
        termination=termination,
        stats=stats,
        objective=objective,
        model_objective=objective_value,
        bound=bound,
        gap_limit=gap,
        proven=proven,
        time_limit=remaining(end),
        started=t0,
    )
    if not res.status.has_plan and incumbent == "solver" and start is not None:
        res = finish_start(scenario, g, start, "milp", res, stats, objective, gap, end, t0)
    if subtours == "none" and has_cycles:
        # the model's solution is the route plus detached cycles: it cannot be flown. The plan
        # of the routes alone is kept as the draft for inspection (Fig 2-19), not as the answer.
        n_cycles = sum(len(cs) for cs in routes.cycles) if routes is not None else 0
        draft = res.plan if res.plan is not None else res.draft
        assert draft is not None
        not_found = replace(
            res,
            status=Status.NOT_FOUND,
            message=f"the solution holds {n_cycles} subtours (cycles detached from the route, "
            "thesis Fig 2-19): it cannot be flown",
        )
        return not_found.with_plan(draft)
    return res


def solve(scenario: Scenario, params: MilpParams, graph: EnvironmentGraph) -> SolveResult:
    """The ``milp`` method of :data:`feint.planning.methods.METHODS`."""
    return solve_milp(scenario, graph=graph, **params.as_kwargs())


def solve_shortest_path_baseline(
    scenario: Scenario, graph: EnvironmentGraph | None = None
) -> SolveResult:
    """Model 2.1 (thesis §2.4), the baseline: min–max shortest paths with no coverage, so the
    plan it yields skips the costly reference edges and is infeasible for the mission (the
    result's ``draft``)."""
    t0 = clock.now()
    g = graph if graph is not None else build_graph(scenario)
    d = routing_data(scenario, g)
    m = build_shortest_path_model(d)
    res = Highs().solve(m, load_solutions=False, raise_exception_on_nonoptimal_result=False)
    termination = termination_of(res.termination_condition)
    if res.solution_status not in (SolutionStatus.feasible, SolutionStatus.optimal):
        return SolveResult("model-2.1", Status.INFEASIBLE, termination)
    res.solution_loader.load_vars()
    routes = Directed(d).routes(m)
    plan = routes_to_plan(scenario, g, routes, "model-2.1")
    final, _ = finalize_plan(scenario, plan, g)
    out = SolveResult(
        "model-2.1",
        Status.FEASIBLE if final.feasible else Status.NOT_FOUND,
        termination,
        objective=float(res.incumbent_objective),
        wall_s=clock.now() - t0,
    )
    return out.with_plan(final)
