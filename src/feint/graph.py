"""The environment graph G = (V, E), E = E1 ∪ E2, of thesis §2.2 — the one graph builder.

Every method works on an :class:`EnvironmentGraph` built by :func:`build_graph`: node indices,
coordinates, the dense distance matrix of the complete graph E (every edge straight, CONTRACT
§1), E1 and Em as a networkx graph, p_r and E_d, V_A, the arc set allowed by
``adjacency_radius`` for the exact models, Problem 2 costs and the stages of the recursive
method.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import cached_property

import networkx as nx
import numpy as np

from feint.errors import FeintError
from feint.scenario import Agent, Scenario


@dataclass(frozen=True, eq=False)
class EnvironmentGraph:
    """Array and networkx views of a scenario's graph; build it with :func:`build_graph`."""

    scenario: Scenario
    ids: tuple[str, ...]
    index: dict[str, int]
    xy: np.ndarray  # (n, 2) east, north in metres
    distance: np.ndarray  # (n, n) straight-line metres: the complete graph E

    @property
    def n(self) -> int:
        return len(self.ids)

    @property
    def source(self) -> int:
        return self.index[self.scenario.source]

    @property
    def target(self) -> int:
        return self.index[self.scenario.target]

    @cached_property
    def streets(self) -> nx.Graph:
        """E1 with attributes ``length`` (m), ``military`` (Em), ``reference`` (p_r) and
        ``deception`` (index of the deception route, or -1)."""
        sc = self.scenario
        g = nx.Graph()
        g.add_nodes_from(self.ids)
        for st in sc.streets:
            for a, b in zip(st.nodes, st.nodes[1:]):
                if g.has_edge(a, b):  # two streets along one edge: military if either is
                    g.edges[a, b]["military"] |= st.military
                else:
                    g.add_edge(
                        a,
                        b,
                        length=self.dist(a, b),
                        military=st.military,
                        reference=False,
                        deception=-1,
                    )
        for a, b in sc.reference_edges:
            g.edges[a, b]["reference"] = True
        for k, route in enumerate(sc.deception_routes):
            for a, b in itertools.pairwise(route):
                g.edges[a, b]["deception"] = k
        for area in sc.areas_of_interest:
            g.nodes[area.node]["loiter"] = area.loiter
        return g

    def dist(self, u: str, v: str) -> float:
        return float(self.distance[self.index[u], self.index[v]])

    def travel_time(self, agent: Agent) -> np.ndarray:
        """Edge times t_ij = length / speed of the complete graph, seconds."""
        return self.distance / agent.speed

    @cached_property
    def reference_edge_set(self) -> frozenset[frozenset[int]]:
        return frozenset(
            frozenset((self.index[a], self.index[b])) for a, b in self.scenario.reference_edges
        )

    @cached_property
    def deception_edge_set(self) -> frozenset[frozenset[int]]:
        return frozenset(
            frozenset((self.index[a], self.index[b]))
            for r in self.scenario.deception_routes
            for a, b in itertools.pairwise(r)
        )

    @cached_property
    def street_edge_set(self) -> frozenset[frozenset[int]]:
        return frozenset(
            frozenset((self.index[a], self.index[b]))
            for e in self.scenario.street_edges
            for a, b in [tuple(e)]
        )

    @cached_property
    def areas(self) -> tuple[tuple[int, float], ...]:
        """V_A as (node index, loiter seconds)."""
        return tuple((self.index[a.node], a.loiter) for a in self.scenario.areas_of_interest)

    @cached_property
    def airborne_loiter(self) -> dict[int, float]:
        """The loiter of each area of interest that counts as airborne time. An area at the
        source is loitered on the first waypoint (before the take-off) and one at the target on
        the last (after the landing): CONTRACT §2 counts airborne time from the first
        ``depart`` to the last ``arrive``, so their loiter is 0 here."""
        ends = (self.source, self.target)
        return {v: (0.0 if v in ends else t) for v, t in self.areas}

    def arcs(self) -> list[tuple[int, int]]:
        """Directed arcs (i, j), i ≠ j, of the exact models: pairs within ``adjacency_radius``
        (all pairs when it is null) and every street edge, both directions."""
        r = self.scenario.adjacency_radius
        n = self.n
        streets = self.street_edge_set
        out: list[tuple[int, int]] = []
        for i in range(n):
            for j in range(n):
                if i == j:
                    continue
                if r is None or self.distance[i, j] <= r or frozenset((i, j)) in streets:
                    out.append((i, j))
        return out

    def cost_matrix(self, agent: Agent) -> np.ndarray:
        """Problem 2 edge costs c_ij of the complete graph for one agent (thesis §2.2): a_r·t on
        p_r, a_d·t on E_d, t elsewhere; an explicit ``edge_costs`` entry of the scenario
        overrides the rule."""
        c = self.travel_time(agent).copy()
        sc = self.scenario
        for e in self.reference_edge_set:
            i, j = tuple(e)
            c[i, j] = c[j, i] = sc.cost_reference * c[i, j]
        for e in self.deception_edge_set:
            i, j = tuple(e)
            c[i, j] = c[j, i] = sc.cost_deception * c[i, j]
        for key, value in sc.edge_costs.items():
            u, v = tuple(key)
            i, j = self.index[u], self.index[v]
            c[i, j] = c[j, i] = value
        return c

    def stages(self) -> tuple[tuple[str, ...], ...]:
        """Stages of the recursive method (thesis §2.3): the scenario's own ``stages`` when
        given; otherwise one stage per reference node, each node in the stage of its nearest
        reference node (straight-line distance; ties to the earlier reference node).
        """
        sc = self.scenario
        if sc.stages is not None:
            return sc.stages
        if not sc.reference_route:
            raise FeintError("stages", "required when there is no reference to derive them from")
        ref = [self.index[r] for r in sc.reference_route]
        d = self.distance[:, ref]  # (n, len(ref))
        nearest = np.argmin(d, axis=1)
        groups: list[list[str]] = [[] for _ in ref]
        for i, k in enumerate(nearest):
            groups[int(k)].append(self.ids[i])
        return tuple(tuple(g) for g in groups)

    def route_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[str]]:
        """Routes of CONTRACT §3 as arrays for :func:`feint._kernels.kernels.route_correlations`.

        Returns ``(route_pos, route_s, route_len, names)``.
        """
        routes = self.scenario.routes()
        n_r = len(routes)
        longest = max((len(r) for _, r in routes), default=1)
        pos = np.full((max(n_r, 0), self.n), -1, dtype=np.int64)
        s = np.zeros((max(n_r, 0), longest))
        length = np.zeros(max(n_r, 0))
        for k, (_, route) in enumerate(routes):
            acc = 0.0
            for p, nid in enumerate(route):
                if p:
                    acc += self.dist(route[p - 1], nid)
                pos[k, self.index[nid]] = p
                s[k, p] = acc
            length[k] = acc
        return pos, s, length, [name for name, _ in routes]

    def exempt_points(self) -> np.ndarray:
        """Source and target coordinates: the launch and recovery site of CONTRACT §2."""
        return np.array([self.xy[self.source], self.xy[self.target]], dtype=np.float64)


def build_graph(scenario: Scenario) -> EnvironmentGraph:
    """Build the environment graph of a scenario.

    Examples
    --------
    >>> from feint.scenario import load_scenario
    >>> g = build_graph(load_scenario("toy-game"))
    >>> round(g.dist("s", "y"), 6)
    1.0
    """
    ids = scenario.node_ids
    index = {nid: i for i, nid in enumerate(ids)}
    xy = np.array([scenario.nodes[i] for i in ids], dtype=np.float64).reshape(len(ids), 2)
    diff = xy[:, None, :] - xy[None, :, :]
    distance = np.sqrt((diff**2).sum(axis=2))
    return EnvironmentGraph(scenario, ids, index, xy, distance)
