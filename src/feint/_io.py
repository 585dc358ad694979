"""File writing shared by scenarios, plans, figures, solver models, sweep results and tables:
never half a file."""

from __future__ import annotations

import os
import secrets
from collections.abc import Callable
from pathlib import Path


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
