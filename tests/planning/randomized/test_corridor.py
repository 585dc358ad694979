"""Spacing by timing in both generators (issue: a corridor gets a plan): on a plain corridor —
every agent must fly the one street — rejecting candidates that break ΔT finds no plan, and
the launch delays of Model 2.3 find the shortest one."""

from __future__ import annotations

import itertools

import pytest

from feint.core.instances import corridor_instance
from feint.core.result import Status
from feint.evaluation.check import check_plan
from feint.planning.methods import plan


@pytest.mark.parametrize("score", ["disclosure", "thesis"])
@pytest.mark.parametrize("agents", [2, 3])
def test_a_corridor_is_planned_by_delays_and_not_by_rejection(score: str, agents: int) -> None:
    sc = corridor_instance(agents=agents)
    budget = {"iterations": 20_000, "workers": 1, "score": score}
    refused = plan(sc, "randomized", spacing="reject", **budget)
    assert refused.status is Status.NOT_FOUND and refused.plan is None
    res = plan(sc, "randomized", **budget)
    assert res.plan is not None and res.status is Status.FEASIBLE
    assert check_plan(sc, res.plan).valid
    assert res.stats.delayed > 0
    launches = sorted(ap.waypoints[0].depart for ap in res.plan.agents)
    assert launches[0] == 0.0
    assert all(b - a >= sc.spacing - 1e-6 for a, b in itertools.pairwise(launches))


def test_the_annealer_flies_a_lone_route_in_the_shortest_time() -> None:
    """With no deception route there is nothing to hide, and the annealer minimises the
    longest flight: here the street itself, 1900 m at 10 m/s, the MILP's optimum."""
    sc = corridor_instance(agents=2)
    res = plan(sc, "randomized", iterations=40_000, workers=1)
    assert res.plan is not None
    assert max(ap.airborne for ap in res.plan.agents) == pytest.approx(190.0)
