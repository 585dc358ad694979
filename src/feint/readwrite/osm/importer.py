"""The import itself: an OSM extract and :class:`~feint.readwrite.osm.options.ImportOptions`
in, an ordinary scenario and an :class:`ImportReport` out (the steps are described in
:mod:`feint.readwrite.osm`)."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import networkx as nx
import numpy as np

from feint.core.environment import Environment
from feint.core.errors import FeintError
from feint.core.geo import LocalFrame
from feint.core.report import Report
from feint.core.scenario import Scenario
from feint.readwrite.osm.extract import StreetTable, read_osm
from feint.readwrite.osm.options import AreaSpec, ImportOptions, Point, options_of
from feint.readwrite.osm.routes import ConvoyRoutes, convoy_core, convoy_routes
from feint.readwrite.osm.streets import Groups, anchors_of, lay_e1, merge_crossings, street_graph

#: The credit OpenStreetMap's licence (ODbL 1.0) asks of every product made from its data.
ATTRIBUTION = (
    "Map data © OpenStreetMap contributors, under the Open Database License (ODbL) 1.0: "
    "https://www.openstreetmap.org/copyright"
)

_SAFE = re.compile(r"[^a-z0-9-]+")


@dataclass(frozen=True)
class ImportReport(Report):
    """An imported scenario, the comment to head its file with, and what the import did: the
    OSM street nodes kept, the anchors merged into crossings, and the scenario's nodes, E1 edge
    lengths (min, median, max; m), reference length (m), deception routes and areas."""

    scenario: Scenario = field(repr=False)
    header: str = field(repr=False)
    name: str
    osm_nodes: int
    merged: int
    nodes: int
    edge_lengths: tuple[float, float, float]
    reference_length: float
    deception_routes: int
    areas: int

    def summary(self) -> str:
        """One line: the street nodes in and out, the edge lengths, the scenario's
        description."""
        lo, mid, hi = self.edge_lengths
        return (
            f"{self.osm_nodes} street nodes of OSM ({self.merged} merged into crossings) -> "
            f"{self.nodes} nodes; E1 edges {lo:.0f}/{mid:.0f}/{hi:.0f} m "
            f"(min/median/max); {self.scenario.description}"
        )


@dataclass(frozen=True)
class _Located:
    """The kept street nodes on the local frame at the data's centre: by OSM id (``ids``,
    sorted), their metres (``xy``), each id's row (``index``) and its metres (``pos``)."""

    origin: tuple[float, float]
    frame: LocalFrame
    ids: np.ndarray
    xy: np.ndarray
    index: dict[int, int]
    pos: dict[int, tuple[float, float]]


def _locate(graph: nx.Graph, table: StreetTable) -> _Located:
    """The local frame at the centre of the kept network, and its nodes on it."""
    ids = np.array(sorted(graph.nodes), dtype=np.int64)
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
    return _Located(origin, frame, ids, xy, index, pos)


def _snap(
    point: Point,
    where: tuple[str, str],
    located: _Located,
    among: np.ndarray,
    snap: float,
    what: str,
) -> int:
    """The OSM node a point names, or the nearest of the ``among`` rows within ``snap``
    metres; ``where`` = (the field at fault, a label heading the message or "")."""
    field_name, label = where
    head = f"{label}: " if label else ""
    if point.osm_id is not None:
        if point.osm_id not in located.index:
            raise FeintError(
                field_name, f"{head}node {point.osm_id} is not a node of the kept streets"
            )
        return point.osm_id
    ids, xy = located.ids[among], located.xy[among]
    x, y = located.frame.to_local(point.lon, point.lat)
    d = np.hypot(xy[:, 0] - float(x), xy[:, 1] - float(y))
    k = int(np.argmin(d))
    if d[k] > snap:
        raise FeintError(
            field_name,
            f"{head}{point.text} lies {d[k]:.0f} m from the nearest {what}, beyond snap "
            f"{snap:g} m (outside the data?)",
        )
    return int(ids[k])


def _snap_mission(
    graph: nx.Graph, located: _Located, options: ImportOptions, file: str
) -> tuple[int, int, list[int]]:
    """The OSM nodes of the reference's ends, on the convoy's network, and of the areas."""
    core = convoy_core(graph, options.oneway, file)
    in_core = np.array([int(n) in core for n in located.ids])
    ends = options.ends
    src_osm, dst_osm = (
        _snap(p, ("reference", ""), located, in_core, options.snap, "node of the convoy's streets")
        for p in ends
    )
    for p, n in zip(ends, (src_osm, dst_osm)):
        if n not in core:
            raise FeintError(
                "reference",
                f"node {p.text} is not on the convoy's network (the military streets it can "
                "drive to and from)",
            )
    everywhere = np.ones(len(located.ids), dtype=bool)
    area_osm = [
        _snap(a.point, ("areas", a.name), located, everywhere, options.snap, "street node")
        for a in options.areas
    ]
    return src_osm, dst_osm, area_osm


def _name_crossings(
    groups: Groups,
    centre: dict[int, tuple[float, float]],
    areas: tuple[AreaSpec, ...],
    area_osm: list[int],
) -> dict[int, str]:
    """Each merged crossing's node id (by its representative): n<OSM id>, or the name of the
    area of interest snapped to it."""
    node_id = {r: f"n{r}" for r in centre}
    for a, n in zip(areas, area_osm):
        r = groups.find(n)
        clash = next(
            (b.name for b, m in zip(areas, area_osm) if b is not a and groups.find(m) == r),
            None,
        )
        if clash is not None:
            raise FeintError("areas", f"{a.name} and {clash} snap to the same street node")
        node_id[r] = a.name
    return node_id


def _scenario(
    src: Path,
    options: ImportOptions,
    origin: tuple[float, float],
    env: Environment,
    routes: ConvoyRoutes,
    areas: list[dict[str, Any]],
) -> Scenario:
    """The scenario of the laid streets and the convoy's routes, with the options' fields."""
    stem = src.name.lower().removesuffix(".pbf").removesuffix(".osm").removesuffix(".xml")
    name = (
        options.name
        if options.name is not None
        else (_SAFE.sub("-", stem).strip("-") or "imported")
    )
    plural = {True: "s", False: ""}
    k, n_areas = len(routes.deception), len(areas)
    description = (
        f"OpenStreetMap streets of {src.name}: {len(env.nodes)} nodes, reference "
        f"{routes.length:.0f} m, {k} deception route{plural[k != 1]}, {n_areas} "
        f"area{plural[n_areas != 1]} of interest"
    )
    return env.to_scenario(
        name=name,
        description=description,
        origin={"lat": origin[0], "lon": origin[1]},
        reference=routes.reference,
        deception_routes=routes.deception,
        areas_of_interest=areas,
        agents={"count": options.agents, "speed": options.speed, "endurance": options.endurance},
        spacing=options.spacing,
        adjacency_radius=options.effective_adjacency_radius,
    )


def _header(scenario: Scenario, src: Path, options: ImportOptions) -> str:
    """The comment heading the scenario's file: what made it, from what, and OSM's credit."""
    start, end = options.ends
    classes = ", ".join(sorted(options.military))
    return (
        f"{scenario.name}: imported by `feint import osm` from {src.name}.\n"
        f"Drivable streets as E1 edges of about {options.edge_length:g} m (merge "
        f"{options.effective_merge:g} m); military classes: {classes}.\n"
        f"Reference {start.text} -> {end.text}; node ids n<OSM id> are OSM nodes.\n"
        f"{ATTRIBUTION}"
    )


def import_osm(
    path: str | Path, options: ImportOptions | None = None, /, **changes: Any
) -> ImportReport:
    """An ordinary scenario from an OSM extract (thesis §2.2; the steps are described in
    :mod:`feint.readwrite.osm`).

    Parameters
    ----------
    path : str or Path
        ``.osm.pbf`` or ``.osm`` XML.
    options : ImportOptions, optional
        The import's options (their meaning and defaults are :class:`ImportOptions`'s).
    **changes
        Options by name, over ``options`` or alone (then ``reference`` is required).

    Returns
    -------
    ImportReport
        The scenario, the comment to head its file with, and what the import did.

    Raises
    ------
    FeintError
        One line naming the parameter: a bad option, no drivable streets, a point outside the
        data, no route between the ends, fewer deception routes than asked.

    Examples
    --------
    The options by keyword, or as :class:`ImportOptions` with changes over them:

    >>> opts = ImportOptions(("60.1711,24.9360", "60.1649,24.9520"), edge_length=80.0)
    >>> import_osm("missing.osm.pbf", opts, deception=1)
    Traceback (most recent call last):
    ...
    feint.core.errors.FeintError: path: no such file: missing.osm.pbf
    """
    opts = options_of(options, changes)
    src = Path(path)
    table = read_osm(src, opts.bbox)
    if not table.segments:
        raise FeintError(
            "bbox" if opts.bbox is not None else "path",
            f"no drivable streets in {src.name}" + (" inside the box" if opts.bbox else ""),
        )
    graph = street_graph(table, opts.military, src.name)
    located = _locate(graph, table)
    src_osm, dst_osm, area_osm = _snap_mission(graph, located, opts, src.name)

    # anchors, the stretches between them, and merged crossings
    anchors = anchors_of(graph, [src_osm, dst_osm, *area_osm])
    chains, groups, centre = merge_crossings(graph, anchors, located.pos, opts.effective_merge)
    node_id = _name_crossings(groups, centre, opts.areas, area_osm)
    s_group, t_group = groups.find(src_osm), groups.find(dst_osm)
    if s_group == t_group:
        raise FeintError("reference", "both ends snap to the same street node")
    nodes, streets, drive = lay_e1(
        graph, chains, groups, centre, located.pos, node_id, opts.edge_length
    )
    env = Environment(nodes=nodes, streets=streets)
    routes = convoy_routes(nodes, streets, drive, (node_id[s_group], node_id[t_group]), opts)

    areas = [
        {"node": node_id[groups.find(n)], "loiter": a.loiter} for a, n in zip(opts.areas, area_osm)
    ]
    scenario = _scenario(src, opts, located.origin, env, routes, areas)
    lengths = sorted(
        math.dist(scenario.nodes[a], scenario.nodes[b])
        for st in scenario.streets
        for a, b in zip(st.nodes, st.nodes[1:])
    )
    return ImportReport(
        scenario=scenario,
        header=_header(scenario, src, opts),
        name=scenario.name,
        osm_nodes=graph.number_of_nodes(),
        merged=len(anchors) - len(centre),
        nodes=len(scenario.nodes),
        edge_lengths=(lengths[0], lengths[len(lengths) // 2], lengths[-1]),
        reference_length=routes.length,
        deception_routes=len(routes.deception),
        areas=len(areas),
    )


__all__ = ["ATTRIBUTION", "ImportReport", "import_osm"]
