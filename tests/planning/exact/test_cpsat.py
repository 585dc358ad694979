"""The CP-SAT driver (`solve_cpsat`) on an instance too large for the quick tier."""

from __future__ import annotations

import pytest

from feint.core.scenario import load_scenario
from feint.planning.exact.cpsat import solve_cpsat
from feint.planning.exact.milp import solve_milp


@pytest.mark.slow
def test_cpsat_proves_charles_river_time() -> None:
    """CP-SAT proves the same Problem 1 optimum as the MILP on charles-river (about a minute)."""
    sc = load_scenario("charles-river")
    cp = solve_cpsat(sc, objective="time")
    milp = solve_milp(sc, objective="time")
    assert cp.status == milp.status == "optimal"
    assert cp.solver["objective"] == pytest.approx(milp.solver["objective"], abs=0.05)


def test_cpsat_takes_any_seed() -> None:
    """feint's seeds are any integer >= 0 (``feint evaluate`` draws 63-bit ones); CP-SAT's are
    32-bit: a large seed still solves, and gives the same plan twice."""
    sc = load_scenario("toy-game")
    big = 7_649_410_250_529_249_988
    one = solve_cpsat(sc, objective="time", seed=big)
    two = solve_cpsat(sc, objective="time", seed=big)
    assert one.status == "optimal" and one.plan is not None and two.plan is not None
    assert one.plan.agents == two.plan.agents
