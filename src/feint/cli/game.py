"""``feint game``: the exact game of thesis §3.2."""

from __future__ import annotations

import click

from feint.cli._common import err
from feint.core.errors import EXIT_INFEASIBLE, EXIT_NOT_FOUND, FeintError


@click.command("game")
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
    from feint.core.scenario import load_scenario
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
        err.print(f"feint: {exc}")
        ctx.exit(EXIT_INFEASIBLE)
    except GameTimeLimit as exc:
        err.print(f"feint: {exc}")
        ctx.exit(EXIT_NOT_FOUND)
    text = to_json(result) if as_json else to_markdown(result, top)
    if out is not None:
        write_text_atomic(out, text)
        err.print(f"game written to {out}")
    else:
        click.echo(text, nl=False)
