"""The ``feint`` command line (docs/formats.md §4).

Thin: each command parses its options, calls one library function and prints its report. The
commands live one module per group and are imported only when run (:class:`LazyGroup`), so
``feint --version`` loads click and nothing else of the solvers. Bad input becomes one line on
stderr and exit 2.
"""

from __future__ import annotations

import importlib
import logging
import sys

import click

from feint import __version__
from feint.core.errors import EXIT_BAD_INPUT, EXIT_OK, FeintError, Unanswered

#: command name → ``module:attribute`` of its click command
COMMANDS: dict[str, str] = {
    "plan": "feint.cli.plan:plan_cmd",
    "check": "feint.cli.check:check_cmd",
    "compare": "feint.cli.check:compare_cmd",
    "fly": "feint.cli.check:fly_cmd",
    "plot": "feint.cli.drawing:plot_cmd",
    "map": "feint.cli.drawing:map_cmd",
    "sweep": "feint.cli.study:sweep_cmd",
    "evaluate": "feint.cli.study:evaluate_cmd",
    "analyze": "feint.cli.study:analyze_cmd",
    "game": "feint.cli.game:game_cmd",
    "export": "feint.cli.readwrite:export_cmd",
    "import": "feint.cli.readwrite:import_group",
    "scenarios": "feint.cli.plan:scenarios_cmd",
    "methods": "feint.cli.plan:methods_cmd",
}


#: the commands being run, outermost first (for :func:`flag_for`)
_running: list[click.Command] = []


class FlagGroup(click.Group):
    """A click group that remembers which command it runs, so that an error naming a Python
    parameter can be shown with the command's flag (:func:`flag_for`)."""

    def resolve_command(
        self, ctx: click.Context, args: list[str]
    ) -> tuple[str | None, click.Command | None, list[str]]:
        name, command, rest = super().resolve_command(ctx, args)
        if command is not None:
            _running.append(command)
        return name, command, rest


def flag_for(field: str) -> str:
    """The command-line flag of the running command whose parameter is ``field``
    (``time_limit`` → ``--time-limit``; an argument by its metavar, ``path`` → ``FILE``), or
    ``field`` itself when no parameter of the command takes that name:
    library errors name Python parameters, the command line shows its own flags."""
    for command in reversed(_running):
        for param in command.params:
            if param.name != field:
                continue
            if isinstance(param, click.Option):
                return max(param.opts, key=len)
            # an argument keeps its own name (``scenario``) unless its metavar differs
            name = param.human_readable_name
            return field if name.lower() == field else name
    return field


class LazyGroup(FlagGroup):
    """A click group whose commands are imported when asked for."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return list(COMMANDS)

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        entry = COMMANDS.get(cmd_name)
        if entry is None:
            return None
        module, attr = entry.split(":")
        command: click.Command = getattr(importlib.import_module(module), attr)
        return command


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="feint")
@click.option("-v", "--verbose", count=True, help="Log more (-v info, -vv debug).")
def cli(verbose: int) -> None:
    """feint: deceptive collaborative UAV path planning (after Root, MIT 2005)."""
    level = logging.WARNING - 10 * min(verbose, 2)
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")


def main(argv: list[str] | None = None) -> None:
    """Entry point: every user error is one line on stderr and exit 2."""
    _running.clear()
    try:
        rv = cli.main(args=argv, prog_name="feint", standalone_mode=False)
    except FeintError as exc:
        field = flag_for(exc.field) if exc.field else ""
        click.echo(f"feint: error: {field + ': ' if field else ''}{exc.detail}", err=True)
        sys.exit(EXIT_BAD_INPUT)
    except Unanswered as exc:
        click.echo(f"feint: {exc}", err=True)
        sys.exit(exc.exit_code)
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
