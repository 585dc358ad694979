"""``--time-limit`` split between the routing solve and the spacing step
(`feint.planning.exact.budget`)."""

from __future__ import annotations

import math

import pytest

from feint.core.scenario import load_scenario
from feint.evaluation.check import check_plan
from feint.planning.exact.cpsat import solve_cpsat
from feint.planning.exact.milp import solve_milp


def test_time_limit_is_shared_between_routing_and_spacing() -> None:
    """``--time-limit`` bounds the whole run: the routing solve ends at 90 % of it and the
    spacing step gets what is left of the whole, at least a floor of 0.05 s."""
    from feint.planning.exact import budget

    routing, end = budget.deadlines(100.0, 6.0)
    assert routing == pytest.approx(100.0 + (1 - budget.SPACING_SHARE) * 6.0) and end == 106.0
    assert budget.deadlines(100.0, None) == (math.inf, math.inf)
    assert budget.remaining(math.inf) is None
    assert budget.remaining(0.0) == 0.05  # a deadline in the past leaves the floor


@pytest.mark.parametrize("method", ["milp", "cpsat"])
def test_time_limit_keeps_a_share_for_spacing(method: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """A run stopped by its time limit (charles-river N = 2 `cost` is not proved in 6 s; the
    warm start gives it a plan) hands the spacing step a budget within the limit, once, and
    the plan passes the checker. (That the limit holds in wall time is measured in
    ``benchmarks/bench_exact.py``, not asserted here.)"""
    import feint.planning.finish as finish_mod

    calls: list[float | None] = []  # the spacing budget
    real = finish_mod.space_plan

    def spy(plan: object, g: object, spacing: float, time_limit: float | None = None) -> object:
        calls.append(time_limit)
        return real(plan, g, spacing, time_limit)  # type: ignore[arg-type]

    monkeypatch.setattr(finish_mod, "space_plan", spy)
    sc = load_scenario("charles-river")
    limit = 6.0
    solve_fn = solve_milp if method == "milp" else solve_cpsat
    res = solve_fn(sc, objective="cost", time_limit=limit, warm_start="randomized")
    assert res.status == "feasible", res.solver
    assert res.solver["incumbent"] in {"solver", "warm_start"}
    assert len(calls) == 1 and calls[0] is not None and calls[0] <= limit
    assert res.plan is not None and check_plan(sc, res.plan).valid
