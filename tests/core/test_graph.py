"""The one graph builder: distances, arcs within the adjacency radius, costs, stages."""

from __future__ import annotations

import numpy as np
import pytest

from feint.core.graph import build_graph
from feint.core.scenario import Scenario, load_scenario


def test_distance_matrix_is_the_complete_graph(cross: Scenario) -> None:
    g = build_graph(cross)
    dense = g.distance.among(range(g.n))
    assert dense.shape == (6, 6)
    assert np.allclose(dense, dense.T)
    assert g.dist("W", "E") == pytest.approx(200)
    h, c = g.index["H"], g.index["C"]
    assert g.distance[h, c] / cross.agents[0].speed == pytest.approx(np.hypot(100, 100) / 10)


def test_distances_are_the_dense_matrix_bit_for_bit() -> None:
    """Distances computed on demand, pair by pair or by arrays, are exactly the floats of the
    dense n × n matrix a graph used to hold (so plans and draws do not change)."""
    rnd = np.random.default_rng(3)
    xy = rnd.uniform(-5000, 5000, size=(40, 2))
    dense = np.sqrt(((xy[:, None, :] - xy[None, :, :]) ** 2).sum(axis=2))
    from feint.core.graph import Distances

    d = Distances(xy)
    i, j = rnd.integers(0, 40, size=(2, 200))
    assert np.array_equal(d[i, j], dense[i, j])
    assert all(float(d[int(a), int(b)]) == dense[a, b] for a, b in zip(i[:20], j[:20]))
    assert np.array_equal(d.among(range(40)), dense)


def test_arcs_within_radius_match_all_pairs(cross: Scenario) -> None:
    """The k-d tree's pairs within adjacency_radius are exactly those of a scan of all pairs,
    including pairs at the radius itself."""
    from dataclasses import replace

    g0 = build_graph(cross)
    for r in (50.0, 100.0, float(np.hypot(100, 100)), 150.0, 250.0):
        g = build_graph(replace(cross, adjacency_radius=r))
        scan = {
            (i, j)
            for i in range(g.n)
            for j in range(g.n)
            if i != j and (g0.distance[i, j] <= r or frozenset((i, j)) in g.street_edge_set)
        }
        assert set(g.arcs()) == scan and g.arcs() == sorted(scan), r


def test_arcs_respect_radius_but_keep_streets(cross: Scenario) -> None:
    """Pairs within adjacency_radius, plus every street edge in both directions."""
    from dataclasses import replace

    g = build_graph(replace(cross, adjacency_radius=50.0))
    arcs = {(g.ids[i], g.ids[j]) for i, j in g.arcs()}
    streets = {("W", "C"), ("C", "E"), ("S", "C"), ("C", "N"), ("H", "W"), ("H", "S")}
    assert arcs == streets | {(b, a) for a, b in streets}
    assert len(build_graph(cross).arcs()) == 6 * 5  # null radius: complete graph


def test_problem_2_costs(cross: Scenario) -> None:
    """c = a_r t on p_r, a_d t on E_d, t elsewhere (thesis §2.2)."""
    from dataclasses import replace

    sc = replace(cross, cost_reference=2.0, cost_deception=-0.5)
    g = build_graph(sc)
    c = g.cost_among(sc.agents[0], range(g.n))
    i = g.index
    assert g.cost(i["W"], i["C"], sc.agents[0]) == c[i["W"], i["C"]]
    assert c[i["W"], i["C"]] == pytest.approx(20)
    assert c[i["S"], i["C"]] == pytest.approx(-5)
    assert c[i["H"], i["W"]] == pytest.approx(10)
    assert c[i["W"], i["E"]] == pytest.approx(20)  # an E2 line, not a reference edge


def test_stage_derivation_nearest_reference_node() -> None:
    """Stages are derived by nearest reference node along p_r; every node lands in one."""
    sc = load_scenario("charles-river")
    g = build_graph(sc)
    stages = g.stages()
    assert [s[0] for s in stages][:1] == [sc.reference_route[0]]
    for k, stage in enumerate(stages):
        assert sc.reference_route[k] in stage
    flat = [n for s in stages for n in s]
    assert sorted(flat) == sorted(sc.nodes)


def test_route_arrays(cross: Scenario) -> None:
    g = build_graph(cross)
    pos, s, length, names = g.route_arrays()
    assert names == ["reference", "deception-1"]
    assert list(length) == [200, 200]
    assert pos[0, g.index["E"]] == 2 and pos[1, g.index["E"]] == -1
    assert s[0, 2] == 200
