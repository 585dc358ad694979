"""What the commands share: the error console, progress bars, and the options generated from
the method params classes (:mod:`feint.core.params`)."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import click

from feint.core.params import PARAMS, cli_fields, flag_of

DEFAULT_SCENARIO = "urban-sample"


class _Console:
    """rich's stderr console, imported when first used (``feint --version`` does not)."""

    def __init__(self) -> None:
        self._console: Any = None

    def get(self) -> Any:
        """The rich console itself."""
        if self._console is None:
            from rich.console import Console

            self._console = Console(stderr=True, highlight=False, soft_wrap=True)
        return self._console

    def print(self, *objects: Any, **kw: Any) -> None:
        self.get().print(*objects, **kw)


err = _Console()


@contextmanager
def count_progress(label: str, enabled: bool) -> Iterator[Callable[[int, int], None] | None]:
    """A ``progress(done, total)`` callback drawing a bar of finished items, or None."""
    if not enabled:
        yield None
        return
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeRemainingColumn,
    )

    with Progress(
        TextColumn(f"[bold]{label}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=err.get(),
    ) as bar:
        task = bar.add_task(label, total=None)
        yield lambda done, total: bar.update(task, completed=done, total=total)


@contextmanager
def progress_bar(enabled: bool) -> Iterator[Callable[[float], None] | None]:
    if not enabled:
        yield None
        return
    from rich.progress import (
        BarColumn,
        Progress,
        TextColumn,
        TimeRemainingColumn,
    )

    with Progress(
        TextColumn("[bold]planning"),
        BarColumn(),
        TextColumn("{task.percentage:>3.0f}%"),
        TimeRemainingColumn(),
        console=err.get(),
        transient=True,
    ) as bar:
        task = bar.add_task("plan", total=1.0)
        yield lambda frac: bar.update(task, completed=frac)


def click_type(f: dataclasses.Field[Any]) -> dict[str, Any]:
    """click's settings for a params field, from its annotation and metadata."""
    kind = str(f.type)
    if "choices" in f.metadata:
        return {"type": click.Choice(list(f.metadata["choices"]))}
    if kind.startswith("bool"):
        return {"is_flag": True, "default": bool(f.default)}
    if kind.startswith("int"):
        return {"type": int}
    if kind.startswith("float"):
        return {"type": float}
    return {"type": click.Path(dir_okay=False)}


def method_options(
    command: Callable[..., Any], *, exclude: tuple[str, ...] = ()
) -> Callable[..., Any]:
    """The options of every method's params class (:mod:`feint.core.params`), each once, with the
    methods that take it in its help (but those in ``exclude``)."""
    for name, (f, users) in reversed(cli_fields().items()):
        if name in exclude:
            continue
        helps: list[str] = []  # each method's own text where they differ (workers)
        for method in users:
            own = next(g for g in dataclasses.fields(PARAMS[method]) if g.name == name)  # type: ignore[arg-type]
            if own.metadata["help"] not in helps:
                helps.append(own.metadata["help"])
        default = "" if f.default is None or f.default is False else f" [default: {f.default}]"
        help_text = f"{' '.join(helps)}{default} ({', '.join(users)})"
        # a flag that is on by default is turned off by --no-NAME
        flag = flag_of(name)
        flags = f"{flag}/--no-{flag[2:]}" if f.default is True else flag
        command = click.option(flags, name, help=help_text, **click_type(f))(command)
    return command
