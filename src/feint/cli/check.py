"""``feint check``, ``feint compare`` and ``feint fly``: what a plan is worth."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from feint.cli._common import err
from feint.core.errors import EXIT_OK, EXIT_VIOLATIONS


@click.command("check")
@click.argument("scenario")
@click.argument("plan_file", metavar="PLAN")
@click.option(
    "--agents",
    "agent_count",  # (not "agents": an error at the scenario's field is not this flag's)
    type=int,
    default=None,
    help="Override agents.count (for a plan made with plan --agents N).",
)
def check_cmd(scenario: str, plan_file: str, agent_count: int | None) -> None:
    """Validate PLAN against SCENARIO (docs/formats.md §2); list each violation. Exit 0 valid,
    1 not.

    A plan may fly fewer agents than the scenario's fleet, not more: check a plan made with
    ``feint plan --agents N`` with ``--agents N`` too.
    """
    from feint.core.plan import read_plan
    from feint.core.scenario import load_scenario
    from feint.evaluation.check import check_plan

    sc = load_scenario(scenario)
    if agent_count is not None:
        sc = sc.with_agent_count(agent_count)
    report = check_plan(sc, read_plan(plan_file))
    for line in report.lines():
        click.echo(line)
    click.echo(report.summary(), err=True)
    sys.exit(EXIT_OK if report.valid else EXIT_VIOLATIONS)


@click.command("compare")
@click.argument("scenario")
@click.argument("plans", nargs=-1, required=True, metavar="PLAN...")
@click.option("--csv", "as_csv", is_flag=True, help="CSV on stdout.")
@click.option("--markdown", "as_md", is_flag=True, help="Markdown on stdout.")
def compare_cmd(scenario: str, plans: tuple[str, ...], as_csv: bool, as_md: bool) -> None:
    """Compare plans of SCENARIO: method, status, objective, bound/gap, airborne time, cost,
    correlation, spacing margin, wall time and validity."""
    from feint.core.plan import read_plan
    from feint.core.scenario import load_scenario
    from feint.evaluation.compare import compare_plans

    sc = load_scenario(scenario)
    report = compare_plans(sc, [read_plan(f) for f in plans], [Path(f).name for f in plans])
    if as_csv:
        click.echo(report.to_csv(), nl=False)
    elif as_md:
        click.echo(report.to_markdown())
    else:
        click.echo(report.to_text())


def _wind(ctx: click.Context, param: click.Parameter, value: str) -> tuple[float, float]:
    """``EAST,NORTH`` in m/s as a pair of numbers."""
    try:
        we, wn = (float(v) for v in value.split(","))
    except ValueError:
        raise click.BadParameter(f"expected EAST,NORTH in m/s, got {value!r}") from None
    return we, wn


@click.command("fly")
@click.argument("scenario")
@click.argument("plan_file", metavar="PLAN", type=click.Path(dir_okay=False))
@click.option(
    "--model",
    type=click.Choice(["point-mass", "dubins"]),
    default=None,
    help="For every agent; default each agent's vehicle model, else point-mass.",
)
@click.option(
    "--turn-rate", type=float, default=None, help="Limit, deg/s (each agent's vehicle's, else 90)."
)
@click.option(
    "--accept",
    type=float,
    default=None,
    help="Waypoint radius, m (each agent's vehicle's, else 1).",
)
@click.option(
    "--wind", default="0,0", show_default=True, callback=_wind, help="Wind east,north in m/s."
)
@click.option("--json", "as_json", is_flag=True)
@click.option(
    "--plot",
    "plot_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="Also draw planned against flown to this image (png, svg or pdf).",
)
@click.pass_context
def fly_cmd(
    ctx: click.Context,
    /,
    scenario: str,
    plan_file: str,
    model: str | None,
    turn_rate: float | None,
    accept: float | None,
    wind: tuple[float, float],
    as_json: bool,
    plot_file: str | None,
) -> None:
    """The flight check of thesis §4.2: fly PLAN's waypoints with a kinematic vehicle and say
    whether the endurance and ΔT spacing hold on the flown timing (exit 0) or not (exit 1)."""
    from feint.core.plan import read_plan
    from feint.core.scenario import load_scenario
    from feint.evaluation.fly import fly_plan, vehicle_for

    sc = load_scenario(scenario)
    plan = read_plan(plan_file)
    # each agent's own vehicle, with what the command line gives
    vehicles = [
        vehicle_for(sc, model, turn_rate, accept, wind, agent=k)  # type: ignore[arg-type]
        for k in range(len(plan.agents))
    ]
    if plot_file is not None:
        from feint.drawing.figures import image_format

        kind = image_format(plot_file, field="plot_file")  # refused before the flight
    report = fly_plan(sc, plan, vehicles)
    if plot_file is not None:
        from feint.drawing.figures import write_figure
        from feint.drawing.plots import plot_flight

        write_figure(plot_flight(sc, plan, report), plot_file, kind, field="plot_file")
        err.print(f"figure written to {plot_file}")
    if as_json:
        click.echo(report.to_json())
    else:
        for line in report.lines():
            click.echo(line)
    ctx.exit(EXIT_OK if report.holds else EXIT_VIOLATIONS)
