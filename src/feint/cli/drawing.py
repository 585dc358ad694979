"""``feint plot`` and ``feint map``."""

from __future__ import annotations

import click

from feint.cli._common import err
from feint.drawing.figures import IMAGE_FORMATS, image_format, write_figure


@click.command("plot")
@click.argument("scenario")
@click.argument("plan_file", metavar="PLAN")
@click.option(
    "-o", "--output", "path", required=True, type=click.Path(dir_okay=False), help="Figure file."
)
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
    type=click.Choice(IMAGE_FORMATS),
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
    path: str,
    windows: int,
    fmt: str | None,
    posteriors: bool,
    flown: bool,
) -> None:
    """Draw PLAN on SCENARIO as thesis Figs 3-11 to 3-13 (and 2-19 for subtours), or with
    --flown each agent's planned legs against its flown track (§4.2)."""
    kind = image_format(path, fmt)  # refused before anything is loaded or drawn
    from feint.core.plan import read_plan
    from feint.core.scenario import load_scenario
    from feint.drawing.plots import draw_plan

    sc = load_scenario(scenario)
    p = read_plan(plan_file)
    fig = draw_plan(sc, p, windows=windows, posteriors=posteriors, flown=flown)
    err.print(f"figure written to {write_figure(fig, path, kind)}")


@click.command("map")
@click.argument("scenario")
@click.argument("plan_file", metavar="[PLAN]", required=False, type=click.Path(dir_okay=False))
@click.option("-o", "--output", "path", required=True, type=click.Path(dir_okay=False))
def map_cmd(scenario: str, plan_file: str | None, path: str) -> None:
    """An HTML map (folium, OpenStreetMap tiles) of SCENARIO and PLAN's flights, for a scenario
    with an origin."""
    from feint.core.plan import read_plan
    from feint.core.scenario import load_scenario
    from feint.drawing.maps import write_map

    sc = load_scenario(scenario)
    p = None if plan_file is None else read_plan(plan_file)
    err.print(f"map written to {write_map(sc, path, p)}")
