"""A mixed fleet (thesis §5.2) in both generators: an area of interest that requires a sensor is
loitered at only by an agent carrying it, and each agent flies from its own launch site to its
own recovery site."""

from __future__ import annotations

from dataclasses import replace

import pytest

from feint.core.scenario import Scenario, load_scenario
from feint.evaluation.check import check_plan
from feint.planning.methods import plan


def _sensor_fleet() -> Scenario:
    """urban-sample with two agents of which only uav2, the slower, carries ``ir``, which two
    of the four areas require."""
    sc = load_scenario("urban-sample").with_agent_count(2)
    a1, a2 = sc.agents
    agents = (a1, replace(a2, speed=a2.speed * 0.8, sensors=frozenset({"ir"})))
    areas = tuple(
        replace(area, sensor="ir") if area.node in ("a2", "a3") else area
        for area in sc.areas_of_interest
    )
    return replace(sc, agents=agents, areas_of_interest=areas)


@pytest.mark.parametrize("score", ["disclosure", "thesis"])
def test_a_sensor_area_is_loitered_at_only_by_a_carrier(score: str) -> None:
    sc = _sensor_fleet()
    loiter = {area.node: area.loiter for area in sc.areas_of_interest}
    for seed in (1, 2, 3):
        res = plan(sc, "randomized", score=score, iterations=60_000, workers=1, seed=seed)
        assert res.plan is not None and check_plan(sc, res.plan).valid
        held = {
            (ap.name, w.node)
            for ap in res.plan.agents
            for w in ap.waypoints
            if w.node in loiter and w.wait >= loiter[w.node] - 1e-6
        }
        assert ("uav2", "a2") in held and ("uav2", "a3") in held
        assert ("uav1", "a2") not in held and ("uav1", "a3") not in held
