"""What the exports are (:mod:`feint.readwrite.export`): the formats and their file suffixes,
the vehicle types and the default altitudes. Nothing is imported here, so that the command line
offers them without loading the writers."""

from __future__ import annotations

#: The formats :func:`~feint.readwrite.export.export_plan` writes, with their file suffixes.
FORMATS = {
    "qgc": ".plan",
    "wpl": ".waypoints",
    "geojson": ".geojson",
    "kml": ".kml",
    "csv": ".csv",
}
#: The formats written one file per agent.
PER_AGENT = ("qgc", "wpl")
#: Cruise altitude above the home position (m) by default, and the vertical separation added per
#: agent index: the missions do not enforce the plan's timings between waypoints (only its
#: holds), so agents are stacked by default.
ALTITUDE_M = 50.0
STACK_M = 10.0
#: QGroundControl's vehicle types (MAV_TYPE): a multirotor honours a waypoint's hold time, which
#: ArduPilot's fixed-wing firmware ignores.
VEHICLES = {"multirotor": 2, "fixed-wing": 1}
#: The vehicle type of a mission by default.
DEFAULT_VEHICLE = "multirotor"

__all__ = ["ALTITUDE_M", "DEFAULT_VEHICLE", "FORMATS", "PER_AGENT", "STACK_M", "VEHICLES"]
