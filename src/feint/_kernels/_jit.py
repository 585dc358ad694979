"""The ``njit`` of the kernel modules, and their pure twins: one source, two executions.

A kernel module is numba code, but numba's start costs more than what a short command does with
it: importing numba and initialising its CPU target take most of a second, where checking the
spacing of a plan takes milliseconds. So a kernel module decorates its functions with this
module's :func:`njit` rather than numba's, and :func:`pure_twin` can execute the same source
file a second time, as a separate module object, in which :func:`njit` leaves every function as
it is: the twin runs in plain Python and NumPy without importing numba. The source stays the one
implementation (of the spacing rule, say) and both executions compute in IEEE doubles, so the
twin and the compiled kernel give the same answers; the twin is only slower per call, which
suits small inputs in a process that has not loaded numba.

Everything a kernel module imports at its top level is shared by both executions and must not
import numba itself (:mod:`feint._kernels._cache` imports it only to drop a stale cache, which
the twin never has).
"""

from __future__ import annotations

import importlib.util
import sys
import threading
from collections.abc import Callable
from types import FunctionType, ModuleType
from typing import Any, TypeVar, overload

_F = TypeVar("_F", bound=Callable[..., Any])

#: The names of the pure twins loaded or being loaded: their functions stay plain Python.
_PURE: set[str] = set()
_TWINS: dict[str, ModuleType] = {}
_LOCK = threading.Lock()


@overload
def njit(fn: _F, /) -> _F: ...


@overload
def njit(*args: Any, **kwargs: Any) -> Callable[[_F], _F]: ...


def njit(*args: Any, **kwargs: Any) -> Any:
    """numba's ``njit`` with the same arguments (``@njit``, ``@njit(cache=True, nogil=True)``,
    ``@njit(signature)``), except in a pure twin (:func:`pure_twin`), where it returns the
    function unchanged. numba is imported when the first function of a kernel module that is
    not a twin is decorated. Typed as giving back the function it decorates (numba has no type
    hints): a kernel is called as that function is."""
    if len(args) == 1 and isinstance(args[0], FunctionType) and not kwargs:
        return _decorate(args[0], (), {})
    return lambda fn: _decorate(fn, args, kwargs)


def _decorate(fn: Callable[..., Any], args: tuple[Any, ...], kwargs: dict[str, Any]) -> Any:
    """``fn`` itself when it is defined in a pure twin, else ``numba.njit(*args, **kwargs)(fn)``."""
    if fn.__module__ in _PURE:
        return fn
    import numba

    return numba.njit(*args, **kwargs)(fn)


def twin_name(module_name: str) -> str:
    """The private name a kernel module's pure twin is registered under in ``sys.modules``:
    ``feint._kernels.spacing`` → ``feint._kernels._pure_spacing``."""
    parent, _, leaf = module_name.rpartition(".")
    return f"{parent}._pure_{leaf}"


def pure_twin(module_name: str) -> ModuleType:
    """The kernel module ``module_name`` (``"feint._kernels.spacing"``) executed from its own
    source file with every :func:`njit` function left in plain Python: a separate module object,
    loaded once (thread-safe) and registered as :func:`twin_name`. The compiled module is not
    imported, nor is numba.

    Examples
    --------
    >>> spacing = pure_twin("feint._kernels.spacing")
    >>> spacing.__name__
    'feint._kernels._pure_spacing'
    >>> spacing.gap_from_offsets(2.0, 5.0, 0.0, 0.0, 1.0, 1.0)
    (2.0, 0.0, 0.0)
    """
    with _LOCK:
        twin = _TWINS.get(module_name)
        if twin is not None:
            return twin
        spec = importlib.util.find_spec(module_name)
        if spec is None or spec.origin is None:
            raise ModuleNotFoundError(f"no kernel module {module_name}", name=module_name)
        name = twin_name(module_name)
        twin_spec = importlib.util.spec_from_file_location(name, spec.origin)
        assert twin_spec is not None and twin_spec.loader is not None
        twin = importlib.util.module_from_spec(twin_spec)
        _PURE.add(name)
        sys.modules[name] = twin
        try:
            twin_spec.loader.exec_module(twin)
        except BaseException:
            del sys.modules[name]
            _PURE.discard(name)
            raise
        _TWINS[module_name] = twin
        return twin


__all__ = ["njit", "pure_twin", "twin_name"]
