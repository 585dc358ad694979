"""``feint plot`` and ``feint map``."""

from __future__ import annotations

import click

from feint.cli._common import err
from feint.core.errors import FeintError


@click.command("plot")
@click.argument("scenario")
@click.argument("plan_file", metavar="PLAN")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False), help="Figure file.")
@click.option(
    "--windows",
    type=int,
    default=3,
    show_default=True,
    help="Consecutive time windows beside the whole mission.",
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["png", "svg", "pdf"]),
    default=None,
    help="Image format (default: from the file name, else png).",
)
@click.option(
    "--posteriors/--no-posteriors",
    default=True,
    show_default=True,
    help="A panel of the static adversaries' posterior per route (q = 1).",
)
@click.option(
    "--flown",
    is_flag=True,
    help="Draw planned against flown instead: the flight check with the scenario's vehicle "
    "(feint fly gives the options).",
)
def plot_cmd(
    scenario: str,
    plan_file: str,
    output: str,
    windows: int,
    fmt: str | None,
    posteriors: bool,
    flown: bool,
) -> None:
    """Draw PLAN on SCENARIO as thesis Figs 3-11 to 3-13 (and 2-19 for subtours), or with
    --flown each agent's planned legs against its flown track (§4.2)."""
    from pathlib import Path

    from feint.core._io import write_atomic
    from feint.core.plan import read_plan
    from feint.core.scenario import load_scenario
    from feint.drawing.plots import plot_plan
    from feint.evaluation.check import require_plan_of

    if windows < 1:
        raise FeintError("--windows", f"must be >= 1, got {windows!r}")
    sc = load_scenario(scenario)
    p = read_plan(plan_file)
    require_plan_of(sc, p)
    if flown:
        from feint.drawing.plots import plot_flight
        from feint.evaluation.fly import fly_plan, vehicle_for

        fig = plot_flight(sc, p, fly_plan(sc, p, vehicle_for(sc)))
    else:
        cycles = [c for per in p.solver.get("subtours_found", []) for c in per]
        fig = plot_plan(sc, p, windows=windows, cycles=cycles or None, posteriors=posteriors)
    out = Path(output)
    kind = fmt or (out.suffix.lstrip(".").lower() if out.suffix else "png")
    if kind not in ("png", "svg", "pdf"):
        raise FeintError("--format", f"unknown image format {kind!r}")
    write_atomic(out, lambda tmp: fig.savefig(tmp, format=kind, dpi=90))
    err.print(f"figure written to {out}")


@click.command("map")
@click.argument("scenario")
@click.argument("plan_file", metavar="[PLAN]", required=False, type=click.Path(dir_okay=False))
@click.option("-o", "--output", "out", required=True, type=click.Path(dir_okay=False))
def map_cmd(scenario: str, plan_file: str | None, out: str) -> None:
    """An HTML map (folium, OpenStreetMap tiles) of SCENARIO and PLAN's flights, for a scenario
    with an origin."""
    from feint.core.plan import read_plan
    from feint.core.scenario import load_scenario
    from feint.drawing.maps import write_map
    from feint.evaluation.check import require_plan_of

    sc = load_scenario(scenario)
    p = None
    if plan_file is not None:
        p = read_plan(plan_file)
        require_plan_of(sc, p)
    try:
        write_map(sc, out, p)
    except OSError as exc:
        raise FeintError("--output", f"cannot write {out}: {exc.strerror}") from None
    err.print(f"map written to {out}")
