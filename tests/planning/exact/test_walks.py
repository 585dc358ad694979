"""From arcs to walks: detached cycles spliced into the routes (`feint.planning.exact.walks`)."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import pytest

from feint.core.graph import build_graph
from feint.core.scenario import Scenario
from feint.planning.exact.walks import splice


def test_splicing_a_subtour_keeps_the_reference_edges() -> None:
    """A detached cycle is spliced in where it is cheapest, but never in place of a reference
    hop: on a line 0 - 1 - 2 with the cycle (5, 6) next to the middle of 0 - 1, replacing that
    hop would be cheapest and would drop the edge (charles-river N = 3, a 60-s run: the plan
    lost r1-r2 and the checker refused it); with {0, 1} kept, the detour leaves from a node and
    comes back."""
    pts = {0: (0.0, 0.0), 1: (10.0, 0.0), 2: (20.0, 0.0), 5: (5.0, 1.0), 6: (5.0, 2.0)}
    dist = {(a, b): math.dist(pts[a], pts[b]) for a in pts for b in pts}
    free = splice([0, 1, 2], (5, 6), dist)
    assert free == [0, 5, 6, 5, 1, 2]  # the hop 0 → 1 replaced: 0 no longer next to 1
    kept = splice([0, 1, 2], (5, 6), dist, frozenset({frozenset((0, 1))}))
    assert any({a, b} == {0, 1} for a, b in itertools.pairwise(kept))
    # next cheapest: in place of the free hop 1 → 2 (+10.1), before out-and-back from 0 (+10.2)
    assert kept == [0, 1, 5, 6, 5, 2]


@pytest.mark.parametrize(
    "objective, endurance, loiters, flies_n",
    [
        ("time", 200.0, frozenset(), False),  # optional loop: only adds airborne time
        ("cost", 200.0, frozenset(), True),  # C-N-C at a_d < 0 lowers the cost: spliced
        ("cost", 60.0, frozenset(), False),  # ... unless it breaks the endurance
        ("time", 200.0, frozenset({"N"}), True),  # holds the agent's area of interest
    ],
)
def test_patching_splices_required_cycles_and_weighs_optional_ones(
    cross: Scenario, objective: str, endurance: float, loiters: frozenset[str], flies_n: bool
) -> None:
    """A time-limited incumbent's walk H-W-C-H with detached cycles C-E-C (reference edge C-E:
    required) and C-N-C (deception edge at a_d = -0.5, area N): the required cycle is always
    spliced, the other by the objective, the endurance and whether the agent loiters at N."""
    from feint.planning.exact.walks import patch_walk

    sc = replace(cross, cost_deception=-0.5)
    g = build_graph(sc)
    ix = g.index
    agent = replace(sc.agents[0], endurance=endurance)
    reference = frozenset(frozenset((ix[u], ix[v])) for u, v in sc.reference_edges)
    walk = patch_walk(
        [ix["H"], ix["W"], ix["C"], ix["H"]],
        ((ix["C"], ix["E"]), (ix["C"], ix["N"])),
        frozenset(ix[v] for v in loiters),
        g,
        agent,
        reference,
        objective,  # type: ignore[arg-type]
    )
    hops = {frozenset(h) for h in itertools.pairwise(walk)}
    assert walk[0] == walk[-1] == ix["H"]
    assert {frozenset((ix["W"], ix["C"])), frozenset((ix["C"], ix["E"]))} <= hops
    assert (ix["N"] in walk) is flies_n
