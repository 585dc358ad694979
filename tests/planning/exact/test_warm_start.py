"""``warm_start``: the randomized plan handed to HiGHS and CP-SAT, and standing in when the
solver has no incumbent (`feint.planning.exact.warm_start`). The randomized search reads the
one clock: a stepping clock gives it one chunk of candidates on one thread, the same plan on
any machine; the exact solves have no time limit and run to their proof."""

from __future__ import annotations

import math

import pytest

from feint.core import clock
from feint.core.result import Termination
from feint.core.scenario import Scenario, load_scenario
from feint.evaluation.check import check_plan
from feint.planning.exact.cpsat import solve_cpsat
from feint.planning.exact.milp import solve_milp


def one_chunk() -> clock.SteppingClock:
    """A clock on which the randomized warm start's 2-s search draws one chunk: one reading
    at its start, one before the chunk, and one that finds the budget spent."""
    return clock.SteppingClock(step=1.0)


def test_warm_start_plan_stands_in_when_the_solver_has_none(
    cross: Scenario, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A MILP run whose MIP ends with no incumbent and no bound (here: stubbed to end at the
    time limit) returns the warm start's plan, checked and not proven, with the cut loop's LP
    bound and the plan's gap; with ``warm_start="none"`` it finds none (exit 3)."""
    import feint.planning.exact.milp as milp_mod

    monkeypatch.setattr(
        milp_mod, "mip_cut_rounds", lambda *a, **kw: (Termination.TIME_LIMIT, None, None, None)
    )
    with clock.use(one_chunk()):
        res = solve_milp(cross, objective="time", warm_start="randomized", workers=1)
    assert res.status == "feasible" and res.solver["incumbent"] == "warm_start"
    assert res.plan is not None and check_plan(cross, res.plan).valid
    value = max(ap.airborne for ap in res.plan.agents)
    assert res.solver["objective"] == pytest.approx(value)
    lp = res.solver["lp_bound"]
    assert res.solver["bound"] == lp and 0 < lp <= 2 * math.sqrt(5) * 10 + 20 + 1e-6
    assert res.solver["gap"] == pytest.approx((value - lp) / value)
    bare = solve_milp(cross, objective="time", warm_start="none")
    assert bare.status == "not_found" and bare.plan is None
    monkeypatch.undo()
    # unstubbed: the start (one agent stays on the ground at H = s = t, which crashed the
    # start's visit count) is handed over and the optimum proved
    with clock.use(one_chunk()):
        full = solve_milp(cross, objective="time", warm_start="randomized", workers=1)
    assert full.status == "optimal" and full.solver["incumbent"] == "solver"
    assert full.solver["objective"] == pytest.approx(2 * math.sqrt(5) * 10 + 20, abs=1e-3)


@pytest.mark.parametrize("objective", ["time", "cost"])
def test_warm_start_runs_and_reports(objective: str) -> None:
    """``warm_start="randomized"`` hands the randomized plan to HiGHS (a MIP start it
    accepts) and CP-SAT (hints for every agent); both prove the same optimum, the solver's."""
    sc = load_scenario("fig-2-13")
    with clock.use(one_chunk()):
        res = solve_milp(sc, objective=objective, warm_start="randomized", workers=1)  # type: ignore[arg-type]
    with clock.use(one_chunk()):
        cp = solve_cpsat(sc, objective=objective, warm_start="randomized", workers=1)  # type: ignore[arg-type]
    assert res.solver["warm_start"] == "accepted" and cp.solver["warm_start"] == "hinted"
    for out in (res, cp):
        assert out.status == "optimal" and out.solver["incumbent"] == "solver"
        assert out.plan is not None and check_plan(sc, out.plan).valid
    assert cp.solver["objective"] == pytest.approx(res.solver["objective"], rel=1e-3)
