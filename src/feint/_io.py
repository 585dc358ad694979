"""Reading and writing the files of feint: the one strict YAML loader (scenarios, sweep specs,
the bundled-scenario list), the one formatter of schema errors (scenarios, plans, sweep specs)
and the one atomic writer (scenarios, plans, figures, solver models, sweep results, tables).

Errors a user can cause raise :class:`~feint.errors.FeintError` with a one-line message that
names the file's field, or the place in the text, at fault.
"""

from __future__ import annotations

import os
import secrets
from collections.abc import Callable, Hashable, Sequence
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from feint.errors import FeintError

#: Deeper YAML is refused while it is read; a feint file nests a handful of levels.
MAX_YAML_DEPTH = 100


# ---------------------------------------------------------------------------------------------
# Reading


def read_text(path: str | Path, *, where: str) -> str:
    """The text of a UTF-8 file; a missing or unreadable file raises :class:`FeintError` at
    ``where`` (``scenario``, ``plan``, ``sweep``)."""
    path = Path(path)
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FeintError(where, f"file not found: {str(path)!r}") from None
    except (IsADirectoryError, UnicodeDecodeError, PermissionError) as exc:
        raise FeintError(where, f"cannot read {str(path)!r}: {exc}") from None


class _Refused(Exception):
    """YAML that the strict loader refuses, with where in the text it starts."""

    def __init__(self, problem: str, mark: yaml.Mark) -> None:
        super().__init__(problem)
        self.problem = problem
        self.mark = mark


def _position(mark: yaml.Mark | None) -> str:
    return f"line {mark.line + 1}, column {mark.column + 1}" if mark else "unknown position"


class _StrictLoader(yaml.SafeLoader):
    """A safe loader that refuses, while it composes the document and so before anything is
    built from it: anchors and aliases (a hand-written feint file needs none, and a few lines
    of nested aliases expand to billions of nodes) and nesting deeper than
    :data:`MAX_YAML_DEPTH`. When it builds mappings it refuses duplicate keys instead of
    keeping the last silently."""

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node | None:
        event = self.peek_event()  # type: ignore[no-untyped-call]
        if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None) is not None:
            raise _Refused("YAML aliases and anchors are not allowed", event.start_mark)
        if self._depth >= MAX_YAML_DEPTH:
            raise _Refused(f"YAML nested deeper than {MAX_YAML_DEPTH} levels", event.start_mark)
        self._depth += 1
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _construct_mapping(loader: _StrictLoader, node: yaml.MappingNode) -> dict[Any, Any]:
    loader.flatten_mapping(node)
    out: dict[Any, Any] = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if not isinstance(key, Hashable):
            raise yaml.constructor.ConstructorError(
                None, None, "found an unhashable key", key_node.start_mark
            )
        if key in out:
            mark = key_node.start_mark
            raise FeintError(str(key), f"duplicate key at {_position(mark)}")
        out[key] = loader.construct_object(value_node, deep=True)
    return out


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def load_yaml(text: str, *, where: str) -> Any:
    """The data of one YAML document, read strictly (see :class:`_StrictLoader`).

    Parameters
    ----------
    text : str
        The YAML text.
    where : str
        What the text is (``scenario``, ``sweep``): the field of errors in the text as a whole.

    Returns
    -------
    Any
        Plain data (dicts, lists, strings, numbers, booleans, None); None for an empty text.

    Raises
    ------
    FeintError
        At ``where`` with the line and column for bad syntax, anchors, aliases or too deep
        nesting; at the key itself for a duplicate key.

    Examples
    --------
    >>> load_yaml("spacing: 60", where="scenario")
    {'spacing': 60}
    >>> load_yaml("a: &x 1\\nb: *x", where="scenario")
    Traceback (most recent call last):
    ...
    feint.errors.FeintError: scenario: YAML aliases and anchors are not allowed (line 1, column 4)
    """
    loader: _StrictLoader | None = None
    try:
        loader = _StrictLoader(text)  # (which checks the characters of the text)
        return loader.get_single_data()
    except _Refused as exc:
        raise FeintError(where, f"{exc.problem} ({_position(exc.mark)})") from None
    except yaml.MarkedYAMLError as exc:
        pos = _position(exc.problem_mark)
        raise FeintError(where, f"YAML syntax error at {pos}: {exc.problem}") from None
    except yaml.YAMLError as exc:
        raise FeintError(where, "YAML error: " + " ".join(str(exc).split())) from None
    finally:
        if loader is not None:
            loader.dispose()


# ---------------------------------------------------------------------------------------------
# Schemas


class StrictModel(BaseModel):
    """The schema of a part of a file: unknown fields, type coercions (``"5"`` for 5, ``true``
    for 1) and non-finite numbers are refused."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False)


def field_path(loc: Sequence[int | str], within: str = "") -> str:
    """A pydantic location as the file's field path: ``("streets", 1, "nodes")`` is
    ``streets[1].nodes``, under ``within`` when given (``plan.agents[0]``)."""
    out = within
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def schema_error(
    err: ValidationError, *, expected: str, within: str = "", keys: str = "keys"
) -> FeintError:
    """The first error of a schema's validation as one line naming the field.

    Parameters
    ----------
    err : ValidationError
        What the schema's ``model_validate`` raised.
    expected : str
        The format the schema reads (``feint-plan/1``), named when a file gives another.
    within : str
        The field path of the validated mapping in its file; empty at the top level.
    keys : str
        What the keys of the file's mappings are (``node ids``), for a key that is no string.
    """
    e = err.errors(include_url=False)[0]
    loc = [p for p in e["loc"] if p != "[key]"]
    where = field_path(loc, within) or within
    kind = e["type"]
    if kind == "missing":
        return FeintError(where, "required field is missing")
    if kind == "extra_forbidden":
        return FeintError(where, "unknown field")
    if kind == "literal_error" and loc == ["format"]:
        return FeintError(where, f"expected {expected!r}, got {e['input']!r}")
    msg = str(e["msg"]).rstrip(".")
    msg = msg[0].lower() + msg[1:]
    if "[key]" in e["loc"]:
        msg = f"{keys} must be strings (quote them in YAML): " + msg
    return FeintError(where, f"{msg}, got {e['input']!r}")


# ---------------------------------------------------------------------------------------------
# Writing


def _temporary_beside(path: Path, suffix: str) -> Path:
    """A new empty file in ``path``'s folder, named ``.<name>.<random><suffix>``, created with
    the permissions of any new file (``tempfile.mkstemp`` would make it private, and the
    rename would keep that)."""
    while True:
        tmp = path.with_name(f".{path.name}.{secrets.token_hex(4)}{suffix}")
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        os.close(fd)
        return tmp


def write_atomic(
    path: str | Path, write: Callable[[Path], object], *, suffix: str | None = None
) -> None:
    """Have ``write`` fill a temporary file in the same folder, flush it to disk, then rename
    it to ``path``: readers see the old file or the whole new one, never a part, and a failed
    ``write`` leaves nothing behind.

    The temporary name ends in ``suffix``, by default ``path``'s own, for writers that choose
    their format by it (Pyomo's ``.mps`` / ``.lp``, CP-SAT's ``.pb`` / ``.pbtxt``, matplotlib's
    ``.png``).
    """
    path = Path(path)
    tmp = _temporary_beside(path, path.suffix if suffix is None else suffix)
    try:
        write(tmp)
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text_atomic(path: str | Path, text: str) -> None:
    """Write a UTF-8 text file with :func:`write_atomic`."""
    write_atomic(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))
