"""The street graph and E1 of similar length (thesis §2.2, Figs 2-1 to 2-4): the drivable
segments as one undirected graph, the anchors between which streets run, the crossings merged,
and each stretch between two crossings cut into edges of about ``edge_length``."""

from __future__ import annotations

import itertools
from collections.abc import Iterable

import networkx as nx

from feint.core.environment import arc_lengths, point_at
from feint.core.errors import FeintError
from feint.core.scenario import Street
from feint.readwrite.osm.extract import StreetTable


class Groups:
    """Union–find over anchors; a group's representative is its smallest OSM id."""

    def __init__(self) -> None:
        self.parent: dict[int, int] = {}

    def find(self, a: int) -> int:
        self.parent.setdefault(a, a)
        while self.parent[a] != a:
            self.parent[a] = self.parent[self.parent[a]]
            a = self.parent[a]
        return a

    def union(self, a: int, b: int) -> None:
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            lo, hi = sorted((ra, rb))
            self.parent[hi] = lo


def _chains(graph: nx.Graph, anchors: set[int]) -> list[list[int]]:
    """The stretches between anchors: node lists from anchor to anchor, each edge once."""
    seen: set[frozenset[int]] = set()
    out: list[list[int]] = []
    for a in sorted(anchors):
        for b in sorted(graph.neighbors(a)):
            if frozenset((a, b)) in seen:
                continue
            chain = [a, b]
            seen.add(frozenset((a, b)))
            while chain[-1] not in anchors:
                prev, cur = chain[-2], chain[-1]
                nxt = next(n for n in graph.neighbors(cur) if n != prev)
                seen.add(frozenset((cur, nxt)))
                chain.append(nxt)
            out.append(chain)
    return out


def street_graph(table: StreetTable, military: frozenset[str], file: str) -> nx.Graph:
    """The undirected street graph of the segments, its largest connected part: per edge
    whether it is ``military``, its ``name``, and ``only`` = (u, v) where it may be driven only
    from u to v (None both ways)."""
    graph = nx.Graph()
    for u, v, hw, nm, one in table.segments:
        if u == v:
            continue
        only = (u, v) if one else None
        mil = hw in military
        if graph.has_edge(u, v):
            # two ways over one node pair: as two links of two crossings in lay_e1, the
            # military one's class and name, and the directions of both (or the military one's)
            e = graph.edges[u, v]
            if e["military"] == mil:
                if e["only"] != only:
                    e["only"] = None  # one way each way, or one of them both ways
            elif mil:
                e.update(military=True, name=nm, only=only)
            continue
        graph.add_edge(u, v, military=mil, name=nm, only=only)
    if graph.number_of_edges() == 0:
        raise FeintError("path", f"no drivable streets in {file}")
    part = max(nx.connected_components(graph), key=lambda c: (len(c), -min(c)))
    return graph.subgraph(part).copy()


def anchors_of(graph: nx.Graph, named: Iterable[int]) -> set[int]:
    """The anchors: the ``named`` nodes (the mission's points), the street ends and junctions,
    and the nodes where a street's class or name changes."""
    anchors = set(named)
    for n in graph.nodes:
        incident = [(d["military"], d["name"]) for d in graph[n].values()]
        if len(incident) != 2 or incident[0] != incident[1]:
            anchors.add(n)
    return anchors


def merge_crossings(
    graph: nx.Graph, anchors: set[int], pos: dict[int, tuple[float, float]], tol: float
) -> tuple[list[list[int]], Groups, dict[int, tuple[float, float]]]:
    """The stretches between anchors, the anchors merged where a stretch shorter than ``tol``
    joins two, and each merged crossing's centroid (by its representative)."""
    chains = _chains(graph, anchors)
    groups = Groups()
    for a in anchors:
        groups.find(a)
    for ch in chains:
        if ch[0] != ch[-1] and arc_lengths([pos[n] for n in ch])[-1] < tol:
            groups.union(ch[0], ch[-1])
    members: dict[int, list[int]] = {}
    for a in anchors:
        members.setdefault(groups.find(a), []).append(a)
    centre = {
        r: (sum(pos[m][0] for m in ms) / len(ms), sum(pos[m][1] for m in ms) / len(ms))
        for r, ms in sorted(members.items())
    }
    return chains, groups, centre


def lay_e1(
    graph: nx.Graph,
    chains: list[list[int]],
    groups: Groups,
    centre: dict[int, tuple[float, float]],
    pos: dict[int, tuple[float, float]],
    node_id: dict[int, str],
    edge_length: float,
) -> tuple[dict[str, tuple[float, float]], list[Street], list[tuple[bool, bool]]]:
    """E1 of similar length (thesis §2.2): the nodes, the streets, and per street whether the
    convoy may drive it forward and back (module description)."""
    nodes: dict[str, tuple[float, float]] = {node_id[r]: c for r, c in centre.items()}
    streets: list[Street] = []
    drive: list[tuple[bool, bool]] = []
    edges: set[frozenset[str]] = set()
    direct: dict[frozenset[str], int] = {}  # crossings joined by one edge -> its street
    for ch in chains:
        ga, gb = groups.find(ch[0]), groups.find(ch[-1])
        pts = [centre[ga], *(pos[n] for n in ch[1:-1]), centre[gb]]
        arc = arc_lengths(pts)
        k = max(1, round(arc[-1] / edge_length))
        data = graph.edges[ch[0], ch[1]]
        ways = [graph.edges[a, b]["only"] for a, b in itertools.pairwise(ch)]
        fwd = all(o in (None, (a, b)) for o, a, b in zip(ways, ch, ch[1:]))
        back = all(o in (None, (b, a)) for o, a, b in zip(ways, ch, ch[1:]))
        pair = frozenset((node_id[ga], node_id[gb]))
        twin = ga != gb and pair in edges
        if ga == gb and arc[-1] < edge_length:
            continue  # a loop inside a crossing
        if twin and arc[-1] < edge_length and pair in direct:
            # a short second link of two crossings (the other carriageway, a slip road) is the
            # same edge: it keeps the military one's class and both links' directions
            i = direct[pair]
            old, (of, ob) = streets[i], drive[i]
            if old.nodes[0] != node_id[ga]:
                fwd, back = back, fwd
            mil_new = bool(data["military"])
            if old.military == mil_new:
                of, ob = of or fwd, ob or back
            elif mil_new:
                of, ob = fwd, back
            name = data["name"] if mil_new and not old.military else old.name or data["name"]
            streets[i] = Street(old.nodes, old.military or mil_new, name)
            drive[i] = (of, ob)
            continue
        if ga == gb:
            k = max(k, 3)  # a loop back to its own crossing needs two nodes of its own
        elif twin:
            k = max(k, 2)
        seq = [node_id[ga]]
        for q in range(1, k):
            nid = f"s{len(streets)}-{q}"
            nodes[nid] = point_at(pts, arc, arc[-1] * q / k)
            seq.append(nid)
        seq.append(node_id[gb])
        if len(seq) == 2:
            direct[pair] = len(streets)
        edges.update(frozenset(e) for e in itertools.pairwise(seq))
        streets.append(Street(tuple(seq), bool(data["military"]), data["name"]))
        drive.append((fwd, back))

    return nodes, streets, drive


__all__ = ["anchors_of", "lay_e1", "merge_crossings", "street_graph"]
