"""File writing shared by scenarios, plans and figures: never half a file."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path


def write_atomic(path: str | Path, write: Callable[[Path], object]) -> None:
    """Have ``write`` fill a temporary file in the same folder, then rename it to ``path``.
    The temporary name keeps the suffix, for writers that choose their format by it (Pyomo's
    ``.mps`` / ``.lp``, CP-SAT's ``.pb`` / ``.pbtxt``)."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(
        prefix=f".{path.name}.", suffix=path.suffix, dir=path.parent or Path(".")
    )
    os.close(fd)
    try:
        write(Path(tmp))
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text_atomic(path: str | Path, text: str) -> None:
    """Write a text file through a temporary name in the same folder, then rename it."""
    write_atomic(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))
