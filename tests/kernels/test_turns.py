"""The vehicle's leg times inside the generators' kernels (:mod:`feint._kernels.turns`, inlined
in the layouts of the annealer and of Algorithm 3.1) are those that every other planner reads
through :func:`feint.evaluation.timing.schedule_agent`: one timing model, not two."""

from __future__ import annotations

import itertools
import math

import pytest

from feint.core.graph import build_graph
from feint.core.scenario import load_scenario
from feint.evaluation.timing import agent_timing, schedule_agent
from feint.planning.methods import plan


@pytest.mark.parametrize("score", ["disclosure", "thesis"])
def test_the_kernels_time_a_plan_as_schedule_agent_does(score: str) -> None:
    """urban-sample (a 45°/s multirotor): each agent's stated times in a randomized plan (an
    iteration budget) are those of its walk, waits and launch timed by its vehicle outside the
    kernel, to round-off, and some legs take longer than the straight flight."""
    sc = load_scenario("urban-sample")
    assert agent_timing(sc, 0) is not None
    res = plan(sc, "randomized", seed=5, iterations=20_000, score=score, workers=1)
    assert res.plan is not None
    g = build_graph(sc)
    slower = 0
    for k, ap in enumerate(res.plan.agents):
        wps = ap.waypoints
        walk = [g.index[w.node] for w in wps]
        timed = schedule_agent(sc, g, k, walk, [w.depart - w.arrive for w in wps], wps[0].depart)
        assert len(timed.waypoints) == len(wps)
        for a, b in zip(timed.waypoints, wps, strict=True):
            assert a.arrive == pytest.approx(b.arrive, abs=1e-6)
            assert a.depart == pytest.approx(b.depart, abs=1e-6)
        for a, b in itertools.pairwise(wps):
            slower += b.arrive - a.depart > math.dist((a.x, a.y), (b.x, b.y)) / 13.5 + 0.1
    assert slower > 0  # the turns are timed, not straight flights
