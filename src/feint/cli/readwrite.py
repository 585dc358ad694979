"""``feint export`` and ``feint import osm``: files in and out."""

from __future__ import annotations

from pathlib import Path

import click

from feint.cli._common import err
from feint.core.errors import FeintError


@click.command("export")
@click.argument("scenario")
@click.argument("plan_file", metavar="PLAN", type=click.Path(dir_okay=False))
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["qgc", "wpl", "geojson", "kml", "csv"]),
    required=True,
    help="QGroundControl .plan or MAVLink WPL 110 (one per agent), GeoJSON, KML (these four "
    "need the scenario's origin), or CSV.",
)
@click.option(
    "--altitude", type=float, default=None, help="Cruise, m (the scenario's altitude, else 50)."
)
@click.option(
    "--stack", type=float, default=None, help="Added per agent index, m (the scenario's, else 10)."
)
@click.option(
    "--vehicle",
    type=click.Choice(["multirotor", "fixed-wing"]),
    default="multirotor",
    show_default=True,
    help="qgc: the vehicle type (a multirotor holds at waypoints).",
)
@click.option("-o", "--output", "out", type=click.Path(file_okay=False), default=".")
def export_cmd(
    scenario: str,
    plan_file: str,
    fmt: str,
    altitude: float | None,
    stack: float | None,
    vehicle: str,
    out: str,
) -> None:
    """Write PLAN of SCENARIO as autopilot missions (qgc, wpl: one file per agent) or as
    GeoJSON, KML or CSV in the folder -o (default: here). The plan is checked first: an invalid
    plan is not exported."""
    from feint.core.plan import read_plan
    from feint.core.scenario import load_scenario
    from feint.readwrite.export import export_plan

    sc = load_scenario(scenario)
    p = read_plan(plan_file)
    stem = Path(plan_file).stem
    written = export_plan(
        sc, p, fmt, out, stem=stem, altitude=altitude, stack=stack, vehicle=vehicle
    )
    for path in written:
        err.print(f"wrote {path}")


@click.group("import")
def import_group() -> None:
    """Make a scenario from outside data."""


@import_group.command("osm")
@click.argument("file", type=click.Path(dir_okay=False))
@click.option(
    "--reference",
    nargs=2,
    required=True,
    metavar="FROM TO",
    help="The convoy's start and end: LAT,LON or an OSM node id each.",
)
@click.option("--deception", type=int, default=2, show_default=True, help="K deception routes.")
@click.option(
    "--area",
    "areas",
    multiple=True,
    metavar="NAME:LAT,LON:LOITER",
    help="An area of interest (repeatable), snapped to the nearest street node.",
)
@click.option("--bbox", default=None, metavar="W,S,E,N", help="Keep the streets inside, degrees.")
@click.option("--edge-length", type=float, default=100.0, show_default=True, help="E1 edges, m.")
@click.option("--merge", type=float, default=None, help="Merge crossings closer than this, m.")
@click.option(
    "--military",
    default=None,
    metavar="CLASSES",
    help="Comma-separated highway classes of Em (default motorway, trunk, primary, secondary "
    "and their links).",
)
@click.option("--oneway", is_flag=True, help="The convoy drives one-way streets one way only.")
@click.option("--detour", type=float, default=2.0, show_default=True, help="Longest decoy ÷ p_r.")
@click.option(
    "--overlap", type=float, default=0.3, show_default=True, help="Decoy share near earlier."
)
@click.option("--corridor", type=float, default=None, help="Near: within this, m (edge/2).")
@click.option("--snap", type=float, default=250.0, show_default=True, help="Farthest snap, m.")
@click.option("--name", default=None, help="Scenario name (default: from FILE).")
@click.option("--agents", type=int, default=2, show_default=True)
@click.option("--speed", type=float, default=13.5, show_default=True, help="m/s.")
@click.option("--endurance", type=float, default=1800.0, show_default=True, help="T_max, s.")
@click.option("--spacing", type=float, default=0.0, show_default=True, help="ΔT, s.")
@click.option("--adjacency-radius", type=float, default=None, help="r_min, m (2.5 × edge).")
@click.option("-o", "--output", "out", required=True, type=click.Path(dir_okay=False))
def import_osm_cmd(
    file: str,
    reference: tuple[str, str],
    deception: int,
    areas: tuple[str, ...],
    bbox: str | None,
    edge_length: float,
    merge: float | None,
    military: str | None,
    oneway: bool,
    detour: float,
    overlap: float,
    corridor: float | None,
    snap: float,
    name: str | None,
    agents: int,
    speed: float,
    endurance: float,
    spacing: float,
    adjacency_radius: float | None,
    out: str,
) -> None:
    """A scenario from an OpenStreetMap extract (.osm.pbf or .osm): drivable streets as E1
    edges of similar length, the reference as the convoy's shortest route over military
    streets, K deception routes as alternatives between the same ends."""
    from feint.core.scenario import write_scenario
    from feint.readwrite.osm import MILITARY, import_osm, parse_bbox

    classes = MILITARY if military is None else {c.strip() for c in military.split(",") if c}
    imp = import_osm(
        file,
        reference,
        deception=deception,
        areas=areas,
        bbox=None if bbox is None else parse_bbox(bbox),
        edge_length=edge_length,
        merge=merge,
        military=classes,
        oneway=oneway,
        detour=detour,
        overlap=overlap,
        corridor=corridor,
        snap=snap,
        name=name,
        agents=agents,
        speed=speed,
        endurance=endurance,
        spacing=spacing,
        adjacency_radius=adjacency_radius,
    )
    try:
        write_scenario(imp.scenario, out, imp.header)
    except OSError as exc:
        raise FeintError("--output", f"cannot write {out}: {exc.strerror}") from None
    lo, mid, hi = imp.edge_lengths
    err.print(
        f"{imp.osm_nodes} street nodes of OSM ({imp.merged} merged into crossings) -> "
        f"{len(imp.scenario.nodes)} nodes; E1 edges {lo:.0f}/{mid:.0f}/{hi:.0f} m "
        f"(min/median/max); {imp.scenario.description}; wrote {out}"
    )
