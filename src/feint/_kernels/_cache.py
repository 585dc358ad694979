"""Keeping numba's on-disk cache of the kernels consistent with the sources they inline.

numba keys a cached function on its own source file only: a kernel that inlines a function of
another module, or reads a constant from one (numba freezes global values into the compiled
code), is loaded from the cache unchanged after that other module changed. Each kernel module
therefore defines a cached njit function returning the fingerprint of the sources it depends on
(computed at import, frozen into the code when it is compiled) and calls
:func:`drop_stale_cache` with it: when the cached value is not the current fingerprint, the
cache was written from other sources, and every kernel of the module is recompiled on demand.

Inlined code inlines in turn, so a module depends on the sources of the modules it imports and on
theirs: each kernel module lists them as ``SOURCES`` (:func:`dependency_sources`, which follows
the ``SOURCES`` of the modules it is given), and a test checks the list against its imports.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, MutableMapping
from pathlib import Path
from types import ModuleType
from typing import Any


def source_fingerprint(*paths: str | None) -> int:
    """A 63-bit fingerprint of the contents of the files ``paths`` (a module's ``__file__``)."""
    h = hashlib.sha256()
    for p in paths:
        assert p is not None
        h.update(Path(p).read_bytes())
    return int.from_bytes(h.digest()[:8], "little") >> 1


def dependency_sources(*modules: ModuleType) -> tuple[str, ...]:
    """The source files that code inlining functions or constants of ``modules`` depends on:
    each module's own file and, for a kernel module, the files in its ``SOURCES``, in a fixed
    order without repeats."""
    found: dict[str, None] = {}
    for module in modules:
        assert module.__file__ is not None
        for path in (*getattr(module, "SOURCES", ()), module.__file__):
            found[path] = None
    return tuple(found)


def drop_stale_cache(
    namespace: MutableMapping[str, Any], built_with: Callable[[], int], fingerprint: int
) -> None:
    """Drop the on-disk cache of every njit function defined in the module whose globals are
    ``namespace`` when ``built_with()`` — a cached njit function of that module returning the
    fingerprint of its dependencies — gives another value than ``fingerprint``.

    ``Dispatcher.recompile`` empties a function's cache index and recompiles what it has
    loaded (``built_with`` itself); the others compile afresh when first called. numba is
    imported only then: a pure twin (:func:`feint._kernels._jit.pure_twin`), whose
    ``built_with`` is plain Python, always gives the current fingerprint and never needs it.
    """
    if built_with() == fingerprint:
        return
    from numba.core.dispatcher import Dispatcher

    for obj in list(namespace.values()):
        if isinstance(obj, Dispatcher) and obj.py_func.__module__ == namespace["__name__"]:
            obj.recompile()
