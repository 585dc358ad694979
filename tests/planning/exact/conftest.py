"""Shared by the exact-method tests: the backends, and one call that runs any of them."""

from __future__ import annotations

from feint.core.result import SolveResult
from feint.core.scenario import Scenario
from feint.planning.exact.cpsat import solve_cpsat
from feint.planning.exact.milp import solve_milp

BACKENDS = ["milp-cuts", "milp-flow", "cpsat"]


def solve(backend: str, sc: Scenario, objective: str, **kw: object) -> SolveResult:
    """Run ``backend`` (``milp-<subtours>`` or ``cpsat``) on ``sc`` with the same options."""
    if backend == "cpsat":
        return solve_cpsat(sc, objective=objective, **kw)  # type: ignore[arg-type]
    return solve_milp(sc, objective=objective, subtours=backend.split("-")[1], **kw)  # type: ignore[arg-type]
