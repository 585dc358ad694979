"""The environment builder of thesis §2.2 (Figs 2-1 to 2-4)."""

from __future__ import annotations

import itertools
import math

import pytest

from feint.core.environment import StreetSpec, build_environment
from feint.core.errors import FeintError


def test_intersection_becomes_a_node() -> None:
    """Fig 2-3: a node at the crossing of a large and a small street, shared by both."""
    env = build_environment(
        [
            StreetSpec([(0, 0), (1000, 0)], military=True, key="m"),
            StreetSpec([(500, -300), (500, 300)], key="s"),
        ],
        edge_length=250,
    )
    big, small = env.streets
    crossing = set(big.nodes) & set(small.nodes)
    assert len(crossing) == 1
    assert env.nodes[crossing.pop()] == (500.0, 0.0)
    assert big.military and not small.military


def test_edges_are_near_uniform() -> None:
    """Fig 2-2: a 1000 m street with a 333 m target becomes 3 equal edges; a bent street keeps
    its corner geometry."""
    env = build_environment([StreetSpec([(0, 0), (600, 0), (600, 400)], key="a")], edge_length=333)
    st = env.streets[0]
    pts = [env.nodes[n] for n in st.nodes]
    lengths = [math.dist(p, q) for p, q in itertools.pairwise(pts)]
    assert len(lengths) == 3
    # arc-length spacing: each edge follows 333.3 m of street (the one across the corner is
    # a chord, shorter)
    assert lengths[0] == pytest.approx(1000 / 3, abs=1e-3)
    assert lengths[2] == pytest.approx(1000 / 3, abs=1e-3)


def test_close_nodes_are_merged() -> None:
    """Two streets ending 2 m apart share one node with a 5 m tolerance."""
    env = build_environment(
        [StreetSpec([(0, 0), (100, 0)], key="a"), StreetSpec([(102, 0), (200, 50)], key="b")],
        edge_length=100,
        merge_tolerance=5,
    )
    assert env.streets[0].nodes[-1] == env.streets[1].nodes[0]


def test_to_scenario_validates() -> None:
    env = build_environment([StreetSpec([(0, 0), (1000, 0)], military=True)], edge_length=500)
    ref = env.route_through([(0, 0), (1000, 0)])
    sc = env.to_scenario(
        name="line", reference=ref, agents={"count": 1, "speed": 10, "endurance": 500}
    )
    assert sc.reference_route == ("n0", "n1", "n2")
    with pytest.raises(FeintError, match="agents.speed"):
        env.to_scenario(
            name="line", reference=ref, agents={"count": 1, "speed": -1, "endurance": 5}
        )


def test_bad_street() -> None:
    with pytest.raises(FeintError, match=r"streets\[0\].points"):
        build_environment([StreetSpec([(0, 0)])], edge_length=10)
