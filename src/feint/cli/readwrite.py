"""``feint export`` and ``feint import osm``: files in and out."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from feint.cli import FlagGroup
from feint.cli._common import err
from feint.core.errors import FeintError
from feint.core.params import flag_of
from feint.readwrite.formats import ALTITUDE_M, DEFAULT_VEHICLE, FORMATS, STACK_M, VEHICLES
from feint.readwrite.osm.options import ImportOptions


@click.command("export")
@click.argument("scenario")
@click.argument("plan_file", metavar="PLAN", type=click.Path(dir_okay=False))
@click.option(
    "--format",
    "fmt",
    type=click.Choice(list(FORMATS)),
    required=True,
    help="QGroundControl .plan or MAVLink WPL 110 (one per agent), GeoJSON, KML (these four "
    "need the scenario's origin), or CSV.",
)
@click.option(
    "--altitude",
    type=float,
    default=None,
    help=f"Cruise, m (each agent's own: its type's, else the scenario's altitude, else "
    f"{ALTITUDE_M:g}).",
)
@click.option(
    "--stack",
    type=float,
    default=None,
    help=f"Added per agent index, m (the scenario's, else {STACK_M:g}).",
)
@click.option(
    "--vehicle",
    type=click.Choice(list(VEHICLES)),
    default=None,
    help="The vehicle type (qgc's vehicleType: a multirotor holds at waypoints; geojson, kml "
    "record it); default each agent's own (a dubins vehicle is a fixed wing), else "
    f"{DEFAULT_VEHICLE}.",
)
@click.option(
    "-o",
    "--output",
    "out_dir",
    type=click.Path(file_okay=False),
    default=".",
    help="The folder to write in.",
)
def export_cmd(
    scenario: str,
    plan_file: str,
    fmt: str,
    altitude: float | None,
    stack: float | None,
    vehicle: str | None,
    out_dir: str,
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
        sc, p, fmt, out_dir, stem=stem, altitude=altitude, stack=stack, vehicle=vehicle
    )
    for path in written:
        err.print(f"wrote {path}")


def _shown(default: Any) -> str:
    """A default as the command line writes it."""
    if isinstance(default, (frozenset, set, tuple)):
        return ",".join(sorted(str(d) for d in default))
    return f"{default:g}" if isinstance(default, float) else str(default)


def import_options(command: Callable[..., Any]) -> Callable[..., Any]:
    """The options of :class:`~feint.readwrite.osm.options.ImportOptions`, each from its field:
    flag, help and default from the field's metadata and default (written nowhere else), the
    type from its annotation. An option not given is passed as None (or no values), so that the
    options' own default applies."""
    for f in reversed(dataclasses.fields(ImportOptions)):
        meta, kind = f.metadata, str(f.type)
        required = f.default is dataclasses.MISSING
        empty = required or f.default is None or f.default is False or f.default == ()
        default = "" if empty else f" [default: {_shown(f.default)}]"
        settings: dict[str, Any] = {"help": meta["help"] + default, "required": required}
        if kind == "bool":
            settings |= {"is_flag": True, "default": f.default}
        else:
            base = kind.removesuffix(" | None")
            settings["type"] = {"int": int, "float": float}.get(base, str)
            settings["default"] = None
        for key in ("metavar", "nargs", "multiple"):
            if key in meta:
                settings[key] = meta[key]
        flag = meta.get("flag", flag_of(f.name))
        command = click.option(flag, f.name, **settings)(command)
    return command


@click.group("import", cls=FlagGroup)
def import_group() -> None:
    """Make a scenario from outside data."""


@import_group.command("osm")
@click.argument("path", metavar="FILE", type=click.Path(dir_okay=False))
@import_options
@click.option(
    "-o",
    "--output",
    "out",
    required=True,
    type=click.Path(dir_okay=False),
    help="The scenario file to write.",
)
def import_osm_cmd(path: str, out: str, **options: Any) -> None:
    """A scenario from an OpenStreetMap extract (.osm.pbf or .osm): drivable streets as E1
    edges of similar length, the reference as the convoy's shortest route over military
    streets, K deception routes as alternatives between the same ends."""
    from feint.core.scenario import write_scenario
    from feint.readwrite.osm.importer import import_osm

    imported = import_osm(path, ImportOptions.from_text(options))
    try:
        write_scenario(imported.scenario, out, imported.header)
    except OSError as exc:
        raise FeintError("out", f"cannot write {out}: {exc.strerror}") from None
    err.print(f"{imported.summary()}; wrote {out}")
