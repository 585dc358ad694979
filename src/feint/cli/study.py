"""``feint sweep``, ``feint evaluate`` and ``feint analyze``: work over many plans."""

from __future__ import annotations

import functools
import sys
from collections.abc import Callable
from typing import Any

import click
from click.core import ParameterSource

from feint.cli._common import count_progress, err, method_options
from feint.core.errors import EXIT_NOT_FOUND
from feint.planning.methods import DEFAULT_METHOD


@click.command("sweep")
@click.argument("spec")
@click.option(
    "-o",
    "--output",
    "out",
    required=True,
    type=click.Path(file_okay=False),
    help="Results folder (a Parquet dataset).",
)
@click.option(
    "--workers", type=int, default=None, help="CPU cores, one process each (default: all)."
)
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
    show = sys.stderr.isatty() if progress is None else progress
    with count_progress("sweep", show) as cb:
        report = run_sweep(
            sp,
            out,
            workers=workers,
            scheduler=scheduler,
            resume=resume,
            progress=_announced(sp.heading(), cb),
        )
    for line in report.summary_lines():
        err.print(line)


def _announced(
    heading: str, progress: Callable[[int, int], None] | None
) -> Callable[[int, int], None]:
    """``progress`` that first prints ``heading``: once the work starts, so that bad input
    stays one line."""
    said = False

    def cb(done: int, total: int) -> None:
        nonlocal said
        if not said:
            err.print(heading)
            said = True
        if progress is not None:
            progress(done, total)

    return cb


#: ``feint evaluate``'s own options of the same names as method options.
EVALUATE_OWN = ("seed", "time_limit", "workers", "write_model", "q")


@click.command("evaluate")
@click.argument("scenario")
@click.option("--method", default=DEFAULT_METHOD, show_default=True, help="Planning method.")
@click.option("--plans", type=int, default=None, help="K test plans (default 100).")
@click.option("--train", type=int, default=None, help="T training plans per hypothesis (30).")
@click.option("--time-limit", type=float, default=None, help="Each plan's time limit, s.")
@click.option("--q", type=float, default=1.0, show_default=True, help="Detection probability.")
@click.option("--seed", type=int, default=0, show_default=True, help="Master seed.")
@click.option(
    "--workers", type=int, default=None, help="CPU cores, one process each (default: all)."
)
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
@functools.partial(method_options, exclude=EVALUATE_OWN)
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
    the CPU cores (one process each, each plan on one core)."""
    from feint.core._io import write_text_atomic
    from feint.core.scenario import load_scenario
    from feint.study.ambush import DEFAULT_PLANS, DEFAULT_TRAIN, evaluate

    if sum((as_md, as_csv, as_json)) > 1:
        raise click.UsageError("choose one output format: --markdown, --csv or --json")
    sc = load_scenario(scenario)
    options = {
        name: value
        for name, value in given.items()
        if ctx.get_parameter_source(name) is ParameterSource.COMMANDLINE
    }
    show = sys.stderr.isatty() if progress is None else progress
    with count_progress("evaluate", show) as cb:
        report = evaluate(
            sc,
            method,
            plans=DEFAULT_PLANS if plans is None else plans,
            train=DEFAULT_TRAIN if train is None else train,
            time_limit=time_limit,
            q=q,
            seed=seed,
            workers=workers,
            scheduler=scheduler,
            work=work,
            resume=resume,
            options=options,
            progress=cb,
            game=game,
        )
    text = report.to_csv() if as_csv else report.to_json() if as_json else report.to_markdown()
    text = text if text.endswith("\n") else text + "\n"
    if out is not None:
        write_text_atomic(out, text)
        err.print(f"report written to {out}")
    else:
        click.echo(text, nl=False)
    if report.found == 0:
        ctx.exit(EXIT_NOT_FOUND)


@click.command("analyze")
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
    from feint.core.scenario import load_scenario
    from feint.study.analysis import analyze

    sc = load_scenario(scenario) if scenario is not None else None
    report = analyze(results, out, scenario=sc, exact_time_limit=exact_time_limit)
    for line in report.summary_lines():
        err.print(line)
