"""Spacing by timing (feint._kernels.delays): the launch delays of Model 2.3 inside the
generators keep ΔT as the checker's kernel judges it, and each is the smallest that does."""

from __future__ import annotations

import random

import numpy as np
import pytest

from feint._kernels.delays import delay_launches
from feint._kernels.spacing import spacing_conflicts
from feint.core.arrays import PlanArrays, plan_arrays
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.scenario import load_scenario
from feint.planning.randomized.oracle import draw_candidate, lay_out


def _layouts(
    name: str, agents: int, n: int, seed: int
) -> tuple[list[PlanArrays], EnvironmentGraph]:
    sc = load_scenario(name).with_agent_count(agents)
    graph = build_graph(sc)
    rnd = random.Random(seed)
    layouts = [plan_arrays(lay_out(sc, draw_candidate(sc, rnd), graph), graph) for _ in range(n)]
    return layouts, graph


@pytest.mark.parametrize("agents", [2, 3])
def test_delays_keep_spacing_and_are_the_smallest(agents: int) -> None:
    """On random Algorithm 3.1 layouts (every agent launching at t = 0) of urban-sample at
    ΔT 60 s: after the delays no shared point is closer than ΔT; a layout that kept ΔT is left
    as it was; agent 0 is never delayed; and the last agent launched any earlier — at a few
    delays below its own, the earlier agents' fixed — breaks ΔT."""
    arrays, graph = _layouts("urban-sample", agents, 120, 3)
    ex = graph.exempt_points()
    spacing = 60.0
    delayed = kept = 0
    for arr in arrays:
        arrive, depart = arr.arrive.copy(), arr.depart.copy()
        _, before = spacing_conflicts(arr.x, arr.y, arrive, depart, arr.start, spacing, ex)
        delay = np.zeros(agents)
        moved = delay_launches(arr.x, arr.y, arrive, depart, arr.start, spacing, ex, delay)
        _, after = spacing_conflicts(arr.x, arr.y, arrive, depart, arr.start, spacing, ex)
        assert not after
        assert moved == bool(before)
        assert delay[0] == 0.0 and (delay >= 0).all()
        for a in range(agents):
            sl = slice(arr.start[a], arr.start[a + 1])
            np.testing.assert_array_equal(arrive[sl], arr.arrive[sl] + delay[a])
        if not before:
            kept += 1
            assert not delay.any()
            continue
        delayed += 1
        last = agents - 1
        sl = slice(arr.start[last], arr.start[last + 1])
        for share in (0.0, 0.5, 0.99):
            if delay[last] == 0.0:
                break
            earlier_a, earlier_d = arrive.copy(), depart.copy()
            back = delay[last] * (1.0 - share)  # launch at share * delay instead
            earlier_a[sl] -= back
            earlier_d[sl] -= back
            _, broken = spacing_conflicts(
                arr.x, arr.y, earlier_a, earlier_d, arr.start, spacing, ex
            )
            assert any(last in (c[0], c[2]) for c in broken), (share, delay)
    assert delayed > 10 and kept > 10  # both cases occur


def test_one_agent_and_no_spacing_need_no_delay() -> None:
    arrays, graph = _layouts("flight-field", 2, 5, 1)
    ex = graph.exempt_points()
    for arr in arrays:
        delay = np.ones(2)
        arrive = arr.arrive.copy()
        depart = arr.depart.copy()
        assert not delay_launches(arr.x, arr.y, arrive, depart, arr.start, 0.0, ex, delay)
        assert not delay.any()
        np.testing.assert_array_equal(arrive, arr.arrive)
