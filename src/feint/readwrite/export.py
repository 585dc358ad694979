"""Plans out of feint: autopilot missions (QGroundControl ``.plan``, MAVLink WPL 110) and
GeoJSON, KML and CSV of the timed waypoints (docs/formats.md §7).

Every export is of a checked plan and its scenario: each agent's waypoints with their node,
local metres, arrival and departure times (seconds from launch) and, for a scenario with an
``origin``, longitude and latitude on WGS84 (:mod:`feint.core.geo`). GeoJSON and KML need the
origin; CSV carries the local metres always and the coordinates when there is one.
:func:`read_geojson` reads a GeoJSON export back to timed waypoints, so that a web map's file
can be checked against the plan it came from.

The missions are one file per agent, of MAVLink common-set commands (:func:`mission_items`):
home, the planned speed, a launch delay when the plan spaces the launch, take-off, a waypoint
per node with the plan's wait as its hold time — a loiter-time item at an area of interest —
and a landing at the target. pymavlink writes and reads the WPL files.
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from feint.core._io import write_text_atomic
from feint.core.errors import FeintError
from feint.core.geo import LocalFrame, frame_of
from feint.core.plan import Plan
from feint.core.scenario import Scenario
from feint.readwrite.formats import (
    ALTITUDE_M,
    DEFAULT_VEHICLE,
    FORMATS,
    PER_AGENT,
    STACK_M,
    VEHICLES,
)

_SAFE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")

# MAVLink common message set: MAV_CMD and MAV_FRAME values (pymavlink's dialect has them; the
# numbers are the standard's, kept here so that the JSON writer needs no MAVLink import)
MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_LOITER_TIME = 19
MAV_CMD_NAV_LAND = 21
MAV_CMD_NAV_TAKEOFF = 22
MAV_CMD_NAV_DELAY = 93
MAV_CMD_DO_CHANGE_SPEED = 178
MAV_FRAME_GLOBAL = 0
MAV_FRAME_MISSION = 2
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3


@dataclass(frozen=True)
class MissionItem:
    """One MAVLink mission item: command, frame, param1–4, latitude, longitude, altitude."""

    command: int
    frame: int
    params: tuple[float, float, float, float]
    lat: float
    lon: float
    alt: float


def cruise_altitude(
    scenario: Scenario, agent: int, altitude: float | None = None, stack: float | None = None
) -> float:
    """Agent ``agent``'s cruise altitude above home (m): ``altitude`` (else the agent's own:
    its type's ``cruise``, else the scenario's ``altitude.cruise`` for it, else
    :data:`ALTITUDE_M`) plus ``agent`` × ``stack`` (else the scenario's ``altitude.stack``,
    else :data:`STACK_M`).

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> cruise_altitude(load_scenario("toy-game"), 2)
    70.0
    >>> cruise_altitude(load_scenario("toy-game"), 2, altitude=30.0, stack=0.0)
    30.0
    """
    own = scenario.altitude
    if altitude is None:
        given = scenario.cruise_of(min(agent, len(scenario.agents) - 1))
        altitude = given if given is not None else ALTITUDE_M
    if stack is None:
        stack = own.stack if own else STACK_M
    return altitude + agent * stack


def vehicle_type(scenario: Scenario, agent: int, vehicle: str | None = None) -> str:
    """The QGroundControl vehicle type (:data:`VEHICLES`) of agent ``agent``'s mission:
    ``vehicle``, else the agent's own vehicle (``Scenario.vehicle_of``: a ``dubins`` vehicle
    is a fixed wing), else :data:`DEFAULT_VEHICLE`."""
    if vehicle is not None:
        return vehicle
    own = scenario.vehicle_of(min(agent, len(scenario.agents) - 1))
    return "fixed-wing" if own is not None and own.model == "dubins" else DEFAULT_VEHICLE


def agent_profile(
    scenario: Scenario,
    agent: int,
    altitude: float | None = None,
    stack: float | None = None,
    vehicle: str | None = None,
) -> dict[str, Any]:
    """What the map exports (GeoJSON, KML) say of agent ``agent``, as its mission flies: its
    ``type`` (the agent type's name, None for the unnamed type of a one-type file), its
    ``vehicle`` type (:func:`vehicle_type`) and its cruise ``altitude`` above its launch site
    (:func:`cruise_altitude`).

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> agent_profile(load_scenario("mixed-fleet"), 0)
    {'type': 'wing', 'vehicle': 'fixed-wing', 'altitude': 120.0}
    """
    own = scenario.agents[min(agent, len(scenario.agents) - 1)]
    return {
        "type": own.kind,
        "vehicle": vehicle_type(scenario, agent, vehicle),
        "altitude": cruise_altitude(scenario, agent, altitude, stack),
    }


def mission_items(
    scenario: Scenario,
    plan: Plan,
    agent: int,
    frame: LocalFrame,
    altitude: float | None = None,
    stack: float | None = None,
) -> list[MissionItem]:
    """Agent ``agent``'s mission, home first: home at its launch site; DO_CHANGE_SPEED to the
    agent's speed; NAV_DELAY by the launch delay (if any); NAV_TAKEOFF to its altitude
    (:func:`cruise_altitude`); per later node NAV_WAYPOINT with the plan's wait as
    hold time, NAV_LOITER_TIME where the node is an area of interest with a wait; NAV_LAND at
    its recovery site. An agent that does not fly (its walk one waypoint, at a site that is
    its launch and its recovery) has home only."""
    ag = plan.agents[agent]
    speed = _speed(scenario, agent)
    alt = cruise_altitude(scenario, agent, altitude, stack)
    areas = {a.node for a in scenario.areas_of_interest}
    wps = ag.waypoints
    if not wps:
        return []
    lons, lats = frame.to_lonlat([w.x for w in wps], [w.y for w in wps])
    first = wps[0]
    home = _item(MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL, (0, 0, 0, 0), lats[0], lons[0])
    if len(wps) == 1:  # an agent whose walk is its launch site, which is its recovery site
        return [home]
    items = [home, _item(MAV_CMD_DO_CHANGE_SPEED, MAV_FRAME_MISSION, (1, speed, -1, 0))]
    if first.depart > 1e-9:
        items.append(_item(MAV_CMD_NAV_DELAY, MAV_FRAME_MISSION, (first.depart, -1, -1, -1)))
    items.append(
        _item(
            MAV_CMD_NAV_TAKEOFF, MAV_FRAME_GLOBAL_RELATIVE_ALT, (0, 0, 0, 0), lats[0], lons[0], alt
        )
    )
    for k in range(1, len(wps)):
        w = wps[k]
        if k == len(wps) - 1:
            cmd, hold = MAV_CMD_NAV_LAND, 0.0
        elif w.node in areas and w.wait > 0:
            cmd, hold = MAV_CMD_NAV_LOITER_TIME, w.wait
        else:
            cmd, hold = MAV_CMD_NAV_WAYPOINT, w.wait
        z = 0.0 if cmd == MAV_CMD_NAV_LAND else alt
        items.append(
            _item(cmd, MAV_FRAME_GLOBAL_RELATIVE_ALT, (hold, 0, 0, 0), lats[k], lons[k], z)
        )
    return items


def _speed(scenario: Scenario, agent: int) -> float:
    """The speed of the plan's agent ``agent``: the fleet's agent at that position, as the
    checker matches them."""
    return scenario.agents[min(agent, len(scenario.agents) - 1)].speed


def _item(
    command: int,
    frame: int,
    params: tuple[float, float, float, float],
    lat: float = 0.0,
    lon: float = 0.0,
    alt: float = 0.0,
) -> MissionItem:
    """A mission item with every number a Python float (NumPy scalars would not serialise)."""
    p1, p2, p3, p4 = (float(v) for v in params)
    return MissionItem(command, frame, (p1, p2, p3, p4), float(lat), float(lon), float(alt))


def to_qgc(
    scenario: Scenario,
    plan: Plan,
    agent: int,
    altitude: float | None = None,
    stack: float | None = None,
    vehicle: str | None = None,
) -> dict[str, Any]:
    """Agent ``agent``'s QGroundControl ``.plan`` (JSON, mission version 2): the items of
    :func:`mission_items` after home as SimpleItems, home as the planned home position; ArduPilot
    firmware type, the vehicle type (:func:`vehicle_type`: ``vehicle``, else the agent's own),
    the agent's speed as cruise speed."""
    frame = frame_of(scenario, "autopilot missions")
    items = mission_items(scenario, plan, agent, frame, altitude, stack)
    speed = _speed(scenario, agent)
    home = items[0]
    simple = [
        {
            "type": "SimpleItem",
            "autoContinue": True,
            "command": it.command,
            "doJumpId": k + 1,
            "frame": it.frame,
            "params": [*it.params, it.lat, it.lon, it.alt],
            "AMSLAltAboveTerrain": None,
            "Altitude": it.alt,
            "AltitudeMode": 1,
        }
        for k, it in enumerate(items[1:])
    ]
    return {
        "fileType": "Plan",
        "version": 1,
        "groundStation": "QGroundControl",
        "mission": {
            "version": 2,
            "firmwareType": 3,  # MAV_AUTOPILOT_ARDUPILOTMEGA
            "vehicleType": VEHICLES[vehicle_type(scenario, agent, vehicle)],
            "cruiseSpeed": speed,
            "hoverSpeed": speed,
            "plannedHomePosition": [home.lat, home.lon, 0.0],
            "items": simple,
        },
        "geoFence": {"circles": [], "polygons": [], "version": 2},
        "rallyPoints": {"points": [], "version": 2},
    }


def to_wpl(
    scenario: Scenario,
    plan: Plan,
    agent: int,
    altitude: float | None = None,
    stack: float | None = None,
) -> str:
    """Agent ``agent``'s mission as MAVLink WPL 110 text, written by pymavlink's loader."""
    from pymavlink import mavutil, mavwp

    frame = frame_of(scenario, "autopilot missions")
    loader = mavwp.MAVWPLoader()
    for seq, it in enumerate(mission_items(scenario, plan, agent, frame, altitude, stack)):
        loader.add(
            mavutil.mavlink.MAVLink_mission_item_message(
                0,
                0,
                seq,
                it.frame,
                it.command,
                1 if seq == 0 else 0,
                1,
                *it.params,
                it.lat,
                it.lon,
                it.alt,
            )
        )
    with tempfile.TemporaryDirectory(prefix="feint-wpl-") as tmp:
        path = Path(tmp) / "mission.waypoints"
        loader.save(str(path))
        return path.read_text(encoding="utf-8")


def read_wpl(path: str | Path) -> list[MissionItem]:
    """A WPL 110 file's items, read by pymavlink."""
    from pymavlink import mavwp

    loader = mavwp.MAVWPLoader()
    loader.load(str(path))
    return [
        MissionItem(
            int(w.command), int(w.frame), (w.param1, w.param2, w.param3, w.param4), w.x, w.y, w.z
        )
        for w in (loader.wp(i) for i in range(loader.count()))
    ]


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


def to_geojson(
    scenario: Scenario,
    plan: Plan,
    altitude: float | None = None,
    stack: float | None = None,
    vehicle: str | None = None,
) -> dict[str, Any]:
    """A FeatureCollection: per agent a LineString of its walk with ``agent`` and its
    :func:`agent_profile` (type, vehicle, cruise altitude) as properties, and a Point per
    waypoint with ``agent``, ``index``, ``node``, ``arrive`` and ``depart`` (seconds)."""
    frame = frame_of(scenario, "GeoJSON coordinates")
    points = timed_points(scenario, plan, frame)
    features: list[dict[str, Any]] = []
    for k, ag in enumerate(plan.agents):
        mine = [p for p in points if p.agent == ag.name]
        features.append(
            {
                "type": "Feature",
                "geometry": {"type": "LineString", "coordinates": [[p.lon, p.lat] for p in mine]},
                "properties": {"kind": "path", "agent": ag.name}
                | agent_profile(scenario, k, altitude, stack, vehicle),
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


def to_kml(
    scenario: Scenario,
    plan: Plan,
    altitude: float | None = None,
    stack: float | None = None,
    vehicle: str | None = None,
) -> str:
    """KML 2.2: a Folder per agent whose ExtendedData holds its :func:`agent_profile` (type,
    vehicle, cruise altitude), with its walk as a LineString at its cruise altitude (relative to
    the ground; launch and recovery on it) and a Placemark per waypoint whose ExtendedData holds
    ``node``, ``arrive`` and ``depart`` (seconds)."""
    frame = frame_of(scenario, "KML coordinates")
    points = timed_points(scenario, plan, frame)
    ET.register_namespace("", KML_NS)
    kml = ET.Element(f"{{{KML_NS}}}kml")
    doc = ET.SubElement(kml, f"{{{KML_NS}}}Document")
    ET.SubElement(doc, f"{{{KML_NS}}}name").text = f"{scenario.name}: {plan.method}"
    for k, ag in enumerate(plan.agents):
        mine = [p for p in points if p.agent == ag.name]
        profile = agent_profile(scenario, k, altitude, stack, vehicle)
        folder = ET.SubElement(doc, f"{{{KML_NS}}}Folder")
        ET.SubElement(folder, f"{{{KML_NS}}}name").text = ag.name
        _kml_data(folder, {key: "" if v is None else v for key, v in profile.items()})
        path = ET.SubElement(folder, f"{{{KML_NS}}}Placemark")
        ET.SubElement(path, f"{{{KML_NS}}}name").text = f"{ag.name} path"
        line = ET.SubElement(path, f"{{{KML_NS}}}LineString")
        ET.SubElement(line, f"{{{KML_NS}}}altitudeMode").text = "relativeToGround"
        z = [0.0 if j in (0, len(mine) - 1) else profile["altitude"] for j in range(len(mine))]
        ET.SubElement(line, f"{{{KML_NS}}}coordinates").text = " ".join(
            f"{p.lon!r},{p.lat!r},{h!r}" for p, h in zip(mine, z, strict=True)
        )
        for p in mine:
            pm = ET.SubElement(folder, f"{{{KML_NS}}}Placemark")
            ET.SubElement(pm, f"{{{KML_NS}}}name").text = f"{p.index}: {p.node}"
            _kml_data(pm, {"node": p.node, "arrive": p.arrive, "depart": p.depart})
            pt = ET.SubElement(pm, f"{{{KML_NS}}}Point")
            ET.SubElement(pt, f"{{{KML_NS}}}coordinates").text = f"{p.lon!r},{p.lat!r},0"
    ET.indent(kml)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(kml, encoding="unicode") + "\n"


def _kml_data(parent: ET.Element, values: dict[str, Any]) -> None:
    """An ExtendedData element of ``parent``: one Data per value (floats in full)."""
    ext = ET.SubElement(parent, f"{{{KML_NS}}}ExtendedData")
    for key, value in values.items():
        d = ET.SubElement(ext, f"{{{KML_NS}}}Data", name=key)
        ET.SubElement(d, f"{{{KML_NS}}}value").text = (
            value if isinstance(value, str) else repr(value)
        )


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
    scenario: Scenario,
    plan: Plan,
    fmt: str,
    out_dir: str | Path,
    stem: str | None = None,
    altitude: float | None = None,
    stack: float | None = None,
    vehicle: str | None = None,
) -> list[Path]:
    """Write the checked plan in ``fmt`` (:data:`FORMATS`) to ``out_dir`` as ``stem`` + suffix,
    or ``stem-<agent>`` + suffix for the per-agent missions (default stem: the scenario's name
    and the method); returns the files written. Every file is made before any is written, so a
    refusal (an invalid plan, no origin, a bad option or agent name) writes nothing."""
    from feint.evaluation.check import require_plan_of

    if fmt not in FORMATS:
        raise FeintError("fmt", f"must be one of {', '.join(FORMATS)}, got {fmt!r}")
    if altitude is not None and not (math.isfinite(altitude) and altitude > 0):
        raise FeintError("altitude", f"must be a finite number > 0, got {altitude!r}")
    if stack is not None and not (math.isfinite(stack) and stack >= 0):
        raise FeintError("stack", f"must be a finite number >= 0, got {stack!r}")
    if vehicle is not None and vehicle not in VEHICLES:
        raise FeintError("vehicle", f"must be one of {', '.join(VEHICLES)}, got {vehicle!r}")
    require_plan_of(scenario, plan, valid=True, doing="nothing exported")
    names = [a.name for a in plan.agents]
    if fmt in PER_AGENT:
        bad = [n for n in names if not _SAFE_NAME.match(n)]
        if bad or len(set(names)) != len(names):
            raise FeintError(
                "agents", f"names must be distinct and safe as file names, got {names!r}"
            )
        if any(not a.waypoints for a in plan.agents):
            raise FeintError("agents", "an agent without waypoints has no mission")
    stem = stem or f"{scenario.name}-{plan.method}"
    texts: dict[str, str] = {}
    if fmt == "qgc":
        for k, name in enumerate(names):
            qgc = to_qgc(scenario, plan, k, altitude, stack, vehicle)
            texts[f"{stem}-{name}"] = json.dumps(qgc, indent=1, allow_nan=False) + "\n"
    elif fmt == "wpl":
        for k, name in enumerate(names):
            texts[f"{stem}-{name}"] = to_wpl(scenario, plan, k, altitude, stack)
    else:
        profile = (altitude, stack, vehicle)
        texts[stem] = {
            "geojson": lambda: json.dumps(to_geojson(scenario, plan, *profile), indent=1) + "\n",
            "kml": lambda: to_kml(scenario, plan, *profile),
            "csv": lambda: to_csv(scenario, plan),
        }[fmt]()
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise FeintError("out_dir", f"{out} is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, text in texts.items():
        path = out / f"{name}{FORMATS[fmt]}"
        write_text_atomic(path, text)
        written.append(path)
    return written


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
    "ALTITUDE_M",
    "CSV_COLUMNS",
    "DEFAULT_VEHICLE",
    "FORMATS",
    "PER_AGENT",
    "STACK_M",
    "VEHICLES",
    "MissionItem",
    "TimedPoint",
    "agent_profile",
    "export_plan",
    "mission_items",
    "read_geojson",
    "read_kml_points",
    "read_wpl",
    "timed_points",
    "to_csv",
    "to_geojson",
    "to_kml",
    "to_qgc",
    "to_wpl",
    "vehicle_type",
]
