"""Real streets in: an OpenStreetMap extract becomes a scenario (thesis §2.2; docs/formats.md §9).

**Reading.** An ``.osm.pbf`` file is read by pyrosm, an ``.osm`` XML file by osmnx; both work
offline. The ways of a drivable highway class (:data:`DRIVABLE`) become an undirected street
graph on their OSM nodes, laid on the local frame of the data's centre (:mod:`feint.core.geo`). Only
the largest connected network is kept: the convoy's routes and the recursive stages need one.

**E1 of similar length** (§2.2, Figs 2-1 to 2-4). *Anchors* are the street ends and junctions,
the nodes where a street's class or name changes, and the points the mission names. Anchors
joined by a stretch shorter than ``merge`` become one node at their centroid (the two
carriageways of a boulevard, the corners of one crossing). Each stretch of arc length L between
anchors becomes max(1, round(L / ``edge_length``)) equal edges along its polyline.

**Em.** Streets of the classes in ``military`` (default :data:`MILITARY`: motorways, trunk,
primary and secondary roads and their links, the roads built for heavy traffic) are military.

**The mission.** The reference p_r is the convoy's shortest route over Em between two points.
The deception routes are the shortest routes over Em between the same ends that share no edge
with the reference (Yen's k shortest paths), each at most ``detour`` times the reference's length
and running at most ``overlap`` of its length within ``corridor`` metres of the reference or of
an earlier deception route. An area of interest is the street node
nearest its point, renamed to the area's name.
"""

from __future__ import annotations

import itertools
import math
import re
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import networkx as nx
import numpy as np

from feint.core.environment import Environment, arc_lengths, point_at
from feint.core.errors import FeintError
from feint.core.geo import LocalFrame
from feint.core.scenario import NAME_RE, Scenario, Street

#: Highway classes a convoy's vehicles may drive (OSM ``highway=*``).
DRIVABLE = frozenset(
    {
        "motorway",
        "trunk",
        "primary",
        "secondary",
        "tertiary",
        "unclassified",
        "residential",
        "living_street",
        "road",
        "motorway_link",
        "trunk_link",
        "primary_link",
        "secondary_link",
        "tertiary_link",
    }
)

#: The default military classes (Em): the roads built for heavy traffic.
MILITARY = frozenset(
    {
        "motorway",
        "trunk",
        "primary",
        "secondary",
        "motorway_link",
        "trunk_link",
        "primary_link",
        "secondary_link",
    }
)

#: The credit OpenStreetMap's licence (ODbL 1.0) asks of every product made from its data.
ATTRIBUTION = (
    "Map data © OpenStreetMap contributors, under the Open Database License (ODbL) 1.0: "
    "https://www.openstreetmap.org/copyright"
)

_SAFE = re.compile(r"[^a-z0-9-]+")
#: The ids the import gives nodes: n<OSM id> for crossings, s<k>-<j> along stretch k.
_GENERATED = re.compile(r"^(n-?\d+|s\d+-\d+)$")


# ---------------------------------------------------------------------------------------------
# Points and areas a user names


@dataclass(frozen=True)
class Point:
    """A point of the mission: an OSM node id, or WGS84 ``lat, lon``."""

    text: str
    osm_id: int | None = None
    lat: float | None = None
    lon: float | None = None


def parse_point(text: str, where: str) -> Point:
    """``LAT,LON`` (degrees) or an OSM node id.

    Examples
    --------
    >>> parse_point("60.1652,24.9425", "--reference").lat
    60.1652
    >>> parse_point("292727220", "--reference").osm_id
    292727220
    """
    s = text.strip()
    if re.fullmatch(r"-?\d+", s):
        return Point(s, osm_id=int(s))
    parts = s.split(",")
    try:
        lat, lon = (float(p) for p in parts)
    except ValueError:
        raise FeintError(where, f"expected LAT,LON or an OSM node id, got {text!r}") from None
    if not (-90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0):
        raise FeintError(where, f"lat, lon out of range: {text!r}")
    return Point(s, lat=lat, lon=lon)


@dataclass(frozen=True)
class AreaSpec:
    """An area of interest to import: a node name, its point and the loiter time (s)."""

    name: str
    point: Point
    loiter: float


def parse_area(text: str, where: str = "--area") -> AreaSpec:
    """``NAME:LAT,LON:LOITER`` or ``NAME:OSMID:LOITER``.

    Examples
    --------
    >>> a = parse_area("market:60.1675,24.9525:60")
    >>> a.name, a.point.lon, a.loiter
    ('market', 24.9525, 60.0)
    """
    parts = text.split(":")
    if len(parts) != 3:
        raise FeintError(where, f"expected NAME:LAT,LON:LOITER, got {text!r}")
    name, point, loiter = (p.strip() for p in parts)
    if not re.fullmatch(r"[A-Za-z0-9_.-]+", name):
        raise FeintError(where, f"a name of letters, digits, '_', '.', '-', got {name!r}")
    try:
        seconds = float(loiter)
    except ValueError:
        raise FeintError(where, f"loiter must be seconds, got {loiter!r}") from None
    if not (seconds >= 0 and math.isfinite(seconds)):
        raise FeintError(where, f"loiter must be >= 0, got {loiter!r}")
    return AreaSpec(name, parse_point(point, f"{where} {name}"), seconds)


# ---------------------------------------------------------------------------------------------
# Reading


@dataclass
class StreetTable:
    """Drivable OSM segments: node id → (lon, lat), and per segment (u, v, highway, name,
    oneway): oneway 1 when it may be driven only from u to v, 0 both ways."""

    lonlat: dict[int, tuple[float, float]] = field(default_factory=dict)
    segments: list[tuple[int, int, str, str | None, int]] = field(default_factory=list)


def _first(value: Any) -> Any:
    """One value of a tag that may be a list (osmnx) or missing (NaN in pandas)."""
    if isinstance(value, list):
        value = value[0] if value else None
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return None
    return value


def _read_pbf(path: Path, bbox: Sequence[float] | None) -> StreetTable:
    import pyrosm

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            osm = pyrosm.OSM(str(path), bounding_box=list(bbox) if bbox is not None else None)
            got = osm.get_network(network_type="driving", nodes=True)
        except Exception as exc:  # pyrosm raises its own and protobuf decoding errors alike
            raise FeintError("FILE", f"cannot read {path.name} as OSM PBF: {exc}") from None
    table = StreetTable()
    if got is None:
        return table
    nodes, edges = got
    for nid, lon, lat in zip(nodes["id"], nodes["lon"], nodes["lat"]):
        table.lonlat[int(nid)] = (float(lon), float(lat))
    n = len(edges)
    names = edges["name"] if "name" in edges else [None] * n
    oneway = edges["oneway"] if "oneway" in edges else [None] * n
    junction = edges["junction"] if "junction" in edges else [None] * n
    for u, v, hw, nm, ow, jn in zip(
        edges["u"], edges["v"], edges["highway"], names, oneway, junction
    ):
        hw = str(_first(hw))
        ow = str(_first(ow) or "").lower()
        a, b = int(u), int(v)
        if ow == "-1":
            a, b = b, a
        # as osmnx decides for XML: the oneway tag, or a roundabout
        one = ow in ("yes", "true", "1", "-1") or _first(jn) == "roundabout"
        table.segments.append((a, b, hw, _first(nm), int(one)))
    return table


def _read_xml(path: Path) -> StreetTable:
    import osmnx

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            g = osmnx.graph_from_xml(path, bidirectional=False, simplify=False, retain_all=True)
        except Exception as exc:  # osmnx raises its own and XML parser errors alike
            raise FeintError("FILE", f"cannot read {path.name} as OSM XML: {exc}") from None
    table = StreetTable()
    for nid, data in g.nodes(data=True):
        table.lonlat[int(nid)] = (float(data["x"]), float(data["y"]))
    for u, v, data in g.edges(data=True):
        # osmnx adds both directions of a two-way street and one of a one-way street
        both = g.has_edge(v, u)
        if both and int(u) > int(v):
            continue
        hw, nm = str(_first(data.get("highway"))), _first(data.get("name"))
        table.segments.append((int(u), int(v), hw, nm, int(not both)))
    return table


def read_osm(path: str | Path, bbox: Sequence[float] | None = None) -> StreetTable:
    """The drivable segments of an OSM extract, within ``bbox`` = (west, south, east, north)
    when given (both ends of a segment inside it)."""
    p = Path(path)
    if not p.is_file():
        raise FeintError("FILE", f"no such file: {path}")
    name = p.name.lower()
    if name.endswith(".pbf"):
        table = _read_pbf(p, bbox)
    elif name.endswith((".osm", ".xml")):
        table = _read_xml(p)
    else:
        raise FeintError("FILE", f"expected an .osm.pbf or .osm file, got {p.name}")

    def inside(n: int) -> bool:
        if bbox is None:
            return True
        lon, lat = table.lonlat[n]
        return bbox[0] <= lon <= bbox[2] and bbox[1] <= lat <= bbox[3]

    table.segments = [
        s
        for s in table.segments
        if s[2] in DRIVABLE
        and s[0] in table.lonlat
        and s[1] in table.lonlat
        and inside(s[0])
        and inside(s[1])
    ]
    return table


def parse_bbox(text: str) -> tuple[float, float, float, float]:
    """``WEST,SOUTH,EAST,NORTH`` in degrees."""
    try:
        w, s, e, n = (float(v) for v in text.split(","))
    except ValueError:
        raise FeintError("--bbox", f"expected WEST,SOUTH,EAST,NORTH, got {text!r}") from None
    if not (-180 <= w < e <= 180 and -90 <= s < n <= 90):
        raise FeintError("--bbox", f"expected west < east and south < north, got {text!r}")
    return (w, s, e, n)


# ---------------------------------------------------------------------------------------------
# The street graph → E1


class _Groups:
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


def _chains(g: nx.Graph, anchors: set[int]) -> list[list[int]]:
    """The stretches between anchors: node lists from anchor to anchor, each edge once."""
    seen: set[frozenset[int]] = set()
    out: list[list[int]] = []
    for a in sorted(anchors):
        for b in sorted(g.neighbors(a)):
            if frozenset((a, b)) in seen:
                continue
            chain = [a, b]
            seen.add(frozenset((a, b)))
            while chain[-1] not in anchors:
                prev, cur = chain[-2], chain[-1]
                nxt = next(n for n in g.neighbors(cur) if n != prev)
                seen.add(frozenset((cur, nxt)))
                chain.append(nxt)
            out.append(chain)
    return out


def _snap(
    point: Point,
    where: str,
    ids: np.ndarray,
    xy: np.ndarray,
    frame: LocalFrame,
    snap: float,
    index: dict[int, int],
    what: str = "street node",
) -> int:
    """The OSM node a point names, or the nearest of ``ids`` within ``snap`` metres."""
    if point.osm_id is not None:
        if point.osm_id not in index:
            raise FeintError(where, f"node {point.osm_id} is not a node of the kept streets")
        return point.osm_id
    x, y = frame.to_local(point.lon, point.lat)
    d = np.hypot(xy[:, 0] - float(x), xy[:, 1] - float(y))
    k = int(np.argmin(d))
    if d[k] > snap:
        raise FeintError(
            where,
            f"{point.text} lies {d[k]:.0f} m from the nearest {what}, beyond --snap "
            f"{snap:g} m (outside the data?)",
        )
    return int(ids[k])


def _street_graph(table: StreetTable, military: frozenset[str], file: str) -> nx.Graph:
    """The undirected street graph of the segments, its largest connected part: per edge
    whether it is ``military``, its ``name``, and ``only`` = (u, v) where it may be driven only
    from u to v (None both ways)."""
    g = nx.Graph()
    for u, v, hw, nm, one in table.segments:
        if u == v:
            continue
        only = (u, v) if one else None
        mil = hw in military
        if g.has_edge(u, v):
            # two ways over one node pair: as two links of two crossings in _lay_e1, the
            # military one's class and name, and the directions of both (or the military one's)
            e = g.edges[u, v]
            if e["military"] == mil:
                if e["only"] != only:
                    e["only"] = None  # one way each way, or one of them both ways
            elif mil:
                e.update(military=True, name=nm, only=only)
            continue
        g.add_edge(u, v, military=mil, name=nm, only=only)
    if g.number_of_edges() == 0:
        raise FeintError("FILE", f"no drivable streets in {file}")
    part = max(nx.connected_components(g), key=lambda c: (len(c), -min(c)))
    return g.subgraph(part).copy()


def _convoy_core(g: nx.Graph, oneway: bool, file: str) -> set[int]:
    """The convoy's network: the largest part of Em in which every node can be driven to from
    every other (one-way streets one way only with ``oneway``)."""
    drivable = nx.DiGraph()
    for u, v, d in g.edges(data=True):
        if d["military"]:
            for a, b in ((u, v), (v, u)):
                if not oneway or d["only"] in (None, (a, b)):
                    drivable.add_edge(a, b)
    if drivable.number_of_nodes() == 0:
        raise FeintError("--military", f"no street of these classes in the kept network of {file}")
    parts: list[set[int]] = list(nx.strongly_connected_components(drivable))
    return max(parts, key=lambda c: (len(c), -min(c)))


def _merge_crossings(
    g: nx.Graph, anchors: set[int], pos: dict[int, tuple[float, float]], tol: float
) -> tuple[list[list[int]], _Groups, dict[int, tuple[float, float]]]:
    """The stretches between anchors, the anchors merged where a stretch shorter than ``tol``
    joins two, and each merged crossing's centroid (by its representative)."""
    chains = _chains(g, anchors)
    groups = _Groups()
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


def _lay_e1(
    g: nx.Graph,
    chains: list[list[int]],
    groups: _Groups,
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
        data = g.edges[ch[0], ch[1]]
        ways = [g.edges[a, b]["only"] for a, b in itertools.pairwise(ch)]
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


def _convoy_graph(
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


def _deception_routes(
    g: nx.DiGraph,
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
    if k == 0 or source not in g or target not in g:
        return [], False

    def line(route: list[str]) -> LineString:
        return LineString([nodes[n] for n in route])

    near = [line(reference).buffer(corridor)]
    kept: list[list[str]] = []
    try:
        paths = nx.shortest_simple_paths(g, source, target, "length")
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
class Imported:
    """An imported scenario, the comment to head its file with, and what the import did."""

    scenario: Scenario
    header: str
    osm_nodes: int
    merged: int
    edge_lengths: tuple[float, float, float]  # min, median, max (m)


def import_osm(
    path: str | Path,
    reference: tuple[str, str],
    *,
    deception: int = 2,
    areas: Iterable[str | AreaSpec] = (),
    bbox: Sequence[float] | None = None,
    edge_length: float = 100.0,
    merge: float | None = None,
    military: Iterable[str] = MILITARY,
    detour: float = 2.0,
    overlap: float = 0.3,
    corridor: float | None = None,
    oneway: bool = False,
    snap: float = 250.0,
    name: str | None = None,
    agents: int = 2,
    speed: float = 13.5,
    endurance: float = 1800.0,
    spacing: float = 0.0,
    adjacency_radius: float | None = None,
) -> Imported:
    """An ordinary scenario from an OSM extract (see the module's description).

    Parameters
    ----------
    path : str or Path
        ``.osm.pbf`` or ``.osm`` XML.
    reference : (str, str)
        The convoy's start and end: ``LAT,LON`` or an OSM node id each, snapped to the nearest
        node of the convoy's network (the military streets it can drive to and from).
    deception : int
        K, the deception routes to generate.
    areas : iterable of ``NAME:LAT,LON:LOITER`` or :class:`AreaSpec`
        Areas of interest, snapped to the nearest street node.
    bbox : (west, south, east, north), optional
        Keep only the streets inside.
    edge_length, merge : float
        The E1 edge length aimed at (m) and the stretch below which anchors merge (default a
        quarter of ``edge_length``).
    military : iterable of str
        Highway classes of Em.
    detour : float
        A deception route may be at most this many times the reference's length.
    overlap, corridor : float
        A deception route may run at most ``overlap`` of its length within ``corridor`` metres
        (default half ``edge_length``) of the reference or of an earlier deception route: the
        twin carriageway of the reference is no alternative.
    oneway : bool
        The convoy drives one-way streets only in their direction. Off by default: the thesis's
        graph is undirected (§2.2), and a military convoy is not bound by civil traffic rules.
    snap : float
        A point farther than this from every street node is refused (m).
    name, agents, speed, endurance, spacing, adjacency_radius
        The scenario's fields (docs/formats.md §1); ``adjacency_radius`` defaults to 2.5 ×
        ``edge_length``.

    Raises
    ------
    FeintError
        One line naming the argument: no drivable streets, a point outside the data, no route
        between the ends, fewer deception routes than asked.
    """
    src = Path(path)
    if not (edge_length > 0 and math.isfinite(edge_length)):
        raise FeintError("--edge-length", f"must be > 0, got {edge_length!r}")
    tol = 0.25 * edge_length if merge is None else merge
    if not (tol >= 0 and math.isfinite(tol)):
        raise FeintError("--merge", f"must be >= 0, got {merge!r}")
    if isinstance(deception, bool) or not isinstance(deception, int) or deception < 0:
        raise FeintError("--deception", f"must be an integer >= 0, got {deception!r}")
    if not detour >= 1:
        raise FeintError("--detour", f"must be >= 1, got {detour!r}")
    if not 0 <= overlap <= 1:
        raise FeintError("--overlap", f"must be in [0, 1], got {overlap!r}")
    for value, flag, low in (
        (corridor, "--corridor", 0.0),
        (snap, "--snap", None),
        (speed, "--speed", None),
        (endurance, "--endurance", None),
        (spacing, "--spacing", 0.0),
        (adjacency_radius, "--adjacency-radius", None),
    ):
        if value is None:
            continue
        ok = math.isfinite(value) and (value >= low if low is not None else value > 0)
        if not ok:
            raise FeintError(flag, f"must be {'>= 0' if low is not None else '> 0'}, got {value!r}")
    if name is not None and not NAME_RE.match(name):
        raise FeintError("--name", f"must match [a-z0-9-]+, got {name!r}")
    if isinstance(agents, bool) or not isinstance(agents, int) or agents < 1:
        raise FeintError("--agents", f"must be an integer >= 1, got {agents!r}")
    mil = frozenset(military)
    unknown = sorted(mil - DRIVABLE)
    if unknown:
        raise FeintError("--military", f"not drivable highway classes: {', '.join(unknown)}")
    area_specs = [a if isinstance(a, AreaSpec) else parse_area(a) for a in areas]
    names = [a.name for a in area_specs]
    if len(set(names)) != len(names):
        raise FeintError("--area", "area names must be distinct")
    generated = next((n for n in names if _GENERATED.match(n)), None)
    if generated is not None:
        raise FeintError(
            f"--area {generated}", "names of the form n<digits> or s<k>-<j> are the import's own"
        )
    ends = (
        parse_point(reference[0], "--reference FROM"),
        parse_point(reference[1], "--reference TO"),
    )

    table = read_osm(src, bbox)
    if not table.segments:
        where = "--bbox" if bbox is not None else "FILE"
        raise FeintError(
            where, f"no drivable streets in {src.name}" + (" inside the box" if bbox else "")
        )

    g = _street_graph(table, mil, src.name)

    # the local frame at the centre of the kept network
    ids = np.array(sorted(g.nodes), dtype=np.int64)
    lon = np.array([table.lonlat[int(n)][0] for n in ids])
    lat = np.array([table.lonlat[int(n)][1] for n in ids])
    origin = (
        round(float((lat.min() + lat.max()) / 2), 6),
        round(float((lon.min() + lon.max()) / 2), 6),
    )
    frame = LocalFrame(origin)
    x, y = frame.to_local(lon, lat)
    xy = np.column_stack([x, y])
    index = {int(n): k for k, n in enumerate(ids)}
    pos = {int(n): (float(xy[k, 0]), float(xy[k, 1])) for k, n in enumerate(ids)}

    core = _convoy_core(g, oneway, src.name)
    in_core = np.array([int(n) in core for n in ids])
    src_osm, dst_osm = (
        _snap(p, w, ids[in_core], xy[in_core], frame, snap, index, "node of the convoy's streets")
        for p, w in zip(ends, ("--reference FROM", "--reference TO"))
    )
    for p, n, w in zip(ends, (src_osm, dst_osm), ("--reference FROM", "--reference TO")):
        if n not in core:
            raise FeintError(
                w,
                f"node {p.text} is not on the convoy's network (the military streets it can "
                "drive to and from)",
            )
    area_osm = [_snap(a.point, f"--area {a.name}", ids, xy, frame, snap, index) for a in area_specs]

    # anchors, stretches between them, and merged crossings
    anchors = {src_osm, dst_osm, *area_osm}
    for n in g.nodes:
        incident = [(d["military"], d["name"]) for d in g[n].values()]
        if len(incident) != 2 or incident[0] != incident[1]:
            anchors.add(n)
    chains, groups, centre = _merge_crossings(g, anchors, pos, tol)
    node_id = {r: f"n{r}" for r in centre}
    for a, n in zip(area_specs, area_osm):
        r = groups.find(n)
        clash = next(
            (b.name for b, m in zip(area_specs, area_osm) if b is not a and groups.find(m) == r),
            None,
        )
        if clash is not None:
            raise FeintError("--area", f"{a.name} and {clash} snap to the same street node")
        node_id[r] = a.name
    s_group, t_group = groups.find(src_osm), groups.find(dst_osm)
    if s_group == t_group:
        raise FeintError("--reference", "both ends snap to the same street node")

    nodes, streets, drive = _lay_e1(g, chains, groups, centre, pos, node_id, edge_length)

    env = Environment(nodes=nodes, streets=streets)
    source, target = node_id[s_group], node_id[t_group]
    m = _convoy_graph(nodes, streets, drive, oneway)
    try:
        ref = nx.shortest_path(m, source, target, weight="length")
    except (nx.NetworkXNoPath, nx.NodeNotFound):
        raise FeintError(
            "--reference",
            f"no route over military streets between {ends[0].text} and {ends[1].text}",
        ) from None
    ref_len = nx.path_weight(m, ref, weight="length")
    rest = m.copy()
    rest.remove_edges_from([*itertools.pairwise(ref), *zip(ref[1:], ref)])
    corridor = 0.5 * edge_length if corridor is None else corridor
    decoys, capped = _deception_routes(
        rest, nodes, ref, deception, detour * ref_len, overlap, corridor
    )
    if len(decoys) < deception:
        raise FeintError(
            "--deception",
            f"only {len(decoys)} route(s) over military streets between the ends share no edge "
            f"with the reference, run at most --overlap {overlap:g} of their length within "
            f"--corridor {corridor:g} m of the reference or an earlier one, and keep within "
            f"--detour {detour:g} (× {ref_len:.0f} m)"
            + (f", among the first {MAX_CANDIDATES} candidates" if capped else ""),
        )

    stem = src.name.lower().removesuffix(".pbf").removesuffix(".osm").removesuffix(".xml")
    sc_name = name if name is not None else (_SAFE.sub("-", stem).strip("-") or "imported")
    plural = {True: "s", False: ""}
    description = (
        f"OpenStreetMap streets of {src.name}: {len(nodes)} nodes, reference {ref_len:.0f} m, "
        f"{len(decoys)} deception route{plural[len(decoys) != 1]}, {len(area_specs)} "
        f"area{plural[len(area_specs) != 1]} of interest"
    )
    scenario = env.to_scenario(
        name=sc_name,
        description=description,
        origin={"lat": origin[0], "lon": origin[1]},
        reference=ref,
        deception_routes=decoys,
        areas_of_interest=[
            {"node": node_id[groups.find(n)], "loiter": a.loiter}
            for a, n in zip(area_specs, area_osm)
        ],
        agents={"count": agents, "speed": speed, "endurance": endurance},
        spacing=spacing,
        adjacency_radius=2.5 * edge_length if adjacency_radius is None else adjacency_radius,
    )
    lengths = sorted(
        math.dist(scenario.nodes[a], scenario.nodes[b])
        for st in scenario.streets
        for a, b in zip(st.nodes, st.nodes[1:])
    )
    header = (
        f"{sc_name}: imported by `feint import osm` from {src.name}.\n"
        f"Drivable streets as E1 edges of about {edge_length:g} m (merge {tol:g} m); military "
        f"classes: {', '.join(sorted(mil))}.\n"
        f"Reference {ends[0].text} -> {ends[1].text}; node ids n<OSM id> are OSM nodes.\n"
        f"{ATTRIBUTION}"
    )
    return Imported(
        scenario=scenario,
        header=header,
        osm_nodes=g.number_of_nodes(),
        merged=len(anchors) - len(centre),
        edge_lengths=(lengths[0], lengths[len(lengths) // 2], lengths[-1]),
    )


__all__ = [
    "ATTRIBUTION",
    "DRIVABLE",
    "MILITARY",
    "AreaSpec",
    "Imported",
    "Point",
    "StreetTable",
    "import_osm",
    "parse_area",
    "parse_bbox",
    "parse_point",
    "read_osm",
]
