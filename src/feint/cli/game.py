"""``feint game``: the exact game of thesis §3.2."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import click

from feint.cli._common import click_type, err
from feint.core.params import flag_of
from feint.planning.game.options import TOP, GameOptions


def _game_options(command: Callable[..., Any]) -> Callable[..., Any]:
    """An option per field of :class:`GameOptions`, its help and default from the field."""
    for f in reversed(dataclasses.fields(GameOptions)):
        default = "" if f.default is None else f" [default: {f.default}]"
        command = click.option(
            flag_of(f.name), f.name, help=f"{f.metadata['help']}{default}", **click_type(f)
        )(command)
    return command


@click.command("game")
@click.argument("scenario", required=False, default="toy-game")
@_game_options
@click.option(
    "--top",
    type=click.IntRange(min=0),
    default=TOP,
    show_default=True,
    help="Observations listed in the Markdown report.",
)
@click.option("--json", "as_json", is_flag=True, help="One JSON object (value, mixture, ...).")
@click.option("-o", "--output", "out", type=click.Path(dir_okay=False), default=None)
@click.pass_context
def game_cmd(
    ctx: click.Context,
    /,
    scenario: str,
    top: int,
    as_json: bool,
    out: str | None,
    **given: Any,
) -> None:
    """Solve the ambush game of thesis §3.2 on SCENARIO exactly (default toy-game): the
    value, player one's equilibrium mixture, and player two's certainty c and best response
    per observation. Exit 4 when no route can be flown, 3 when --time-limit runs out."""
    from feint.core._io import write_text_atomic
    from feint.core.scenario import load_scenario
    from feint.planning.game.equilibrium import solve_game

    sc = load_scenario(scenario)
    # a game without an answer (out of time, or no strategy) is core.errors.Unanswered,
    # which main() turns into its exit code
    result = solve_game(sc, **{k: v for k, v in given.items() if v is not None})
    text = result.to_json() if as_json else result.to_markdown(top)
    if out is not None:
        write_text_atomic(out, text)
        err.print(f"game written to {out}")
    else:
        click.echo(text, nl=False)
