"""Public names a package exports but loads only when first used (PEP 562), so that importing
the package stays cheap: ``feint`` itself, whose command line starts at once, and the packages
whose modules load heavy libraries (cvxpy, pyrosm).

Examples
--------
>>> ns = {"__name__": "demo"}
>>> getattr_, dir_ = lazy_exports(ns, {"sqrt": "math"})
>>> getattr_("sqrt")(9.0), "sqrt" in ns, dir_()
(3.0, True, ['__name__', 'sqrt'])
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping, MutableMapping
from typing import Any


def lazy_exports(
    namespace: MutableMapping[str, Any], exports: Mapping[str, str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The ``__getattr__`` and ``__dir__`` of the package whose globals are ``namespace``:
    ``exports`` maps each public name to the module that defines it (absolute, or relative to
    the package with a leading dot). A name is imported on first use and then kept in the
    package's globals."""
    package = namespace["__name__"]

    def __getattr__(name: str) -> Any:
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module, package), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted({*namespace, *exports})

    return __getattr__, __dir__


__all__ = ["lazy_exports"]
