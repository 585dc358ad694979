"""``--warm-start``: the randomized plan handed to HiGHS and CP-SAT, and standing in when the
solver has no incumbent (`feint.planning.exact.warm_start`)."""

from __future__ import annotations

import math

import pytest

from feint.core.result import Termination
from feint.core.scenario import Scenario, load_scenario
from feint.evaluation.check import check_plan
from feint.planning.exact.cpsat import solve_cpsat
from feint.planning.exact.milp import solve_milp


def test_warm_start_plan_stands_in_when_the_solver_has_none(
    cross: Scenario, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A MILP run whose MIP ends with no incumbent and no bound (here: stubbed to end at the
    time limit) returns the warm start's plan, checked and not proven, with the cut loop's LP
    bound and the plan's gap; with ``--warm-start none`` it finds none (exit 3)."""
    import feint.planning.exact.milp as milp_mod

    monkeypatch.setattr(
        milp_mod, "mip_cut_rounds", lambda *a, **kw: (Termination.TIME_LIMIT, None, None, None)
    )
    # no time limit: the root LP loop runs to its end whatever the machine's speed (a cold
    # numba cache compiling the warm start's kernel could otherwise use up its share)
    res = solve_milp(cross, objective="time", warm_start="randomized")
    assert res.status == "feasible" and res.solver["incumbent"] == "warm_start"
    assert res.plan is not None and check_plan(cross, res.plan).valid
    value = max(ap.airborne for ap in res.plan.agents)
    assert res.solver["objective"] == pytest.approx(value)
    lp = res.solver["lp_bound"]
    assert res.solver["bound"] == lp and 0 < lp <= 2 * math.sqrt(5) * 10 + 20 + 1e-6
    assert res.solver["gap"] == pytest.approx((value - lp) / value)
    bare = solve_milp(cross, objective="time", warm_start="none", time_limit=30)
    assert bare.status == "not_found" and bare.plan is None
    monkeypatch.undo()
    # unstubbed: the start (one agent stays on the ground at H = s = t, which crashed the
    # start's visit count) is handed over and the optimum proved
    full = solve_milp(cross, objective="time", warm_start="randomized", time_limit=30)
    assert full.status == "optimal" and full.solver["incumbent"] == "solver"
    assert full.solver["objective"] == pytest.approx(2 * math.sqrt(5) * 10 + 20, abs=1e-3)


def test_warm_start_runs_and_reports() -> None:
    """--warm-start hands the randomized plan to HiGHS (MIP start) and CP-SAT (hints)."""
    sc = load_scenario("charles-river")
    res = solve_milp(sc, objective="time", warm_start="randomized", time_limit=60)
    assert res.solver["warm_start"] in {"accepted", "rejected", "incompatible"}
    assert res.status == "optimal" and res.solver["incumbent"] == "solver"
    small = load_scenario("fig-2-13")
    cp = solve_cpsat(small, objective="time", warm_start="randomized", time_limit=30)
    assert cp.solver["warm_start"].startswith("hinted") and cp.status == "optimal"
    ref = solve_milp(small, objective="time", time_limit=30)
    assert cp.solver["objective"] == pytest.approx(ref.solver["objective"], rel=1e-3)
