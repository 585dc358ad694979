"""Model 2.3, the launch delays that keep the spacing (thesis §2.4.3, `space_plan`)."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from feint.core.graph import build_graph
from feint.core.plan import Plan
from feint.core.scenario import Scenario
from feint.evaluation.check import check_plan
from feint.planning.spacing.solve import space_plan
from tests.conftest import make_plan


def _two_crossing(cross: Scenario) -> Plan:
    """Two agents over the cross that share three points too close in time (ΔT = 30)."""
    return make_plan(
        cross,
        [
            [("H", 0, 0), ("W", 10, 10), ("C", 20, 20), ("E", 30, 30), ("H", 52.36, 52.36)],
            [("H", 0, 0), ("S", 15, 15), ("C", 25, 25), ("N", 35, 55), ("H", 77.36, 77.36)],
        ],
        feasible=False,
    )


def _highs_returns(monkeypatch: pytest.MonkeyPatch, **result: object) -> None:
    """HiGHS replaced by a solver whose every solve returns ``result`` (imported by
    space_plan when it models a conflict)."""
    from types import SimpleNamespace

    import pyomo.contrib.solver.solvers.highs as highs_mod

    class Fake:
        def solve(self, *args: object, **kw: object) -> SimpleNamespace:
            return SimpleNamespace(**result)

    monkeypatch.setattr(highs_mod, "Highs", Fake)


def test_spacing_model_delays_only_as_needed(cross: Scenario) -> None:
    """Model 2.3 on three shared points: C (uav1 at 20 s, uav2 at 25 s), (0, -50) where uav1's
    E->H leg crosses S-C (41.18 s vs 20 s) and (-50, 0) where uav2's N->H leg crosses W-C
    (15 s vs 66.18 s). With delta = d1 - d2, ΔT = 30 needs |delta + D| >= 30 for D in
    {-5, 21.18, -51.18}: no delta >= 0 works below 81.18, and delta = -51.18 (uav2 launched
    51.18 s later) is the smallest, binding at (0, -50)."""
    p = _two_crossing(cross)
    g = build_graph(cross)
    spaced = space_plan(p, g, cross.spacing)
    assert spaced.delays[0] == 0.0
    assert spaced.delays[1] == pytest.approx(30 + 30 + math.hypot(100, 50) / 10 - 20, abs=1e-3)
    report = check_plan(cross, replace(spaced.plan, feasible=True))
    assert not [v for v in report.violations if v.kind == "spacing"]
    assert report.spacing_margin >= cross.spacing - 1e-6


def test_spacing_without_delays_in_time_launches_one_after_another(
    cross: Scenario, monkeypatch: pytest.MonkeyPatch
) -> None:
    """When HiGHS returns no delays within the budget, the agents launch in turn, each
    ΔT after the previous one lands: status ``sequential``, and the plan keeps the spacing."""
    from pyomo.contrib.solver.common.results import SolutionStatus, TerminationCondition

    _highs_returns(
        monkeypatch,
        termination_condition=TerminationCondition.maxTimeLimit,
        solution_status=SolutionStatus.noSolution,
    )
    p = _two_crossing(cross)
    spaced = space_plan(p, build_graph(cross), cross.spacing, time_limit=0.5)
    assert spaced.info["status"] == "sequential"
    assert spaced.delays == pytest.approx((0.0, 52.36 + cross.spacing), abs=1e-3)
    report = check_plan(cross, replace(spaced.plan, feasible=True))
    assert not [v for v in report.violations if v.kind == "spacing"]


def test_a_time_limited_point_that_breaks_its_rows_launches_one_after_another(
    cross: Scenario, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A solve stopped by its limit may hand back a "feasible" point that breaks the rows it
    was given (here: no delays at all). It is not trusted: the agents launch in turn, and the
    plan keeps the spacing."""
    from types import SimpleNamespace

    from pyomo.contrib.solver.common.results import SolutionStatus, TerminationCondition

    _highs_returns(
        monkeypatch,
        termination_condition=TerminationCondition.maxTimeLimit,
        solution_status=SolutionStatus.feasible,
        solution_loader=SimpleNamespace(load_vars=lambda: None),  # d stays unset: 0
    )
    p = _two_crossing(cross)
    spaced = space_plan(p, build_graph(cross), cross.spacing, time_limit=0.5)
    assert spaced.info["status"] == "sequential"
    report = check_plan(cross, replace(spaced.plan, feasible=True))
    assert not [v for v in report.violations if v.kind == "spacing"]
