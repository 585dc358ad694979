"""The ``feint`` command line (docs/formats.md §4). Thin: it parses arguments and calls the
same public functions a notebook would; bad input becomes one line on stderr and exit 2."""

from __future__ import annotations

import dataclasses
import functools
import logging
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import click
from click.core import ParameterSource
from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeRemainingColumn,
)

from feint import __version__
from feint.core.errors import (
    EXIT_BAD_INPUT,
    EXIT_INFEASIBLE,
    EXIT_NOT_FOUND,
    EXIT_OK,
    EXIT_VIOLATIONS,
    FeintError,
)
from feint.core.params import cli_fields, flag_of
from feint.core.plan import read_plan, write_plan
from feint.core.result import SolveResult
from feint.core.scenario import Scenario, bundled_scenarios, load_scenario
from feint.evaluation.check import check_plan
from feint.planning.methods import METHODS, get_method, methods
from feint.planning.methods import plan as run_plan
from feint.planning.randomized.paths import RandomizedStats

DEFAULT_SCENARIO = "urban-sample"
_err = Console(stderr=True, highlight=False, soft_wrap=True)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="feint")
@click.option("-v", "--verbose", count=True, help="Log more (-v info, -vv debug).")
def cli(verbose: int) -> None:
    """feint: deceptive collaborative UAV path planning (after Root, MIT 2005)."""
    level = logging.WARNING - 10 * min(verbose, 2)
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")


@contextmanager
def _count_progress(label: str, enabled: bool) -> Iterator[Callable[[int, int], None] | None]:
    """A ``progress(done, total)`` callback drawing a bar of finished items, or None."""
    if not enabled:
        yield None
        return
    with Progress(
        TextColumn(f"[bold]{label}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=_err,
    ) as bar:
        task = bar.add_task(label, total=None)
        yield lambda done, total: bar.update(task, completed=done, total=total)


@contextmanager
def _progress(enabled: bool) -> Iterator[Callable[[float], None] | None]:
    if not enabled:
        yield None
        return
    with Progress(
        TextColumn("[bold]planning"),
        BarColumn(),
        TextColumn("{task.percentage:>3.0f}%"),
        TimeRemainingColumn(),
        console=_err,
        transient=True,
    ) as bar:
        task = bar.add_task("plan", total=1.0)
        yield lambda frac: bar.update(task, completed=frac)


def _summary(scenario: Scenario, result: SolveResult) -> None:
    _err.print(f"[bold]{scenario.name}[/]: method {result.method}, {len(scenario.agents)} agents")
    if result.plan is not None:
        times = ", ".join(f"{a.name} {a.airborne:.1f} s" for a in result.plan.agents)
        _err.print(f"  airborne: {times} (endurance {scenario.agents[0].endurance:g} s)")
        _err.print(f"  correlation: {result.plan.metrics.get('correlation', float('nan')):.4f}")
        if result.method != "randomized" and result.objective is not None:
            bound = f", bound {result.bound:.6g}" if result.bound is not None else ""
            _err.print(
                f"  status: {result.status} ({result.termination}), "
                f"objective {result.objective:.6g}{bound}"
            )
    counts: list[str] = []
    if isinstance(result.stats, RandomizedStats):
        st = result.stats
        counts = [
            f"candidates {st.candidates}",
            f"met_endurance {st.met_endurance}",
            f"met_spacing {st.met_spacing}",
            f"first_feasible {st.first_feasible}",
            f"improvements {st.improvements}",
        ]
    _err.print("  " + ", ".join([*counts, f"wall_s {result.wall_s:.2f}"]))
    if result.message:
        _err.print(f"  {result.message}")


def _click_type(f: dataclasses.Field[Any]) -> dict[str, Any]:
    """click's settings for a params field, from its annotation and metadata."""
    kind = str(f.type)
    if "choices" in f.metadata:
        return {"type": click.Choice(list(f.metadata["choices"]))}
    if kind.startswith("bool"):
        return {"is_flag": True, "default": False}
    if kind.startswith("int"):
        return {"type": int}
    if kind.startswith("float"):
        return {"type": float}
    return {"type": click.Path(dir_okay=False)}


def _method_options(
    command: Callable[..., Any], *, exclude: tuple[str, ...] = ()
) -> Callable[..., Any]:
    """The options of every method's params class (:mod:`feint.core.params`), each once, with the
    methods that take it in its help (but those in ``exclude``)."""
    for name, (f, users) in reversed(cli_fields().items()):
        if name in exclude:
            continue
        default = "" if f.default is None or f.default is False else f" [default: {f.default}]"
        help_text = f"{f.metadata['help']}{default} ({', '.join(users)})"
        command = click.option(flag_of(name), name, help=help_text, **_click_type(f))(command)
    return command


@cli.command("plan")
@click.argument("scenario", required=False, default=DEFAULT_SCENARIO)
@click.option(
    "--method",
    "method",
    default="randomized",
    show_default=True,
    help=", ".join(METHODS) + ".",
)
@click.option("--agents", "agents", type=int, default=None, help="Override agents.count.")
@_method_options
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False),
    default=None,
    help="Plan file (default: stdout).",
)
@click.option(
    "--progress/--no-progress",
    default=None,
    help="Progress bar on stderr (default: when stderr is a terminal).",
)
@click.pass_context
def plan_cmd(
    ctx: click.Context,
    /,
    scenario: str,
    method: str,
    agents: int | None,
    output: str | None,
    progress: bool | None,
    **given: Any,
) -> None:
    """Plan SCENARIO (a YAML file or a bundled name; default urban-sample) and write the plan.

    Each method takes the options that name it. Exit 0 with a feasible plan, 3 when none was
    found within the budget, 4 when the method proved there is none, 2 on bad input.
    """
    sc = load_scenario(scenario)
    if agents is not None:
        sc = sc.with_agent_count(agents)
    options = {
        name: value
        for name, value in given.items()
        if ctx.get_parameter_source(name) is ParameterSource.COMMANDLINE
    }
    m = get_method(method)
    show = sys.stderr.isatty() if progress is None else progress
    with _progress(show and "progress" in m.params.names()) as cb:
        if cb is not None:
            options["progress"] = cb
        result = run_plan(sc, method, **options)
    _summary(sc, result)
    if options.get("write_model"):
        _err.print(f"  model written to {options['write_model']}")
    if result.exit_code == EXIT_INFEASIBLE:
        _err.print("[red]proven infeasible[/]: no plan written")
        sys.exit(EXIT_INFEASIBLE)
    if result.plan is None or result.exit_code != EXIT_OK:
        _err.print("[yellow]no feasible plan found within the budget[/]: no plan written")
        sys.exit(EXIT_NOT_FOUND)
    if output:
        write_plan(result.plan, output)
        _err.print(f"  plan written to {output}")
    else:
        sys.stdout.write(result.plan.to_json())
    sys.exit(EXIT_OK)


@cli.command("check")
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


@cli.command("plot")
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
    from feint.drawing.plots import plot_plan

    if windows < 1:
        raise FeintError("--windows", f"must be >= 1, got {windows!r}")
    sc = load_scenario(scenario)
    p = read_plan(plan_file)
    report = check_plan(sc, p)
    if any(v.kind == "node" for v in report.violations):
        raise FeintError("plan", "names nodes the scenario does not have; nothing to draw")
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
    _err.print(f"figure written to {out}")


@cli.command("map")
@click.argument("scenario")
@click.argument("plan_file", metavar="[PLAN]", required=False, type=click.Path(dir_okay=False))
@click.option("-o", "--output", "out", required=True, type=click.Path(dir_okay=False))
def map_cmd(scenario: str, plan_file: str | None, out: str) -> None:
    """An HTML map (folium, OpenStreetMap tiles) of SCENARIO and PLAN's flights, for a scenario
    with an origin."""
    from feint.drawing.maps import write_map

    sc = load_scenario(scenario)
    p = None
    if plan_file is not None:
        p = read_plan(plan_file)
        if any(v.kind in ("scenario", "node") for v in check_plan(sc, p).violations):
            raise FeintError("plan", f"is not a plan of {sc.name}; nothing to draw")
    try:
        write_map(sc, out, p)
    except OSError as exc:
        raise FeintError("--output", f"cannot write {out}: {exc.strerror}") from None
    _err.print(f"map written to {out}")


@cli.command("compare")
@click.argument("scenario")
@click.argument("plans", nargs=-1, required=True, metavar="PLAN...")
@click.option("--csv", "as_csv", is_flag=True, help="CSV on stdout.")
@click.option("--markdown", "as_md", is_flag=True, help="Markdown on stdout.")
def compare_cmd(scenario: str, plans: tuple[str, ...], as_csv: bool, as_md: bool) -> None:
    """Compare plans of SCENARIO: method, status, objective, bound/gap, airborne time, cost,
    correlation, spacing margin, wall time and validity."""
    from pathlib import Path

    from rich.table import Table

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


@cli.command("sweep")
@click.argument("spec")
@click.option(
    "-o",
    "--output",
    "out",
    required=True,
    type=click.Path(file_okay=False),
    help="Results folder (a Parquet dataset).",
)
@click.option("--workers", type=int, default=None, help="Local processes (default: all cores).")
@click.option("--scheduler", default=None, help="Dask scheduler address, tcp://HOST:PORT.")
@click.option("--resume", is_flag=True, help="Skip executions already in the results.")
@click.option("--progress/--no-progress", default=None)
def sweep_cmd(
    spec: str,
    out: str,
    workers: int | None,
    scheduler: str | None,
    resume: bool,
    progress: bool | None,
) -> None:
    """Run the factor study SPEC (thesis §4.1), resumably, on local cores or a Dask cluster."""

    from feint.study.sweep import load_sweep, run_sweep

    sp = load_sweep(spec)
    if workers is not None and workers < 1:
        raise FeintError("--workers", f"must be >= 1, got {workers!r}")
    show = sys.stderr.isatty() if progress is None else progress
    _err.print(f"{sp.name}: {sp.total:,} executions on {sp.scenario}")
    with _count_progress("sweep", show) as cb:
        summary = run_sweep(
            sp, out, workers=workers, scheduler=scheduler, resume=resume, progress=cb
        )
    _err.print(
        f"  ran {summary['ran']:,}, skipped {summary['skipped']:,} already done, "
        f"{summary['wall_s']:.1f} s"
    )


#: ``feint evaluate``'s own options of the same names as method options.
EVALUATE_OWN = ("seed", "time_limit", "workers", "write_model", "q")


@cli.command("evaluate")
@click.argument("scenario")
@click.option("--method", default="randomized", show_default=True, help="Planning method.")
@click.option("--plans", type=int, default=None, help="K test plans (default 100).")
@click.option("--train", type=int, default=None, help="T training plans per hypothesis (30).")
@click.option("--time-limit", type=float, default=None, help="Each plan's time limit, s.")
@click.option("--q", type=float, default=1.0, show_default=True, help="Detection probability.")
@click.option("--seed", type=int, default=0, show_default=True, help="Master seed.")
@click.option("--workers", type=int, default=None, help="Local processes (default: all cores).")
@click.option("--scheduler", default=None, help="Dask scheduler address, tcp://HOST:PORT.")
@click.option(
    "--work", type=click.Path(file_okay=False), default=None, help="Folder of finished plans."
)
@click.option("--resume", is_flag=True, help="Skip the plans already in --work.")
@click.option("-o", "--output", "out", type=click.Path(dir_okay=False), default=None)
@click.option("--markdown", "as_md", is_flag=True, help="Markdown (the default).")
@click.option("--csv", "as_csv", is_flag=True, help="CSV.")
@click.option("--json", "as_json", is_flag=True, help="JSON.")
@click.option("--progress/--no-progress", default=None)
@click.option(
    "--game/--no-game",
    default=None,
    help="Report the exact game's value beside (default: when the game can be enumerated).",
)
@functools.partial(_method_options, exclude=EVALUATE_OWN)
@click.pass_context
def evaluate_cmd(
    ctx: click.Context,
    /,
    scenario: str,
    method: str,
    plans: int | None,
    train: int | None,
    time_limit: float | None,
    q: float,
    seed: int,
    workers: int | None,
    scheduler: str | None,
    work: str | None,
    resume: bool,
    out: str | None,
    as_md: bool,
    as_csv: bool,
    as_json: bool,
    progress: bool | None,
    game: bool | None,
    **given: Any,
) -> None:
    """Play the ambush game of thesis §3.2 against METHOD's plans of SCENARIO: each
    adversary's success at naming the reference, with a 95 % interval, against chance.

    The method's own options (as ``feint plan`` takes them, e.g. ``--score thesis`` or
    ``--objective time``) apply to every plan; ``--seed`` is the master seed and ``--workers``
    the processes."""
    from feint.core._io import write_text_atomic
    from feint.study.ambush import (
        DEFAULT_PLANS,
        DEFAULT_TRAIN,
        evaluate,
        to_csv,
        to_json,
        to_markdown,
    )

    if sum((as_md, as_csv, as_json)) > 1:
        raise FeintError("--markdown/--csv/--json", "choose one output format")
    if workers is not None and scheduler is not None:
        raise FeintError("--workers", "give --workers or --scheduler, not both")
    if resume and work is None:
        raise FeintError("--resume", "needs --work DIR")
    sc = load_scenario(scenario)
    kwargs: dict[str, Any] = {
        "method": method,
        "plans": DEFAULT_PLANS if plans is None else plans,
        "train": DEFAULT_TRAIN if train is None else train,
        "time_limit": time_limit,
        "q": q,
        "seed": seed,
        "workers": workers,
        "scheduler": scheduler,
        "work": work,
        "resume": resume,
        "game": game,
        "options": {
            name: value
            for name, value in given.items()
            if ctx.get_parameter_source(name) is ParameterSource.COMMANDLINE
        },
    }
    show = sys.stderr.isatty() if progress is None else progress
    with _count_progress("evaluate", show) as cb:
        report = evaluate(sc, **kwargs, progress=cb)
    text = to_csv(report) if as_csv else to_json(report) if as_json else to_markdown(report)
    if out is not None:
        write_text_atomic(out, text)
        _err.print(f"report written to {out}")
    else:
        click.echo(text, nl=False)
    if report["found"] == 0:
        ctx.exit(EXIT_NOT_FOUND)


@cli.command("game")
@click.argument("scenario", required=False, default="toy-game")
@click.option("--q", type=float, default=1.0, show_default=True, help="Detection probability.")
@click.option(
    "--tmax",
    type=int,
    default=None,
    help="T_max in edges, travel between them disregarded (default: the fleet's endurance).",
)
@click.option("--threshold", type=float, default=None, help="Assumption 4's c′ in [0, 1].")
@click.option(
    "--observe",
    type=click.Choice(["set", "ordered", "passes", "auto"]),
    default="set",
    show_default=True,
    help="What player two sees: the seen edges; with --tmax also their times and directions "
    "(ordered); each pass of one agent's walk with its time (passes, as feint evaluate); "
    "auto: passes where they can be enumerated, else set.",
)
@click.option(
    "--order",
    type=click.Choice(["any", "sequential"]),
    default="any",
    show_default=True,
    help="With --observe ordered: any order and orientation, or Game Four's sequential one.",
)
@click.option("--time-limit", type=float, default=None, help="Seconds to decide the flights.")
@click.option("--top", type=int, default=20, show_default=True, help="Observations listed.")
@click.option("--json", "as_json", is_flag=True, help="One JSON object (value, mixture, ...).")
@click.option("-o", "--output", "out", type=click.Path(dir_okay=False), default=None)
@click.pass_context
def game_cmd(
    ctx: click.Context,
    /,
    scenario: str,
    q: float,
    tmax: int | None,
    threshold: float | None,
    observe: str,
    order: str,
    time_limit: float | None,
    top: int,
    as_json: bool,
    out: str | None,
) -> None:
    """Solve the ambush game of thesis §3.2 on SCENARIO exactly (default toy-game): the
    value, player one's equilibrium mixture, and player two's certainty c and best response
    per observation. Exit 4 when no route can be flown, 3 when --time-limit runs out."""
    from feint.core._io import write_text_atomic
    from feint.planning.game.report import (
        GameTimeLimit,
        InfeasibleGame,
        solve_game,
        to_json,
        to_markdown,
    )

    if top < 0:
        raise FeintError("--top", f"must be >= 0, got {top}")
    sc = load_scenario(scenario)
    try:
        result = solve_game(
            sc,
            q=q,
            tmax=tmax,
            threshold=threshold,
            observe=observe,  # type: ignore[arg-type]
            order=order,  # type: ignore[arg-type]
            time_limit=time_limit,
        )
    except InfeasibleGame as exc:
        _err.print(f"feint: {exc}")
        ctx.exit(EXIT_INFEASIBLE)
    except GameTimeLimit as exc:
        _err.print(f"feint: {exc}")
        ctx.exit(EXIT_NOT_FOUND)
    text = to_json(result) if as_json else to_markdown(result, top)
    if out is not None:
        write_text_atomic(out, text)
        _err.print(f"game written to {out}")
    else:
        click.echo(text, nl=False)


@cli.command("export")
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
    from feint.readwrite.export import export_plan

    sc = load_scenario(scenario)
    p = read_plan(plan_file)
    stem = Path(plan_file).stem
    written = export_plan(
        sc, p, fmt, out, stem=stem, altitude=altitude, stack=stack, vehicle=vehicle
    )
    for path in written:
        _err.print(f"wrote {path}")


@cli.group("import")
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
    _err.print(
        f"{imp.osm_nodes} street nodes of OSM ({imp.merged} merged into crossings) -> "
        f"{len(imp.scenario.nodes)} nodes; E1 edges {lo:.0f}/{mid:.0f}/{hi:.0f} m "
        f"(min/median/max); {imp.scenario.description}; wrote {out}"
    )


@cli.command("fly")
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
        _err.print(f"figure written to {plot_file}")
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


@cli.command("analyze")
@click.argument("results", type=click.Path(file_okay=False))
@click.option("-o", "--output", "out", required=True, type=click.Path(file_okay=False))
@click.option(
    "--exact-time-limit",
    type=float,
    default=None,
    help="Also solve Problem 1 (milp, time) on the sweep's scenario for the findings.",
)
@click.option(
    "--scenario",
    default=None,
    help="The sweep's scenario: one-agent bounds per t_v, and the exact minimum.",
)
def analyze_cmd(
    results: str, out: str, exact_time_limit: float | None, scenario: str | None
) -> None:
    """Write Tables 4.2–4.7, convergence plots and the findings T1, T2 of a sweep."""
    from feint.study.analysis import analyze
    from feint.study.sweep import ResultStore

    df = ResultStore(results).read()
    exact = None
    sc = load_scenario(scenario) if scenario is not None else None
    if exact_time_limit is not None:
        if sc is None:
            raise FeintError("--scenario", "needed with --exact-time-limit")
        res = run_plan(sc, "milp", objective="time", time_limit=exact_time_limit)
        exact = {
            "status": str(res.status),
            "objective": res.objective,
            "bound": res.bound,
            "agents": len(sc.agents),
        }
    found = analyze(df, out, exact, sc)
    _err.print(
        f"{len(df):,} executions analysed; T1 = {found.get('T1')}, T2 = "
        f"{found.get('T2')}; tables in {out}"
    )


@cli.command("scenarios")
def scenarios_cmd() -> None:
    """List the bundled scenarios."""
    for name, desc in bundled_scenarios().items():
        click.echo(f"{name:16s} {desc}")


@cli.command("methods")
def methods_cmd() -> None:
    """List the planning methods."""
    for name, m in methods().items():
        flag = "" if m.is_available() else " (solver not installed)"
        click.echo(f"{name:12s} {m.description}{flag}")


def main(argv: list[str] | None = None) -> None:
    """Entry point: every user error is one line on stderr and exit 2."""
    try:
        rv = cli.main(args=argv, prog_name="feint", standalone_mode=False)
    except FeintError as exc:
        click.echo(f"feint: error: {exc}", err=True)
        sys.exit(EXIT_BAD_INPUT)
    except click.exceptions.UsageError as exc:
        click.echo(f"feint: error: {exc.format_message()}", err=True)
        sys.exit(EXIT_BAD_INPUT)
    except click.exceptions.Abort:
        click.echo("feint: interrupted", err=True)
        sys.exit(130)
    except click.exceptions.Exit as exc:
        sys.exit(exc.exit_code)
    except KeyboardInterrupt:
        click.echo("feint: interrupted", err=True)
        sys.exit(130)
    sys.exit(rv if isinstance(rv, int) else EXIT_OK)


if __name__ == "__main__":
    main()
