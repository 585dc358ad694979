"""``time_limit`` split between the routing solve and the spacing step
(`feint.planning.exact.budget`)."""

from __future__ import annotations

import math

import pytest

from feint.core import clock
from feint.evaluation.check import check_plan
from feint.planning.exact import budget
from feint.planning.exact.cpsat import solve_cpsat
from feint.planning.exact.milp import solve_milp
from tests.conftest import cross_scenario


def test_time_limit_is_shared_between_routing_and_spacing() -> None:
    """``time_limit`` bounds the whole run: the routing solve ends at 90 % of it and the
    spacing step gets what is left of the whole, at least a floor of 0.05 s."""
    routing, end = budget.deadlines(100.0, 6.0)
    assert routing == pytest.approx(100.0 + (1 - budget.SPACING_SHARE) * 6.0) and end == 106.0
    assert budget.deadlines(100.0, None) == (math.inf, math.inf)
    assert budget.remaining(math.inf) is None
    assert budget.remaining(0.0) == 0.05  # a deadline in the past leaves the floor


class ManualClock:
    """A clock that stands still until the test moves it: the run's deadlines then depend on
    what the test does, not on the machine's speed."""

    def __init__(self, t: float) -> None:
        self.t = t

    def __call__(self) -> float:
        return self.t


@pytest.mark.parametrize("method", ["milp", "cpsat"])
def test_time_limit_keeps_a_share_for_spacing(method: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """``time_limit`` bounds the whole run on the one clock: the routing solve is handed the
    routing deadline (90 % of the limit from the start), and when it ends past that deadline
    the spacing step gets what is left of the whole run, once; the plan passes the checker.
    The clock is a manual one that the solve moves to 5.7 s of a 6-s limit, so the budgets
    are the same on any machine. (That the limit holds in wall time is measured in
    ``benchmarks/bench_exact.py``, not asserted here.)"""
    import feint.planning.exact.cpsat as cpsat_mod
    import feint.planning.exact.milp as milp_mod
    import feint.planning.finish as finish_mod

    now = ManualClock(100.0)
    spacing: list[float | None] = []  # the spacing step's budget
    routing: list[float | None] = []  # what the routing solve was handed
    real_space = finish_mod.space_plan

    def space(plan: object, g: object, gap: float, time_limit: float | None = None) -> object:
        spacing.append(time_limit)
        return real_space(plan, g, gap, time_limit)  # type: ignore[arg-type]

    monkeypatch.setattr(finish_mod, "space_plan", space)
    if method == "milp":
        real_mip = milp_mod.mip_cut_rounds

        def mip(*args: object, **kw: object) -> object:
            routing.append(args[4])  # type: ignore[arg-type]  # the deadline
            out = real_mip(*args, **kw)  # type: ignore[arg-type]
            now.t = 105.7
            return out

        monkeypatch.setattr(milp_mod, "mip_cut_rounds", mip)
    else:
        real_solver = cpsat_mod.cpsat_solver

        def solver(**kw: object) -> object:
            routing.append(100.0 + kw["seconds"])  # type: ignore[operator]
            cp = real_solver(**kw)  # type: ignore[arg-type]
            solve = cp.solve

            def timed(model: object) -> object:
                out = solve(model)  # type: ignore[arg-type]
                now.t = 105.7
                return out

            cp.solve = timed  # type: ignore[method-assign]
            return cp

        monkeypatch.setattr(cpsat_mod, "cpsat_solver", solver)
    sc = cross_scenario()
    solve_fn = solve_milp if method == "milp" else solve_cpsat
    with clock.use(now):
        res = solve_fn(sc, objective="cost", time_limit=6.0, warm_start="none")
    assert routing == [pytest.approx(100.0 + (1 - budget.SPACING_SHARE) * 6.0)]
    assert spacing == [pytest.approx(0.3)]
    assert res.status.has_plan and res.plan is not None and check_plan(sc, res.plan).valid


def test_a_node_limit_stops_highs_on_any_machine() -> None:
    """``node_limit`` (HiGHS's ``mip_max_nodes``) stops every MIP solve of the cut loop at the
    same point on any machine: ten points and two agents are not proved at the root, so the
    run ends ``feasible`` with ``iteration_limit``, a checked plan and a bound below it; the
    same limit gives the same plan twice."""
    from feint.core.instances import euclidean_instance

    sc = euclidean_instance(10, agents=2, seed=1)
    runs = [solve_milp(sc, objective="time", node_limit=1, warm_start="none") for _ in range(2)]
    res = runs[0]
    assert res.status == "feasible" and res.termination == "iteration_limit"
    assert res.plan is not None and check_plan(sc, res.plan).valid
    assert res.bound is not None and res.objective is not None and res.bound < res.objective
    assert runs[1].plan is not None and runs[1].plan.agents == res.plan.agents
