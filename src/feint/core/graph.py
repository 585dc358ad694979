"""The environment graph G = (V, E), E = E1 ∪ E2, of thesis §2.2 — the one graph builder.

Every method works on an :class:`EnvironmentGraph` built once per solve by :func:`build_graph`
and passed down: node indices and coordinates, E1 and Em as a networkx graph, p_r and E_d,
V_A, the arc set allowed by ``adjacency_radius`` for the exact models, Problem 2 costs and the
stages of the recursive method.

E is the complete graph (every pair of nodes joined by a straight line), but nothing here holds
an n × n matrix: distances are Euclidean and computed from the coordinates when asked
(:class:`Distances`), so the graph grows with the streets, not with the square of the nodes.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from feint.core.errors import FeintError
from feint.core.scenario import Agent, Scenario
from feint.core.tolerances import MAX_SITES


class Distances:
    """Straight-line distances of the complete graph E, computed from the coordinates.

    ``distances[i, j]`` takes node indices or integer arrays (broadcast against each other) and
    gives metres, the same floats a dense matrix ``sqrt(((xy[:, None] - xy[None]) ** 2).sum(2))``
    would hold.
    """

    def __init__(self, xy: np.ndarray) -> None:
        self._xy = xy
        # plain floats for the pair-by-pair path (walks, schedules): the same IEEE operations
        # as the array path, without numpy's per-call overhead
        self._x = xy[:, 0].tolist()
        self._y = xy[:, 1].tolist()

    def __getitem__(self, key: tuple[Any, Any]) -> Any:
        i, j = key
        if isinstance(i, (int, np.integer)) and isinstance(j, (int, np.integer)):
            dx = self._x[i] - self._x[j]
            dy = self._y[i] - self._y[j]
            return math.sqrt(dx * dx + dy * dy)
        d = self._xy[i] - self._xy[j]
        return np.sqrt((d**2).sum(axis=-1))

    def among(self, nodes: Iterable[int]) -> np.ndarray:
        """The dense matrix of distances among ``nodes`` (in that order)."""
        xy = self._xy[np.asarray(list(nodes), dtype=np.int64)]
        out: np.ndarray = np.sqrt(((xy[:, None, :] - xy[None, :, :]) ** 2).sum(axis=2))
        return out


@dataclass(frozen=True, eq=False)
class EnvironmentGraph:
    """Array and networkx views of a scenario's graph; build it with :func:`build_graph`."""

    scenario: Scenario
    ids: tuple[str, ...]
    index: dict[str, int]
    xy: np.ndarray  # (n, 2) east, north in metres

    @cached_property
    def distance(self) -> Distances:
        """Straight-line metres of the complete graph E: ``distance[i, j]``."""
        return Distances(self.xy)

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
    def streets(self) -> Any:
        """E1 with attributes ``length`` (m), ``military`` (Em), ``reference`` (p_r) and
        ``deception`` (index of the deception route, or -1): a ``networkx.Graph``."""
        import networkx as nx  # only the plots and the environment tools need it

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
        the last (after the landing): docs/formats.md §2 counts airborne time from the first
        ``depart`` to the last ``arrive``, so their loiter is 0 here."""
        ends = (self.source, self.target)
        return {v: (0.0 if v in ends else t) for v, t in self.areas}

    def arcs(self) -> list[tuple[int, int]]:
        """Directed arcs (i, j), i ≠ j, of the exact models, in (i, j) order: pairs within
        ``adjacency_radius`` (all pairs when it is null) and every street edge, both
        directions. Pairs within the radius come from a k-d tree, then the exact distance."""
        r = self.scenario.adjacency_radius
        n = self.n
        if r is None:
            return [(i, j) for i in range(n) for j in range(n) if i != j]
        from scipy.spatial import cKDTree  # the exact models' arcs only

        pairs = {tuple(e) for e in self._street_pairs}
        near = cKDTree(self.xy).query_pairs(r * (1.0 + 1e-9) + 1e-9, output_type="ndarray")
        if len(near):
            keep = self.distance[near[:, 0], near[:, 1]] <= r
            pairs.update((int(a), int(b)) for a, b in near[keep])
        return sorted({(a, b) for a, b in pairs} | {(b, a) for a, b in pairs})

    @cached_property
    def _street_pairs(self) -> list[tuple[int, int]]:
        return [tuple(sorted(e)) for e in self.street_edge_set]  # type: ignore[misc]

    @cached_property
    def _cost_rule(self) -> dict[frozenset[int], tuple[str, float]]:
        """Edges whose Problem 2 cost is not their time: ("value", c) for an explicit
        ``edge_costs`` entry, ("factor", a) for a_r on p_r and a_d on E_d."""
        sc = self.scenario
        rule: dict[frozenset[int], tuple[str, float]] = {}
        for e in self.reference_edge_set:
            rule[e] = ("factor", sc.cost_reference)
        for e in self.deception_edge_set:
            rule[e] = ("factor", sc.cost_deception)
        for key, value in sc.edge_costs.items():
            u, v = tuple(key)
            rule[frozenset((self.index[u], self.index[v]))] = ("value", value)
        return rule

    def cost(self, i: int, j: int, agent: Agent) -> float:
        """Problem 2 cost c_ij of one edge for one agent (thesis §2.2): a_r·t on p_r, a_d·t on
        E_d, t elsewhere; an explicit ``edge_costs`` entry of the scenario overrides the rule."""
        t = float(self.distance[i, j]) / agent.speed
        rule = self._cost_rule.get(frozenset((i, j)))
        if rule is None:
            return t
        kind, value = rule
        return value if kind == "value" else value * t

    def cost_among(self, agent: Agent, nodes: Iterable[int]) -> np.ndarray:
        """The dense matrix of Problem 2 costs among ``nodes`` (in that order), for methods
        that work on small node sets (the staged recursion)."""
        order = list(nodes)
        c: np.ndarray = self.distance.among(order) / agent.speed
        at = {v: p for p, v in enumerate(order)}
        for e, (kind, value) in self._cost_rule.items():
            i, j = tuple(e)
            if i in at and j in at:
                a, b = at[i], at[j]
                c[a, b] = c[b, a] = value if kind == "value" else value * c[a, b]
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
        d = self.distance[np.arange(self.n)[:, None], np.array(ref)[None, :]]  # (n, len(ref))
        nearest = np.argmin(d, axis=1)
        groups: list[list[str]] = [[] for _ in ref]
        for i, k in enumerate(nearest):
            groups[int(k)].append(self.ids[i])
        return tuple(tuple(g) for g in groups)

    @cached_property
    def _route_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[str]]:
        """Routes of docs/formats.md §3 as arrays for the eq. 3.1 kernel
        (:func:`feint._kernels.correlation.route_correlations`).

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

    def route_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[str]]:
        """Routes of docs/formats.md §3 as arrays for the eq. 3.1 kernel, built once per
        graph: ``(route_pos, route_s, route_len, names)`` (read-only: shared by every call)."""
        return self._route_arrays

    def exempt_points(self) -> np.ndarray:
        """The coordinates of every launch and recovery node (``Scenario.sites``: the source
        and the target, and each agent type's own), one row each: the points docs/formats.md
        §2 exempts from the spacing rule. At most
        :data:`~feint.core.tolerances.MAX_SITES` rows, as the spacing kernels take them."""
        sites = self.scenario.sites
        if len(sites) > MAX_SITES:
            raise FeintError(
                "agents", f"at most {MAX_SITES} launch and recovery nodes, got {len(sites)}"
            )
        return np.array([self.xy[self.index[s]] for s in sites], dtype=np.float64).reshape(-1, 2)


def build_graph(scenario: Scenario) -> EnvironmentGraph:
    """Build the environment graph of a scenario.

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> graph = build_graph(load_scenario("toy-game"))
    >>> round(graph.dist("s", "y"), 6)
    1.0
    """
    ids = scenario.node_ids
    index = {nid: i for i, nid in enumerate(ids)}
    xy = np.array([scenario.nodes[i] for i in ids], dtype=np.float64).reshape(len(ids), 2)
    return EnvironmentGraph(scenario, ids, index, xy)
