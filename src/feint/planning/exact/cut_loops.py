"""The HiGHS side of the MILP driver (:mod:`.milp`): the persistent Pyomo/HiGHS solver, the
LP relaxation on it, the MIP start, and the two cut loops of subtour elimination ``cuts``
(thesis §2.4, Fig 2-19) — a root loop on the LP relaxation (:func:`lp_cut_rounds`) and a MIP
loop on each incumbent (:func:`mip_cut_rounds`). highspy has no working lazy-constraint
callback, so "lazy" is a re-solve loop on the persistent model.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Any, Protocol

import pyomo.environ as pyo
from pyomo.contrib.solver.common.results import SolutionStatus, TerminationCondition
from pyomo.contrib.solver.solvers.highs import Highs

from feint.core import clock
from feint.core.params import Subtours
from feint.core.result import Stats, Termination
from feint.planning.exact.budget import remaining
from feint.planning.exact.formulations import Formulation
from feint.planning.exact.walks import Routes

log = logging.getLogger(__name__)


class CutCounters(Protocol):
    """What a cut loop counts in the driver's record (:class:`CutLoopStats`, or the MILP's
    :class:`~.milp.MilpStats`)."""

    cut_rounds: int
    cuts_added: int
    lp_rounds: int
    lp_bound: float | None
    warm_start: str | None


@dataclass
class CutLoopStats(Stats):
    """Counters of one cut loop (the min–max model's, or ``sum_bound``'s aggregate one)."""

    cut_rounds: int = 0
    cuts_added: int = 0
    lp_rounds: int = 0
    lp_bound: float | None = None
    warm_start: str | None = None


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
    stats: CutCounters,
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
    stats: CutCounters,
    start: list[tuple[Any, float]] | None = None,
    *,
    node_limit: int | None = None,
) -> tuple[Termination, float | None, float | None, Routes | None]:
    """Solve the MIP; with ``cuts``, add the cutsets of the incumbent's detached components
    and solve again until it has none (or the deadline). ``start`` is a MIP start for the
    first solve; ``node_limit`` bounds the branch-and-bound nodes of each solve (HiGHS's
    ``mip_max_nodes``; termination ``iteration_limit``).

    Returns (termination, objective, bound, routes), routes None when proved ``infeasible``
    or when no round found a solution; the bound is the best over the rounds, each round's
    model being a relaxation of the full one."""
    termination = Termination.UNKNOWN
    objective_value = bound = None
    routes: Routes | None = None
    while True:
        if start is not None and stats.cut_rounds == 0:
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
            solver_options={} if node_limit is None else {"mip_max_nodes": node_limit},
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


__all__ = [
    "CutCounters",
    "CutLoopStats",
    "Relaxed",
    "highs_threads",
    "lp_cut_rounds",
    "make_solver",
    "mip_cut_rounds",
    "termination_of",
]
