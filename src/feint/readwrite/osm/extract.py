"""Reading an OSM extract: the drivable street segments of an ``.osm.pbf`` file (pyrosm) or an
``.osm`` XML file (osmnx), both offline."""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from feint.core.errors import FeintError
from feint.readwrite.osm.options import DRIVABLE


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
            raise FeintError("path", f"cannot read {path.name} as OSM PBF: {exc}") from None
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
            graph = osmnx.graph_from_xml(path, bidirectional=False, simplify=False, retain_all=True)
        except Exception as exc:  # osmnx raises its own and XML parser errors alike
            raise FeintError("path", f"cannot read {path.name} as OSM XML: {exc}") from None
    table = StreetTable()
    for nid, data in graph.nodes(data=True):
        table.lonlat[int(nid)] = (float(data["x"]), float(data["y"]))
    for u, v, data in graph.edges(data=True):
        # osmnx adds both directions of a two-way street and one of a one-way street
        both = graph.has_edge(v, u)
        if both and int(u) > int(v):
            continue
        hw, nm = str(_first(data.get("highway"))), _first(data.get("name"))
        table.segments.append((int(u), int(v), hw, nm, int(not both)))
    return table


def read_osm(path: str | Path, bbox: Sequence[float] | None = None) -> StreetTable:
    """The drivable segments of an OSM extract, within ``bbox`` = (west, south, east, north)
    when given (both ends of a segment inside it).

    Raises
    ------
    FeintError
        Naming ``path``: no such file, not an ``.osm.pbf`` or ``.osm`` file, or unreadable.
    """
    p = Path(path)
    if not p.is_file():
        raise FeintError("path", f"no such file: {path}")
    name = p.name.lower()
    if name.endswith(".pbf"):
        table = _read_pbf(p, bbox)
    elif name.endswith((".osm", ".xml")):
        table = _read_xml(p)
    else:
        raise FeintError("path", f"expected an .osm.pbf or .osm file, got {p.name}")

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


__all__ = ["StreetTable", "read_osm"]
