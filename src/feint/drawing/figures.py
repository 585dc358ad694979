"""Figures to files: the image format a path asks for, and a figure written atomically.

This module imports neither matplotlib nor the file layer when loaded, so that a command can
offer the formats and refuse a bad one before it draws (or flies) anything.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from feint.core.errors import FeintError

#: The image formats a figure is written in.
IMAGE_FORMATS = ("png", "svg", "pdf")


def image_format(path: str | Path, fmt: str | None = None, *, field: str = "path") -> str:
    """``fmt`` if given, else the suffix of ``path``, else png.

    Raises
    ------
    FeintError
        Not one of :data:`IMAGE_FORMATS`: naming ``fmt`` when it was given, else ``field``
        (the parameter that named ``path``).

    Examples
    --------
    >>> image_format("fig.SVG"), image_format("fig"), image_format("fig.png", "pdf")
    ('svg', 'png', 'pdf')
    """
    kind = (fmt or Path(path).suffix.lstrip(".") or "png").lower()
    if kind not in IMAGE_FORMATS:
        raise FeintError(
            "fmt" if fmt else field,
            f"unknown image format {kind!r} (one of {', '.join(IMAGE_FORMATS)})",
        )
    return kind


def write_figure(
    figure: Any, path: str | Path, fmt: str | None = None, *, dpi: int = 90, field: str = "path"
) -> Path:
    """Write a matplotlib ``figure`` to ``path`` in :func:`image_format`'s format, atomically
    (a reader sees the old file or the whole new one); returns the path.

    Raises
    ------
    FeintError
        A bad format (:func:`image_format`), or ``path`` cannot be written (naming ``field``).
    """
    from feint.core._io import write_atomic

    kind = image_format(path, fmt, field=field)
    out = Path(path)
    try:
        write_atomic(out, lambda tmp: figure.savefig(tmp, format=kind, dpi=dpi))
    except OSError as exc:
        raise FeintError(field, f"cannot write {out}: {exc.strerror}") from None
    return out


__all__ = ["IMAGE_FORMATS", "image_format", "write_figure"]
