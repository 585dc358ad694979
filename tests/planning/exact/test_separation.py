"""Subtour separation (`feint.planning.exact.separation`): the min cuts behind the cutsets."""

from __future__ import annotations

import networkx as nx
import pytest


def test_min_cuts_match_networkx() -> None:
    """The separation's SciPy min cuts (`MinCuts`) against `networkx.minimum_cut` on random
    digraphs with capacities in thousandths: the same cut value and the same (smallest) sink
    side, for every sink."""
    import random

    from feint.planning.exact.separation import MinCuts

    rnd = random.Random(4)
    for _ in range(40):
        n = rnd.randint(3, 9)
        x = {
            (i, j): rnd.randint(1, 1000) / 1000
            for i in range(n)
            for j in range(n)
            if i != j and rnd.random() < 0.35
        }
        cuts = MinCuts(n, x)
        g = nx.DiGraph()
        g.add_nodes_from(range(n))
        g.add_edges_from((i, j, {"capacity": c}) for (i, j), c in x.items())
        for t in range(1, n):
            value, sink = cuts.cut(0, t)
            ref_value, (_, ref_sink) = nx.minimum_cut(g, 0, t)
            assert value == pytest.approx(ref_value, abs=1e-5)
            assert sink == frozenset(ref_sink), (x, t)
