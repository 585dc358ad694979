"""Reading and writing the files of feint: the one strict YAML loader (scenarios, sweep specs,
the bundled-scenario list), the one formatter of schema errors (scenarios, plans, sweep specs)
and the one atomic writer (scenarios, plans, figures, solver models, sweep results, tables).

Errors a user can cause raise :class:`~feint.core.errors.FeintError` with a one-line message that
names the file's field, or the place in the text, at fault.
"""

from __future__ import annotations

import os
import re
import secrets
from collections.abc import Callable, Hashable, Sequence
from pathlib import Path
from typing import Any

import yaml
import yaml.composer
import yaml.parser
import yaml.reader
import yaml.scanner
from pydantic import BaseModel, ConfigDict, ValidationError

from feint.core.errors import FeintError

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
    """YAML that the strict reader refuses, with where in the text it starts."""

    def __init__(self, problem: str, mark: Any) -> None:
        super().__init__(problem)
        self.problem = problem
        self.mark = mark


def _position(mark: Any) -> str:
    return f"line {mark.line + 1}, column {mark.column + 1}" if mark else "unknown position"


_STR_TAG = "tag:yaml.org,2002:str"
_INT_TAG = "tag:yaml.org,2002:int"
_FLOAT_TAG = "tag:yaml.org,2002:float"
_MAP_TAG = "tag:yaml.org,2002:map"
_SEQ_TAG = "tag:yaml.org,2002:seq"
_MERGE_TAG = "tag:yaml.org,2002:merge"
_VALUE_TAG = "tag:yaml.org,2002:value"
# Plain scalars that the YAML 1.1 constructors read exactly as Python's int() and float()
# do (no octal leading zero, no underscores, no sexagesimal, no .inf or .nan).
_DECIMAL_INT = re.compile(r"[-+]?(?:0|[1-9][0-9]*)")
_SIMPLE_FLOAT = re.compile(r"[-+]?[0-9]+\.[0-9]*(?:[eE][-+][0-9]+)?")
_RESOLVER = yaml.resolver.Resolver()
_UNSEEN = object()


def _merge_refused(mark: Any) -> _Refused:
    return _Refused("YAML merge keys (<<) are not allowed", mark)


def _construct_mapping(constructor: _Constructor, node: yaml.MappingNode) -> dict[Any, Any]:
    constructor.flatten_mapping(node)
    out: dict[Any, Any] = {}
    for key_node, value_node in node.value:
        key = constructor.construct_object(key_node, deep=True)
        if not isinstance(key, Hashable):
            raise yaml.constructor.ConstructorError(
                None, None, "found an unhashable key", key_node.start_mark
            )
        if key in out:
            mark = key_node.start_mark
            raise FeintError(str(key), f"duplicate key at {_position(mark)}")
        out[key] = constructor.construct_object(value_node, deep=True)
    return out


class _Constructor(yaml.constructor.SafeConstructor):
    """``yaml.SafeLoader``'s constructors, for the scalars and explicitly tagged collections
    that the reader does not build itself, with the strict mapping (no duplicate or
    unhashable keys, no merge keys)."""

    def flatten_mapping(self, node: yaml.MappingNode) -> None:
        for key_node, _ in node.value:
            if key_node.tag == _MERGE_TAG:
                raise _merge_refused(key_node.start_mark)
        super().flatten_mapping(node)


_Constructor.add_constructor(_MAP_TAG, _construct_mapping)  # type: ignore[type-var]


class _PythonParser(yaml.reader.Reader, yaml.scanner.Scanner, yaml.parser.Parser):
    """PyYAML's pure-Python event parser, used only when PyYAML was built without libyaml."""

    def __init__(self, stream: str) -> None:
        yaml.reader.Reader.__init__(self, stream)
        yaml.scanner.Scanner.__init__(self)
        yaml.parser.Parser.__init__(self)


def _libyaml_parser(text: str) -> Any:
    """libyaml's event parser on ``text``, after the pure-Python reader's check of its
    characters (libyaml words its refusal differently and cannot encode lone surrogates)."""
    from yaml.cyaml import CParser  # type: ignore[attr-defined]  # (only with libyaml)

    yaml.reader.Reader(text)
    return CParser(text)


#: Makes the event parser of a text.
_new_parser: Callable[[str], Any] = _libyaml_parser if yaml.__with_libyaml__ else _PythonParser


class _EventReader:
    """Builds the data of one YAML document straight from a parser's events, in one pass.

    Anchors and aliases (a hand-written feint file needs none, and a few lines of nested
    aliases expand to billions of nodes) and nesting deeper than :data:`MAX_YAML_DEPTH` are
    refused at the event where they start, and so before anything is built from them. What
    ``yaml.SafeLoader`` would only find while constructing, after it has composed the whole
    document (duplicate and unhashable keys, unknown tags, bad timestamps), is kept and
    raised once the document has parsed, so the first error is the one SafeLoader gives.
    Merge keys (``<<``) are refused: without anchors they can only merge a mapping written
    in place, which nobody needs. Scalars get SafeLoader's values: plain ones are resolved
    by its implicit resolvers, and every tag but ``str`` and plain decimal ints and floats
    is built by its constructors.
    """

    def __init__(self, parser: Any) -> None:
        self._get: Callable[[], Any] = parser.get_event
        self._constructor: _Constructor | None = None
        self._plain: dict[str, Any] = {}  # a plain scalar's value, by its text
        self._error: Exception | None = None  # the first error found while building

    def read(self) -> Any:
        get = self._get
        get()  # StreamStartEvent
        event = get()
        if isinstance(event, yaml.StreamEndEvent):
            return None
        document_mark = event.start_mark
        data = self._node(get(), 0)
        get()  # DocumentEndEvent
        event = get()
        if not isinstance(event, yaml.StreamEndEvent):
            raise yaml.composer.ComposerError(
                "expected a single document in the stream",
                document_mark,
                "but found another document",
                event.start_mark,
            )
        if self._error is not None:
            raise self._error
        return data

    def _keep(self, error: Exception) -> None:
        if self._error is None:
            self._error = error

    def _construct(self, node: yaml.Node) -> Any:
        if self._constructor is None:
            self._constructor = _Constructor()
        try:
            return self._constructor.construct_object(node, deep=True)
        except (yaml.YAMLError, FeintError, _Refused) as exc:
            self._keep(exc)
            return None

    def _check(self, event: Any, depth: int) -> None:
        if event.anchor is not None:  # (an alias event's anchor is the one it refers to)
            raise _Refused("YAML aliases and anchors are not allowed", event.start_mark)
        if depth >= MAX_YAML_DEPTH:
            raise _Refused(f"YAML nested deeper than {MAX_YAML_DEPTH} levels", event.start_mark)

    def _node(self, event: Any, depth: int, *, key: bool = False) -> Any:
        self._check(event, depth)
        kind = type(event)
        if kind is yaml.ScalarEvent:
            return self._scalar(event, key)
        if kind is yaml.AliasEvent:
            raise AssertionError("refused by _check")
        tag = event.tag
        if tag is not None and tag != "!" and tag != _MAP_TAG and tag != _SEQ_TAG:
            return self._construct(self._compose(event, depth))
        # The loops read the common child, a plain or quoted scalar with neither tag nor
        # anchor whose text was seen before, in place: most events are such scalars.
        get = self._get
        plain = self._plain
        depth += 1
        shallow = depth < MAX_YAML_DEPTH
        scalar = yaml.ScalarEvent
        v: Any
        if kind is yaml.SequenceStartEvent:
            items: list[Any] = []
            end = yaml.SequenceEndEvent
            while True:
                event = get()
                kind = type(event)
                if kind is scalar and shallow and event.anchor is None and event.tag is None:
                    v = event.value
                    if event.implicit[0]:
                        v = plain.get(v, _UNSEEN)
                        if v is _UNSEEN:
                            v = self._scalar(event, False)
                    items.append(v)
                elif kind is end:
                    return items
                else:
                    items.append(self._node(event, depth))
        out: dict[Any, Any] = {}
        map_end = yaml.MappingEndEvent
        while True:
            event = get()
            if type(event) is map_end:
                return out
            mark = event.start_mark
            k = self._node(event, depth, key=True)
            fresh = False
            if not isinstance(k, Hashable):
                self._keep(
                    yaml.constructor.ConstructorError(None, None, "found an unhashable key", mark)
                )
            elif k in out:
                self._keep(FeintError(str(k), f"duplicate key at {_position(mark)}"))
            else:
                fresh = True
            event = get()
            if type(event) is scalar and shallow and event.anchor is None and event.tag is None:
                v = event.value
                if event.implicit[0]:
                    v = plain.get(v, _UNSEEN)
                    if v is _UNSEEN:
                        v = self._scalar(event, False)
            else:
                v = self._node(event, depth)
            if fresh:
                out[k] = v

    def _scalar(self, event: Any, key: bool) -> Any:
        value: str = event.value
        tag = event.tag
        if tag is None:
            if not event.implicit[0]:
                return value  # quoted
            try:
                return self._plain[value]
            except KeyError:
                pass
        if tag is None or tag == "!":
            tag = _RESOLVER.resolve(yaml.ScalarNode, value, event.implicit)  # type: ignore[no-untyped-call]
        if tag == _STR_TAG:
            out: Any = value
        elif tag == _INT_TAG and _DECIMAL_INT.fullmatch(value):
            out = int(value)
        elif tag == _FLOAT_TAG and _SIMPLE_FLOAT.fullmatch(value):
            out = float(value)
        elif tag == _MERGE_TAG and key:
            self._keep(_merge_refused(event.start_mark))
            return None
        elif tag == _VALUE_TAG and key:
            return value  # as SafeLoader reads a "=" key
        else:
            out = self._construct(self._compose(event, 0))
        if event.tag is None and tag != _MERGE_TAG and tag != _VALUE_TAG:
            self._plain[value] = out
        return out

    def _compose(self, event: Any, depth: int) -> yaml.Node:
        """The node of ``event`` and what it opens, tagged as SafeLoader's composer does."""
        self._check(event, depth)
        tag = event.tag
        start: Any = event.start_mark  # (libyaml's marks are of their own type)
        if type(event) is yaml.ScalarEvent:
            if tag is None or tag == "!":
                tag = _RESOLVER.resolve(  # type: ignore[no-untyped-call]
                    yaml.ScalarNode, event.value, event.implicit
                )
            return yaml.ScalarNode(
                tag,
                event.value,
                start,
                event.end_mark,  # type: ignore[arg-type, unused-ignore]
                style=event.style,  # type: ignore[arg-type, unused-ignore]
            )
        get = self._get
        if type(event) is yaml.SequenceStartEvent:
            if tag is None or tag == "!":
                tag = _SEQ_TAG
            items: list[Any] = []
            node: yaml.Node = yaml.SequenceNode(
                tag, items, start, None, flow_style=event.flow_style
            )
            event = get()
            while type(event) is not yaml.SequenceEndEvent:
                items.append(self._compose(event, depth + 1))
                event = get()
        else:
            if tag is None or tag == "!":
                tag = _MAP_TAG
            pairs: list[Any] = []
            node = yaml.MappingNode(tag, pairs, start, None, flow_style=event.flow_style)
            event = get()
            while type(event) is not yaml.MappingEndEvent:
                k = self._compose(event, depth + 1)
                pairs.append((k, self._compose(get(), depth + 1)))
                event = get()
        node.end_mark = event.end_mark
        return node


def load_yaml(text: str, *, where: str) -> Any:
    """The data of one YAML document, read strictly (see :class:`_EventReader`) from the
    events of libyaml's C parser, or of PyYAML's pure-Python parser where PyYAML was built
    without libyaml.

    The data are those ``yaml.safe_load`` gives, except that anchors, aliases, merge keys,
    duplicate keys and nesting deeper than :data:`MAX_YAML_DEPTH` are refused.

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
        At ``where`` with the line and column for bad syntax, anchors, aliases, merge keys or
        too deep nesting; at the key itself for a duplicate key.

    Examples
    --------
    >>> load_yaml("spacing: 60", where="scenario")
    {'spacing': 60}
    >>> load_yaml("a: &x 1\\nb: *x", where="scenario")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    feint.core.errors.FeintError: scenario: YAML aliases and anchors are not allowed (line 1, ...
    """
    parser: Any = None
    try:
        parser = _new_parser(text)  # (which checks the characters of the text)
        return _EventReader(parser).read()
    except _Refused as exc:
        raise FeintError(where, f"{exc.problem} ({_position(exc.mark)})") from None
    except yaml.MarkedYAMLError as exc:
        pos = _position(exc.problem_mark)
        raise FeintError(where, f"YAML syntax error at {pos}: {exc.problem}") from None
    except yaml.YAMLError as exc:
        raise FeintError(where, "YAML error: " + " ".join(str(exc).split())) from None
    finally:
        if parser is not None:
            parser.dispose()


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
