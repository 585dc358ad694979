"""The convoy's routes (thesis §2.2): the network it drives (the military streets, Em), the
reference p_r as its shortest route between the ends, and the deception routes as the shortest
alternatives that share no edge with the reference and keep apart from it (Yen's k shortest
simple paths, networkx; shapely for the corridors)."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import networkx as nx

from feint.core.errors import FeintError
from feint.core.scenario import Street
from feint.readwrite.osm.options import ImportOptions


def convoy_core(graph: nx.Graph, oneway: bool, file: str) -> set[int]:
    """The convoy's network: the largest part of Em in which every node can be driven to from
    every other (one-way streets one way only with ``oneway``)."""
    drivable = nx.DiGraph()
    for u, v, d in graph.edges(data=True):
        if d["military"]:
            for a, b in ((u, v), (v, u)):
                if not oneway or d["only"] in (None, (a, b)):
                    drivable.add_edge(a, b)
    if drivable.number_of_nodes() == 0:
        raise FeintError("military", f"no street of these classes in the kept network of {file}")
    parts: list[set[int]] = list(nx.strongly_connected_components(drivable))
    return max(parts, key=lambda c: (len(c), -min(c)))


def convoy_graph(
    nodes: dict[str, tuple[float, float]],
    streets: list[Street],
    drive: list[tuple[bool, bool]],
    oneway: bool,
) -> nx.DiGraph:
    """The convoy's network on the scenario's nodes: military streets in the directions they
    may be driven (both, unless ``oneway``), weighted by length."""
    m = nx.DiGraph()
    for st, (fwd, back) in zip(streets, drive, strict=True):
        if not st.military:
            continue
        for a, b in itertools.pairwise(st.nodes):
            length = math.dist(nodes[a], nodes[b])
            if fwd or not oneway:
                m.add_edge(a, b, length=length)
            if back or not oneway:
                m.add_edge(b, a, length=length)
    return m


#: Candidate routes examined for the deception routes before giving up.
MAX_CANDIDATES = 5000


def deception_routes(
    graph: nx.DiGraph,
    nodes: dict[str, tuple[float, float]],
    reference: list[str],
    k: int,
    longest: float,
    overlap: float,
    corridor: float,
) -> tuple[list[list[str]], bool]:
    """Up to ``k`` routes between the reference's ends, from the shortest up (Yen's k shortest
    simple paths, networkx), each at most ``longest`` long and running at most ``overlap`` of
    its length within ``corridor`` of the reference or a route kept before it (shapely); and
    whether the search stopped at :data:`MAX_CANDIDATES`."""
    from shapely import LineString

    source, target = reference[0], reference[-1]
    if k == 0 or source not in graph or target not in graph:
        return [], False

    def line(route: list[str]) -> LineString:
        return LineString([nodes[n] for n in route])

    near = [line(reference).buffer(corridor)]
    kept: list[list[str]] = []
    try:
        paths = nx.shortest_simple_paths(graph, source, target, "length")
        for count, route in enumerate(paths):
            path = line(route)
            if path.length > longest:
                break
            if count >= MAX_CANDIDATES:
                return kept, True
            if all(path.intersection(zone).length <= overlap * path.length for zone in near):
                kept.append(route)
                near.append(path.buffer(corridor))
                if len(kept) == k:
                    break
    except nx.NetworkXNoPath:
        pass
    return kept, False


@dataclass(frozen=True)
class ConvoyRoutes:
    """The reference (node ids), its length (m), and the deception routes."""

    reference: list[str]
    length: float
    deception: list[list[str]]


def convoy_routes(
    nodes: dict[str, tuple[float, float]],
    streets: list[Street],
    drive: list[tuple[bool, bool]],
    ends: tuple[str, str],
    options: ImportOptions,
) -> ConvoyRoutes:
    """The reference between the scenario's nodes ``ends`` and ``options.deception`` deception
    routes, over the military streets in the directions the convoy may drive them.

    Raises
    ------
    FeintError
        Naming ``reference`` when no route joins the ends, ``deception`` when fewer
        alternatives than asked pass the rules.
    """
    start, end = options.ends
    convoy = convoy_graph(nodes, streets, drive, options.oneway)
    try:
        ref = nx.shortest_path(convoy, ends[0], ends[1], weight="length")
    except (nx.NetworkXNoPath, nx.NodeNotFound):
        raise FeintError(
            "reference",
            f"no route over military streets between {start.text} and {end.text}",
        ) from None
    ref_len = nx.path_weight(convoy, ref, weight="length")
    rest = convoy.copy()
    rest.remove_edges_from([*itertools.pairwise(ref), *zip(ref[1:], ref)])
    corridor, overlap, detour = options.effective_corridor, options.overlap, options.detour
    decoys, capped = deception_routes(
        rest, nodes, ref, options.deception, detour * ref_len, overlap, corridor
    )
    if len(decoys) < options.deception:
        raise FeintError(
            "deception",
            f"only {len(decoys)} route(s) over military streets between the ends share no edge "
            f"with the reference, run at most overlap {overlap:g} of their length within "
            f"corridor {corridor:g} m of the reference or an earlier one, and keep within "
            f"detour {detour:g} (× {ref_len:.0f} m)"
            + (f", among the first {MAX_CANDIDATES} candidates" if capped else ""),
        )
    return ConvoyRoutes(ref, ref_len, decoys)


__all__ = [
    "MAX_CANDIDATES",
    "ConvoyRoutes",
    "convoy_core",
    "convoy_graph",
    "convoy_routes",
    "deception_routes",
]
