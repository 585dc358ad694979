"""The one shape of every typed report: a frozen dataclass with ``to_dict``, ``to_json`` and
``to_markdown``.

Every public function that reports (evaluation, sweep, analysis, comparison, flight, game,
recursive results) returns a frozen dataclass deriving from :class:`Report`. Its fields are
plain values, enums, paths, NumPy scalars or arrays, mappings, sequences and other reports;
:meth:`Report.to_dict` turns them into JSON's types, and :meth:`Report.to_markdown` renders the
scalar fields as a two-column table and each sequence of records as a table of its own. A
report with a layout of its own overrides :meth:`Report.markdown_sections`.

Examples
--------
>>> from dataclasses import dataclass
>>> @dataclass(frozen=True)
... class Row(Report):
...     route: str
...     success: float
>>> @dataclass(frozen=True)
... class Demo(Report):
...     plans: int
...     rows: tuple[Row, ...]
>>> print(Demo(2, (Row("reference", 0.5), Row("deception-1", 0.25))).to_markdown())
| field | value |
|---|---|
| plans | 2 |
<BLANKLINE>
**rows**
<BLANKLINE>
| route | success |
|---|---|
| reference | 0.5 |
| deception-1 | 0.25 |
"""

from __future__ import annotations

import dataclasses
import enum
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import PurePath
from typing import Any


def plain(value: Any) -> Any:
    """``value`` in JSON's types: reports and dataclasses as dicts, enums by value, paths as
    strings, NumPy scalars and arrays as numbers and lists, tuples and sets as lists."""
    if isinstance(value, Report):
        return value.to_dict()
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, enum.Enum):
        return plain(value.value)
    if isinstance(value, PurePath):
        return str(value)
    if isinstance(value, Mapping):
        return {str(plain(k)): plain(v) for k, v in value.items()}
    if isinstance(value, (str, bytes)):
        return value if isinstance(value, str) else value.decode()
    if hasattr(value, "tolist") and callable(value.tolist):  # NumPy arrays and scalars
        return plain(value.tolist())
    if isinstance(value, (list, tuple, set, frozenset)):
        items = sorted(value, key=str) if isinstance(value, (set, frozenset)) else value
        return [plain(v) for v in items]
    if isinstance(value, float) and not math.isfinite(value):
        return None if math.isnan(value) else value
    return value


def _cell(value: Any) -> str:
    v = plain(value)
    if v is None:
        return "—"
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, (list, dict)):
        return json.dumps(v, separators=(", ", ": "))
    return str(v).replace("|", "\\|")


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A Markdown table of ``rows`` under ``header``."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _records(value: Any) -> bool:
    return (
        isinstance(value, (list, tuple))
        and len(value) > 0
        and all(dataclasses.is_dataclass(v) and not isinstance(v, type) for v in value)
    )


class Report:
    """Base of the typed reports (a frozen dataclass deriving from it)."""

    def to_dict(self) -> dict[str, Any]:
        """The report in JSON's types, field by field."""
        return {
            f.name: plain(getattr(self, f.name))
            for f in dataclasses.fields(self)  # type: ignore[arg-type]
            if f.repr
        }

    def to_json(self, indent: int | None = 2) -> str:
        """The report as JSON text (:meth:`to_dict`)."""
        return json.dumps(self.to_dict(), indent=indent, allow_nan=True)

    def markdown_sections(self) -> list[tuple[str, str]]:
        """(title, Markdown) of each part: the scalar fields first (untitled), then a table per
        sequence of records. Override for a layout of one's own."""
        scalars: list[tuple[str, Any]] = []
        sections: list[tuple[str, str]] = []
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            if not f.repr:
                continue
            value = getattr(self, f.name)
            if _records(value):
                cols = [c.name for c in dataclasses.fields(value[0]) if c.repr]
                rows = [[getattr(r, c) for c in cols] for r in value]
                sections.append((f.name, markdown_table(cols, rows)))
            elif isinstance(value, Report):
                sections.append((f.name, value.to_markdown()))
            else:
                scalars.append((f.name, value))
        head = [("", markdown_table(["field", "value"], scalars))] if scalars else []
        return head + sections

    def to_markdown(self) -> str:
        """The report as Markdown (:meth:`markdown_sections`)."""
        parts = []
        for title, body in self.markdown_sections():
            parts.append(f"**{title}**\n\n{body}" if title else body)
        return "\n\n".join(parts)


__all__ = ["Report", "markdown_table", "plain"]
