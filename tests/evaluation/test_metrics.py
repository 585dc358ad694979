"""Eq. 3.1 and docs/formats.md §3 on plans whose correlations are computed by hand."""

from __future__ import annotations

import numpy as np
import pytest

from feint.core.scenario import Scenario
from feint.evaluation.metrics import correlations, plan_metrics
from tests.conftest import make_plan


def test_in_order_pass_is_fully_correlated(cross: Scenario) -> None:
    """Flying W-C-E in order: observations (0,10),(100,20),(100,20),(200,30): rho = 1."""
    p = make_plan(
        cross, [[("H", 0, 0), ("W", 10, 10), ("C", 20, 20), ("E", 30, 30), ("H", 52, 52)]]
    )
    total, per = correlations(cross, p)
    assert per == {"reference": pytest.approx(1.0)}
    assert total == pytest.approx(1.0)


def test_reversed_pass_is_minus_one(cross: Scenario) -> None:
    p = make_plan(
        cross, [[("H", 0, 0), ("E", 22, 22), ("C", 32, 32), ("W", 42, 42), ("H", 52, 52)]]
    )
    _, per = correlations(cross, p)
    assert per["reference"] == pytest.approx(-1.0)


def test_hand_computed_mixture(cross: Scenario) -> None:
    """Two agents fly the reference's halves out of order and the deception route once.

    Reference observations (s, t): uav1 C->E (100, 5), (200, 15); uav2 W->C (0, 40),
    (100, 50). Deception: uav1 S->C->N gives (0, 30), (100, 40), (100, 40), (200, 50): rho 1.
    """
    p = make_plan(
        cross,
        [
            [
                ("H", 0, 0),
                ("C", 5, 5),
                ("E", 15, 15),
                ("S", 30, 30),
                ("C", 40, 40),
                ("N", 50, 50),
                ("H", 80, 80),
            ],
            [("H", 0, 0), ("W", 40, 40), ("C", 50, 50), ("H", 70, 70)],
        ],
    )
    s = np.array([100, 200, 0, 100])
    t = np.array([5, 15, 40, 50])
    rho_ref = np.corrcoef(s, t)[0, 1]
    total, per = correlations(cross, p)
    assert per["reference"] == pytest.approx(rho_ref)
    assert per["deception-1"] == pytest.approx(1.0)
    # equal route lengths (200 m each): the weighted mean is the plain mean of |rho|
    assert total == pytest.approx((abs(rho_ref) + 1.0) / 2)


def test_unobserved_routes_do_not_count(cross: Scenario) -> None:
    """A route with fewer than two observations or no variance is left out; none left -> 1.0."""
    p = make_plan(cross, [[("H", 0, 0), ("W", 10, 10), ("H", 20, 20)]])
    assert correlations(cross, p) == (1.0, {})
    # E2 flight W->E is not a route edge: no observation
    q = make_plan(cross, [[("H", 0, 0), ("W", 10, 10), ("E", 30, 30), ("H", 52, 52)]])
    assert correlations(cross, q) == (1.0, {})


def test_plan_metrics(cross: Scenario) -> None:
    p = make_plan(cross, [[("H", 0, 5), ("W", 15, 15), ("H", 25, 25)], [("H", 0, 0), ("H", 0, 0)]])
    m = plan_metrics(cross, p)
    assert m.max_flight_time == 20 and m.flight_times == (20, 0)
    # the mapping a plan file holds under "metrics", in the order of docs/formats.md §2
    d = m.to_dict()
    assert list(d) == [
        "max_flight_time",
        "flight_times",
        "max_route_cost",
        "correlation",
        "route_correlation",
        "route_coverage",
        "disclosure",
    ]
    assert d["flight_times"] == [20, 0] and d["max_route_cost"] == m.max_route_cost


def test_observation_list_matches_the_score() -> None:
    """The plot's observation list and the score's sums are the same rule: Pearson's r of the
    listed observations equals rho_r on random randomized plans."""
    from feint.core.scenario import load_scenario
    from feint.evaluation.metrics import observations
    from feint.planning.randomized.paths import solve_randomized

    sc = load_scenario("urban-sample")
    for seed in range(3):
        res = solve_randomized(sc, seed=seed, iterations=30_000, workers=1)
        assert res.plan is not None
        obs = observations(sc, res.plan)
        _, per = correlations(sc, res.plan)
        assert per, "some route must be observed"
        for name, rho in per.items():
            s = np.array([o[1] for o in obs[name]])
            t = np.array([o[2] for o in obs[name]])
            assert np.corrcoef(s, t)[0, 1] == pytest.approx(rho, abs=1e-9)
