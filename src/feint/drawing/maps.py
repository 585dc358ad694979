"""A map to look at: the scenario and a plan on real coordinates, as an HTML page (folium).

For a scenario with an ``origin`` (docs/formats.md §1) :func:`web_map` lays the streets (E1,
military ones darker), the reference and deception routes, the areas of interest with their
loiter, the launch and recovery sites, and each agent's flight (its waypoints with their times
in tooltips) on OpenStreetMap tiles, as Leaflet layers that can be switched on and off. The
page loads Leaflet and the tiles from the web when it is opened; writing it needs no network.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from feint.core._io import write_text_atomic
from feint.core.errors import FeintError
from feint.core.geo import LocalFrame, frame_of
from feint.core.plan import Plan
from feint.core.scenario import Scenario

#: Agents' colours (matplotlib's tab10, as in :mod:`feint.drawing.plots`).
AGENT_COLOURS = [
    "#1f77b4",
    "#ff7f0e",
    "#2ca02c",
    "#d62728",
    "#9467bd",
    "#8c564b",
    "#e377c2",
    "#7f7f7f",
    "#bcbd22",
    "#17becf",
]


def _latlon(frame: LocalFrame, points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    lon, lat = frame.to_lonlat([p[0] for p in points], [p[1] for p in points])
    return [(float(a), float(o)) for a, o in zip(lat, lon, strict=True)]


def web_map(scenario: Scenario, plan: Plan | None = None) -> Any:
    """A ``folium.Map`` of the scenario and, if given, the plan's flights."""
    import folium

    frame = frame_of(scenario, "maps")
    ids = list(scenario.nodes)
    where = dict(zip(ids, _latlon(frame, [scenario.nodes[n] for n in ids]), strict=True))

    def line(nodes: tuple[str, ...] | list[str]) -> list[tuple[float, float]]:
        return [where[n] for n in nodes]

    lats = [p[0] for p in where.values()]
    lons = [p[1] for p in where.values()]
    m = folium.Map(tiles="OpenStreetMap", control_scale=True)
    m.fit_bounds([(min(lats), min(lons)), (max(lats), max(lons))])

    streets = folium.FeatureGroup(name="streets (E1; military darker)")
    for st in scenario.streets:
        folium.PolyLine(
            line(st.nodes),
            color="#555555" if st.military else "#aaaaaa",
            weight=4 if st.military else 2,
            opacity=0.8,
            tooltip=st.name or None,
        ).add_to(streets)
    streets.add_to(m)
    routes = folium.FeatureGroup(name="routes")
    for k, route in enumerate(scenario.deception_routes):
        folium.PolyLine(
            line(route), color="#17becf", weight=6, opacity=0.6, tooltip=f"deception-{k + 1}"
        ).add_to(routes)
    if scenario.reference_route:
        folium.PolyLine(
            line(scenario.reference_route), color="black", weight=6, tooltip="reference"
        ).add_to(routes)
    routes.add_to(m)
    places = folium.FeatureGroup(name="areas of interest, launch and recovery")
    for a in scenario.areas_of_interest:
        folium.CircleMarker(
            where[a.node],
            radius=8,
            color="#d62728",
            fill=False,
            tooltip=f"area {a.node}: loiter {a.loiter:g} s",
        ).add_to(places)
    for node, label in ((scenario.source, "launch"), (scenario.target, "recovery")):
        folium.Marker(where[node], tooltip=f"{label}: {node}").add_to(places)
    places.add_to(m)
    if plan is not None:
        for k, agent in enumerate(plan.agents):
            colour = AGENT_COLOURS[k % len(AGENT_COLOURS)]
            group = folium.FeatureGroup(name=f"{agent.name} ({plan.method})")
            pts = _latlon(frame, [(w.x, w.y) for w in agent.waypoints])
            if pts:
                folium.PolyLine(pts, color=colour, weight=3, tooltip=agent.name).add_to(group)
            for w, p in zip(agent.waypoints, pts, strict=True):
                folium.CircleMarker(
                    p,
                    radius=3,
                    color=colour,
                    fill=True,
                    tooltip=f"{agent.name} at {w.node}: {w.arrive:.1f}–{w.depart:.1f} s",
                ).add_to(group)
            group.add_to(m)
    folium.LayerControl(collapsed=False).add_to(m)
    return m


def write_map(scenario: Scenario, path: str | Path, plan: Plan | None = None) -> Path:
    """Write :func:`web_map` as one HTML file (atomically); returns the path.

    Raises
    ------
    FeintError
        The scenario has no origin (naming ``origin``), or ``path`` cannot be written.
    """
    if plan is not None:
        from feint.evaluation.check import require_plan_of

        require_plan_of(scenario, plan)
    html = web_map(scenario, plan).get_root().render()
    try:
        write_text_atomic(path, html)
    except OSError as exc:
        raise FeintError("path", f"cannot write {path}: {exc.strerror}") from None
    return Path(path)


__all__ = ["web_map", "write_map"]
