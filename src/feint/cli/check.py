"""``feint check``, ``feint compare`` and ``feint fly``: what a plan is worth."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from feint.cli._common import err
from feint.core.errors import EXIT_OK, EXIT_VIOLATIONS, FeintError


@click.command("check")
@click.argument("scenario")
@click.argument("plan_file", metavar="PLAN")
@click.option(
    "--agents",
    "agents",
    type=int,
    default=None,
    help="Override agents.count (for a plan made with plan --agents N).",
)
def check_cmd(scenario: str, plan_file: str, agents: int | None) -> None:
    """Validate PLAN against SCENARIO (docs/formats.md §2); list each violation. Exit 0 valid,
    1 not.

    A plan may fly fewer agents than the scenario's fleet, not more: check a plan made with
    ``feint plan --agents N`` with ``--agents N`` too.
    """
    from feint.core.plan import read_plan
    from feint.core.scenario import load_scenario
    from feint.evaluation.check import check_plan

    sc = load_scenario(scenario)
    if agents is not None:
        sc = sc.with_agent_count(agents)
    p = read_plan(plan_file)
    report = check_plan(sc, p)
    for v in report.violations:
        click.echo(str(v))
    n = len(report.violations)
    times = ", ".join(f"{t:.1f}" for t in report.airborne)
    margin = (
        "none shared"
        if report.spacing_margin == float("inf")
        else (f"{report.spacing_margin:.2f} s")
    )
    click.echo(
        f"{'valid' if report.valid else 'INVALID'}: {n} violation{'s' * (n != 1)}; "
        f"airborne [{times}] s; spacing margin {margin}",
        err=True,
    )
    sys.exit(EXIT_OK if report.valid else EXIT_VIOLATIONS)


@click.command("compare")
@click.argument("scenario")
@click.argument("plans", nargs=-1, required=True, metavar="PLAN...")
@click.option("--csv", "as_csv", is_flag=True, help="CSV on stdout.")
@click.option("--markdown", "as_md", is_flag=True, help="Markdown on stdout.")
def compare_cmd(scenario: str, plans: tuple[str, ...], as_csv: bool, as_md: bool) -> None:
    """Compare plans of SCENARIO: method, status, objective, bound/gap, airborne time, cost,
    correlation, spacing margin, wall time and validity."""
    from pathlib import Path

    from rich.console import Console
    from rich.table import Table

    from feint.core.plan import read_plan
    from feint.core.scenario import load_scenario
    from feint.evaluation.compare import COLUMNS, compare_plans, markdown_cell, to_csv, to_markdown

    sc = load_scenario(scenario)
    rows = compare_plans(sc, [read_plan(f) for f in plans], [Path(f).name for f in plans])
    if as_csv:
        click.echo(to_csv(rows), nl=False)
    elif as_md:
        click.echo(to_markdown(rows), nl=False)
    else:
        table = Table(title=f"{sc.name}: {len(rows)} plans")
        for c in COLUMNS:
            table.add_column(c)
        for r in rows:
            table.add_row(*(markdown_cell(r[c]) for c in COLUMNS))
        Console(width=200).print(table)


@click.command("fly")
@click.argument("scenario")
@click.argument("plan_file", metavar="PLAN", type=click.Path(dir_okay=False))
@click.option(
    "--model",
    type=click.Choice(["point-mass", "dubins"]),
    default=None,
    help="The scenario's agents.vehicle.model, else point-mass.",
)
@click.option(
    "--turn-rate", type=float, default=None, help="Limit, deg/s (the scenario's, else 90)."
)
@click.option(
    "--accept", type=float, default=None, help="Waypoint radius, m (the scenario's, else 1)."
)
@click.option("--wind", default="0,0", show_default=True, help="Wind east,north in m/s.")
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
    wind: str,
    as_json: bool,
    plot_file: str | None,
) -> None:
    """The flight check of thesis §4.2: fly PLAN's waypoints with a kinematic vehicle and say
    whether the endurance and ΔT spacing hold on the flown timing (exit 0) or not (exit 1)."""
    import json
    import math

    from feint.core.plan import read_plan
    from feint.core.scenario import load_scenario
    from feint.evaluation.fly import fly_plan, vehicle_for

    try:
        we, wn = (float(v) for v in wind.split(","))
    except ValueError:
        raise FeintError("--wind", f"expected EAST,NORTH in m/s, got {wind!r}") from None
    sc = load_scenario(scenario)
    vehicle = vehicle_for(sc, model, turn_rate, accept, (we, wn))  # type: ignore[arg-type]
    plan = read_plan(plan_file)
    kind = None
    if plot_file is not None:
        kind = Path(plot_file).suffix.lstrip(".").lower() or "png"
        if kind not in ("png", "svg", "pdf"):
            raise FeintError("--plot", f"unknown image format {kind!r}")
    report = fly_plan(sc, plan, vehicle)
    if plot_file is not None:
        from feint.core._io import write_atomic
        from feint.drawing.plots import plot_flight

        fig = plot_flight(sc, plan, report)
        try:
            write_atomic(plot_file, lambda tmp: fig.savefig(tmp, format=kind, dpi=90))
        except OSError as exc:
            raise FeintError("--plot", f"cannot write {plot_file}: {exc.strerror}") from None
        err.print(f"figure written to {plot_file}")
    if as_json:
        click.echo(json.dumps(report.to_dict(), indent=2))
    else:
        for a in report.agents:
            click.echo(
                f"{a.name}: cross-track max {a.max_cross_track:.2f} m, mean "
                f"{a.mean_cross_track:.2f} m; arrival slip max {a.max_slip:.2f} s"
                + ("" if a.reached else "; waypoints not reached")
            )
        for g in report.track_gaps:
            if math.isfinite(g.gap):
                click.echo(
                    f"{g.agents[0]}, {g.agents[1]}: flown tracks within {report.separation:g} m "
                    f"at least {g.gap:.2f} s apart (spacing {sc.spacing:g} s)"
                )
        for v in report.violations:
            click.echo(v)
        click.echo("flown plan holds" if report.holds else "flown plan breaks the mission")
    ctx.exit(EXIT_OK if report.holds else EXIT_VIOLATIONS)
