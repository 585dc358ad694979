"""Plans out of feint: GeoJSON, KML and CSV of the timed waypoints (docs/formats.md §7).

Every export is of a checked plan and its scenario: each agent's waypoints with their node,
local metres, arrival and departure times (seconds from launch) and, for a scenario with an
``origin``, longitude and latitude on WGS84 (:mod:`feint.geo`). GeoJSON and KML need the
origin; CSV carries the local metres always and the coordinates when there is one.
:func:`read_geojson` reads a GeoJSON export back to timed waypoints, so that a web map's file
can be checked against the plan it came from.
"""

from __future__ import annotations

import csv
import io
import json
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from feint._io import write_text_atomic
from feint.errors import FeintError
from feint.geo import LocalFrame, frame_of
from feint.plan import Plan
from feint.scenario import Scenario

#: The formats :func:`export_plan` writes, with their file suffixes.
FORMATS = {"geojson": ".geojson", "kml": ".kml", "csv": ".csv"}
KML_NS = "http://www.opengis.net/kml/2.2"


@dataclass(frozen=True)
class TimedPoint:
    """One exported waypoint: the agent, its index along the walk, the node, local metres,
    longitude and latitude (None without an origin) and the times."""

    agent: str
    index: int
    node: str
    x: float
    y: float
    lon: float | None
    lat: float | None
    arrive: float
    depart: float


def timed_points(scenario: Scenario, plan: Plan, frame: LocalFrame | None) -> list[TimedPoint]:
    """Every waypoint of the plan, agent by agent, with its coordinates in ``frame``."""
    out: list[TimedPoint] = []
    for ag in plan.agents:
        xs = [w.x for w in ag.waypoints]
        ys = [w.y for w in ag.waypoints]
        lons, lats = frame.to_lonlat(xs, ys) if frame is not None and xs else ([], [])
        for k, w in enumerate(ag.waypoints):
            out.append(
                TimedPoint(
                    ag.name,
                    k,
                    w.node,
                    w.x,
                    w.y,
                    float(lons[k]) if frame is not None else None,
                    float(lats[k]) if frame is not None else None,
                    w.arrive,
                    w.depart,
                )
            )
    return out


def to_geojson(scenario: Scenario, plan: Plan) -> dict[str, Any]:
    """A FeatureCollection: per agent a LineString of its walk, and a Point per waypoint with
    ``agent``, ``index``, ``node``, ``arrive`` and ``depart`` (seconds) as properties."""
    frame = frame_of(scenario, "GeoJSON coordinates")
    points = timed_points(scenario, plan, frame)
    features: list[dict[str, Any]] = []
    for ag in plan.agents:
        mine = [p for p in points if p.agent == ag.name]
        features.append(
            {
                "type": "Feature",
                "geometry": {"type": "LineString", "coordinates": [[p.lon, p.lat] for p in mine]},
                "properties": {"kind": "path", "agent": ag.name},
            }
        )
        features += [
            {
                "type": "Feature",
                "geometry": {"type": "Point", "coordinates": [p.lon, p.lat]},
                "properties": {
                    "kind": "waypoint",
                    "agent": p.agent,
                    "index": p.index,
                    "node": p.node,
                    "arrive": p.arrive,
                    "depart": p.depart,
                },
            }
            for p in mine
        ]
    return {
        "type": "FeatureCollection",
        "feint": {
            "scenario": scenario.name,
            "method": plan.method,
            "origin": {"lat": scenario.origin[0], "lon": scenario.origin[1]}
            if scenario.origin
            else None,
        },
        "features": features,
    }


def read_geojson(data: dict[str, Any] | str | Path, scenario: Scenario) -> list[TimedPoint]:
    """The timed waypoints of a GeoJSON export, back in the scenario's local metres."""
    doc: dict[str, Any] = (
        data if isinstance(data, dict) else json.loads(Path(data).read_text(encoding="utf-8"))
    )
    frame = frame_of(scenario, "GeoJSON coordinates")
    out = []
    for f in doc.get("features", []):
        props = f.get("properties") or {}
        if props.get("kind") != "waypoint":
            continue
        lon, lat = f["geometry"]["coordinates"][:2]
        x, y = frame.to_local(lon, lat)
        out.append(
            TimedPoint(
                str(props["agent"]),
                int(props["index"]),
                str(props["node"]),
                float(x),
                float(y),
                float(lon),
                float(lat),
                float(props["arrive"]),
                float(props["depart"]),
            )
        )
    return out


def to_kml(scenario: Scenario, plan: Plan) -> str:
    """KML 2.2: a Folder per agent with its walk as a LineString and a Placemark per waypoint
    whose ExtendedData holds ``node``, ``arrive`` and ``depart`` (seconds)."""
    frame = frame_of(scenario, "KML coordinates")
    points = timed_points(scenario, plan, frame)
    ET.register_namespace("", KML_NS)
    kml = ET.Element(f"{{{KML_NS}}}kml")
    doc = ET.SubElement(kml, f"{{{KML_NS}}}Document")
    ET.SubElement(doc, f"{{{KML_NS}}}name").text = f"{scenario.name}: {plan.method}"
    for ag in plan.agents:
        mine = [p for p in points if p.agent == ag.name]
        folder = ET.SubElement(doc, f"{{{KML_NS}}}Folder")
        ET.SubElement(folder, f"{{{KML_NS}}}name").text = ag.name
        path = ET.SubElement(folder, f"{{{KML_NS}}}Placemark")
        ET.SubElement(path, f"{{{KML_NS}}}name").text = f"{ag.name} path"
        line = ET.SubElement(path, f"{{{KML_NS}}}LineString")
        ET.SubElement(line, f"{{{KML_NS}}}coordinates").text = " ".join(
            f"{p.lon!r},{p.lat!r},0" for p in mine
        )
        for p in mine:
            pm = ET.SubElement(folder, f"{{{KML_NS}}}Placemark")
            ET.SubElement(pm, f"{{{KML_NS}}}name").text = f"{p.index}: {p.node}"
            ext = ET.SubElement(pm, f"{{{KML_NS}}}ExtendedData")
            for key, value in (("node", p.node), ("arrive", p.arrive), ("depart", p.depart)):
                d = ET.SubElement(ext, f"{{{KML_NS}}}Data", name=key)
                ET.SubElement(d, f"{{{KML_NS}}}value").text = (
                    value if isinstance(value, str) else repr(value)
                )
            pt = ET.SubElement(pm, f"{{{KML_NS}}}Point")
            ET.SubElement(pt, f"{{{KML_NS}}}coordinates").text = f"{p.lon!r},{p.lat!r},0"
    ET.indent(kml)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(kml, encoding="unicode") + "\n"


CSV_COLUMNS = ["agent", "index", "node", "x", "y", "lon", "lat", "arrive", "depart"]


def to_csv(scenario: Scenario, plan: Plan) -> str:
    """One row per waypoint: :data:`CSV_COLUMNS`; ``lon`` and ``lat`` empty without an
    origin."""
    frame = LocalFrame(scenario.origin) if scenario.origin is not None else None
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, lineterminator="\n")
    w.writeheader()
    for p in timed_points(scenario, plan, frame):
        row = {c: getattr(p, c) for c in CSV_COLUMNS}
        w.writerow(
            {k: "" if v is None else repr(v) if isinstance(v, float) else v for k, v in row.items()}
        )
    return buf.getvalue()


def export_plan(
    scenario: Scenario, plan: Plan, fmt: str, out_dir: str | Path, stem: str | None = None
) -> list[Path]:
    """Write the plan in ``fmt`` (:data:`FORMATS`) to ``out_dir`` as ``stem`` + suffix
    (default: the scenario's name and the method); returns the files written. Nothing is
    written when the format or the scenario is refused."""
    if fmt not in FORMATS:
        raise FeintError("--format", f"must be one of {', '.join(FORMATS)}, got {fmt!r}")
    text = {
        "geojson": lambda: json.dumps(to_geojson(scenario, plan), indent=1) + "\n",
        "kml": lambda: to_kml(scenario, plan),
        "csv": lambda: to_csv(scenario, plan),
    }[fmt]()
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise FeintError("-o", f"{out} is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{stem or f'{scenario.name}-{plan.method}'}{FORMATS[fmt]}"
    write_text_atomic(path, text)
    return [path]


def read_kml_points(text: str) -> list[dict[str, Any]]:
    """The waypoint Placemarks of a KML export: lon, lat and their ExtendedData."""
    root = ET.fromstring(text)
    out: list[dict[str, Any]] = []
    for pm in root.iter(f"{{{KML_NS}}}Placemark"):
        pt = pm.find(f"{{{KML_NS}}}Point/{{{KML_NS}}}coordinates")
        if pt is None or pt.text is None:
            continue
        lon, lat, _ = (float(v) for v in pt.text.split(","))
        row: dict[str, Any] = {"lon": lon, "lat": lat}
        for d in pm.iter(f"{{{KML_NS}}}Data"):
            row[str(d.get("name"))] = d.findtext(f"{{{KML_NS}}}value")
        out.append(row)
    return out


__all__: Sequence[str] = [
    "CSV_COLUMNS",
    "FORMATS",
    "TimedPoint",
    "export_plan",
    "read_geojson",
    "read_kml_points",
    "timed_points",
    "to_csv",
    "to_geojson",
    "to_kml",
]
