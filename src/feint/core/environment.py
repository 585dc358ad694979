"""The environment builder of thesis §2.2 (Figs 2-1 to 2-4) and §3.4 (Figs 3-7 to 3-10).

From street polylines in metres it places nodes at street ends and intersections, splits every
street between them into edges of near-uniform length (E1), merges nodes closer than a
tolerance, and produces a validated :class:`~feint.core.scenario.Scenario`. The complete graph
E = E1 ∪ E2 needs no construction: every pair of nodes is joined by a straight line.

Examples
--------
>>> env = build_environment(
...     [StreetSpec([(0, 0), (1000, 0)], military=True, key="m"),
...      StreetSpec([(500, -300), (500, 300)], key="s")],
...     edge_length=250,
... )
>>> len(env.nodes), len(env.streets[0].nodes)
(7, 5)
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import networkx as nx

from feint.core.errors import FeintError
from feint.core.scenario import FORMAT, Scenario, Street, scenario_from_dict

Point = tuple[float, float]


@dataclass(frozen=True)
class StreetSpec:
    """A street as drawn: a polyline in metres, whether it is military-capable (Em), a name,
    and a short ``key`` that prefixes the ids of the nodes first placed on it."""

    points: Sequence[Point]
    military: bool = False
    name: str | None = None
    key: str = "n"


@dataclass
class Environment:
    """Nodes and street node sequences built from polylines, ready to become a scenario."""

    nodes: dict[str, Point]
    streets: list[Street]
    extra: dict[str, Point] = field(default_factory=dict)

    def street_graph(self, military_only: bool = False) -> nx.Graph:
        g = nx.Graph()
        for st in self.streets:
            if military_only and not st.military:
                continue
            for a, b in zip(st.nodes, st.nodes[1:]):
                (x0, y0), (x1, y1) = self.nodes[a], self.nodes[b]
                g.add_edge(a, b, length=math.hypot(x1 - x0, y1 - y0))
        return g

    def nearest(self, p: Point, among: Sequence[str] | None = None) -> str:
        """The node closest to a point (optionally among some nodes)."""
        ids = among if among is not None else list(self.nodes)
        return min(ids, key=lambda n: math.hypot(self.nodes[n][0] - p[0], self.nodes[n][1] - p[1]))

    def route_through(self, points: Sequence[Point], military_only: bool = True) -> list[str]:
        """A street route through the nodes nearest to ``points``, shortest between each two."""
        g = self.street_graph(military_only)
        stops = [self.nearest(p, list(g.nodes)) for p in points]
        route = [stops[0]]
        for a, b in itertools.pairwise(stops):
            route.extend(nx.shortest_path(g, a, b, weight="length")[1:])
        return route

    def add_node(self, nid: str, p: Point) -> str:
        """Add a node off the streets (e.g. an area of interest in a square)."""
        if nid in self.nodes:
            raise FeintError(f"nodes.{nid}", "already exists")
        self.nodes[nid] = (float(p[0]), float(p[1]))
        return nid

    def to_scenario(self, **mission: Any) -> Scenario:
        """Validate the environment with a mission (the fields of docs/formats.md §1 besides
        ``nodes`` and ``streets``) into a scenario."""
        data: dict[str, Any] = {"format": FORMAT}
        data.update({k: v for k, v in mission.items() if k not in ("nodes", "streets")})
        data["nodes"] = {k: [round(x, 3), round(y, 3)] for k, (x, y) in self.nodes.items()}
        data["streets"] = [
            {"nodes": list(s.nodes), "military": s.military} | ({"name": s.name} if s.name else {})
            for s in self.streets
        ]
        return scenario_from_dict(data)


def _seg_intersection(p: Point, q: Point, r: Point, s: Point) -> tuple[float, float] | None:
    """Parameters (λ, μ) in [0, 1]² where p + λ(q - p) = r + μ(s - r), or None (parallel too)."""
    dx1, dy1 = q[0] - p[0], q[1] - p[1]
    dx2, dy2 = s[0] - r[0], s[1] - r[1]
    cross = dx1 * dy2 - dy1 * dx2
    if abs(cross) < 1e-12 * (math.hypot(dx1, dy1) * math.hypot(dx2, dy2) + 1e-300):
        return None
    wx, wy = r[0] - p[0], r[1] - p[1]
    lam = (wx * dy2 - wy * dx2) / cross
    mu = (wx * dy1 - wy * dx1) / cross
    if -1e-9 <= lam <= 1 + 1e-9 and -1e-9 <= mu <= 1 + 1e-9:
        return min(max(lam, 0.0), 1.0), min(max(mu, 0.0), 1.0)
    return None


def arc_lengths(points: Sequence[Point]) -> list[float]:
    """The arc length at each point of a polyline, from 0 at its first."""
    acc = [0.0]
    for a, b in itertools.pairwise(points):
        acc.append(acc[-1] + math.hypot(b[0] - a[0], b[1] - a[1]))
    return acc


def point_at(points: Sequence[Point], arc: list[float], s: float) -> Point:
    """The point at arc length s along a polyline."""
    for k in range(len(points) - 1):
        if s <= arc[k + 1] or k == len(points) - 2:
            seg = arc[k + 1] - arc[k]
            t = 0.0 if seg == 0 else (s - arc[k]) / seg
            (x0, y0), (x1, y1) = points[k], points[k + 1]
            return (x0 + t * (x1 - x0), y0 + t * (y1 - y0))
    return points[-1]


def _polylines(streets: Sequence[StreetSpec]) -> tuple[list[list[Point]], list[list[float]]]:
    """Each street's points as floats and their arc lengths; a street needs two points and a
    positive length."""
    polys = [[(float(x), float(y)) for x, y in st.points] for st in streets]
    arcs = []
    for i, pts in enumerate(polys):
        if len(pts) < 2:
            raise FeintError(f"streets[{i}].points", "a street needs at least two points")
        arcs.append(arc_lengths(pts))
        if arcs[-1][-1] <= 0:
            raise FeintError(f"streets[{i}].points", "a street needs a positive length")
    return polys, arcs


def _anchors(polys: Sequence[Sequence[Point]], arcs: Sequence[list[float]]) -> list[list[float]]:
    """The arc lengths of each street's anchors: its ends and every crossing with another
    street (or with itself)."""
    anchors: list[list[float]] = [[0.0, arc[-1]] for arc in arcs]
    for i, pi in enumerate(polys):
        for j in range(i, len(polys)):
            pj = polys[j]
            for a in range(len(pi) - 1):
                for b in range(len(pj) - 1):
                    if i == j and abs(a - b) <= 1:
                        continue
                    hit = _seg_intersection(pi[a], pi[a + 1], pj[b], pj[b + 1])
                    if hit is None:
                        continue
                    lam, mu = hit
                    anchors[i].append(arcs[i][a] + lam * (arcs[i][a + 1] - arcs[i][a]))
                    anchors[j].append(arcs[j][b] + mu * (arcs[j][b + 1] - arcs[j][b]))
    return anchors


def _points_along(
    points: Sequence[Point], arc: list[float], anchors: list[float], edge_length: float, tol: float
) -> list[Point]:
    """The points of one street: its anchors (those within ``tol`` of the previous kept one
    dropped), and between each two the stretch of length L cut into max(1, round(L /
    edge_length)) equal edges."""
    marks = sorted(anchors)
    kept: list[float] = [marks[0]]
    for m in marks[1:]:
        if m - kept[-1] > tol:
            kept.append(m)
    # the street's own end stands for any crossing within the tolerance of it
    if len(kept) == 1:
        kept.append(arc[-1])
    kept[-1] = arc[-1]
    along: list[float] = [kept[0]]
    for lo, hi in itertools.pairwise(kept):
        k = max(1, round((hi - lo) / edge_length))
        along.extend(lo + (hi - lo) * q / k for q in range(1, k + 1))
    return [point_at(points, arc, s) for s in along]


def _merge_nodes(
    placed: Sequence[Sequence[Point]], streets: Sequence[StreetSpec], tol: float
) -> tuple[dict[str, Point], list[list[str]]]:
    """Nodes from the points of every street, points closer than ``tol`` merged into one (the
    first point met names the node, ``{key}{k}`` after its street's key), and each street's
    node sequence."""
    nodes: dict[str, Point] = {}
    counters: dict[str, int] = {}
    seqs: list[list[str]] = []
    for i, pts in enumerate(placed):
        seq: list[str] = []
        for p in pts:
            nid = next(
                (n for n, q in nodes.items() if math.hypot(q[0] - p[0], q[1] - p[1]) <= tol),
                None,
            )
            if nid is None:
                key = streets[i].key
                nid = f"{key}{counters.get(key, 0)}"
                counters[key] = counters.get(key, 0) + 1
                nodes[nid] = (round(p[0], 3), round(p[1], 3))
            if not seq or seq[-1] != nid:
                seq.append(nid)
        seqs.append(seq)
    return nodes, seqs


def build_environment(
    streets: Sequence[StreetSpec],
    *,
    edge_length: float,
    merge_tolerance: float | None = None,
    extra_nodes: Mapping[str, Point] | None = None,
) -> Environment:
    """Turn street polylines into E1 edges of near-uniform length (thesis §2.2).

    Parameters
    ----------
    streets : sequence of StreetSpec
        Polylines in metres (east, north).
    edge_length : float
        Target edge length; each stretch between two anchors (ends, intersections) of length
        L becomes max(1, round(L / edge_length)) equal edges.
    merge_tolerance : float, optional
        Nodes closer than this are merged (default: 5 % of ``edge_length``).
    extra_nodes : mapping, optional
        Nodes off the streets, kept as given.

    Returns
    -------
    Environment
        Nodes ``{key}{k}`` and street node sequences.

    Raises
    ------
    FeintError
        For a street with fewer than two points or a non-positive length.
    """
    if edge_length <= 0:
        raise FeintError("edge_length", f"must be > 0, got {edge_length!r}")
    tol = 0.05 * edge_length if merge_tolerance is None else merge_tolerance
    polys, arcs = _polylines(streets)
    anchors = _anchors(polys, arcs)
    placed = [
        _points_along(pts, arcs[i], anchors[i], edge_length, tol) for i, pts in enumerate(polys)
    ]
    nodes, seqs = _merge_nodes(placed, streets, tol)
    env = Environment(
        nodes=nodes,
        streets=[
            Street(tuple(seq), streets[i].military, streets[i].name)
            for i, seq in enumerate(seqs)
            if len(seq) >= 2
        ],
    )
    for nid, p in (extra_nodes or {}).items():
        env.add_node(nid, p)
    return env
