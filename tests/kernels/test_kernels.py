"""The kernel modules' numba cache follows the sources they depend on (feint._kernels._cache)."""

from __future__ import annotations

import ast
import importlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from numba import njit
from numba.core.dispatcher import Dispatcher

import feint._kernels
from feint._kernels import _cache, spacing, stream


@njit
def _here() -> int:
    return 1


def test_a_stale_cache_is_dropped_for_the_module_only(monkeypatch: pytest.MonkeyPatch) -> None:
    """With the fingerprint it was compiled with, nothing is recompiled; with another, every
    njit function defined in the module is, and none it merely imported."""
    recompiled: list[str] = []
    monkeypatch.setattr(Dispatcher, "recompile", lambda self: recompiled.append(self.__name__))
    ns = {"__name__": __name__, "_here": _here, "seed_state": stream.seed_state}
    _cache.drop_stale_cache(ns, lambda: 7, 7)
    assert recompiled == []
    _cache.drop_stale_cache(ns, lambda: 7, 8)
    assert recompiled == ["_here"]


_PROBE = """
import numpy as np
from feint._kernels.spacing import spacing_conflicts
# two agents meeting only at (0, 0), 1e-7 s less than the spacing apart: no conflict within
# EPS_S = 1e-6 of it, a conflict with EPS_S = 1e-9
x = np.array([-10.0, 0.0, 0.0, 0.0]); y = np.array([0.0, 0.0, -10.0, 0.0])
arrive = np.array([0.0, 1.0, 0.0, 61.0 - 1e-7]); depart = arrive.copy()
start = np.array([0, 2, 4]); ex = np.array([[50.0, 50.0], [60.0, 60.0]])
print(len(spacing_conflicts(x, y, arrive, depart, start, 60.0, ex)[1]))
"""


@pytest.mark.slow
def test_a_change_of_the_tolerances_reaches_the_cached_kernels(tmp_path: Path) -> None:
    """In a copy of the package: compile and cache a kernel, change EPS_S in feint.core.tolerances
    alone, and the kernel (loaded in a new process) uses the new value."""
    src = Path(spacing.__file__).parents[2]
    shutil.copytree(src / "feint", tmp_path / "feint", ignore=shutil.ignore_patterns("__pycache__"))
    env = {**os.environ, "PYTHONPATH": str(tmp_path)}
    env.pop("NUMBA_CACHE_DIR", None)

    def probe() -> str:
        run = subprocess.run(
            [sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, check=True
        )
        return run.stdout.strip()

    assert probe() == "0"
    assert probe() == "0"  # now from the cache
    tol = tmp_path / "feint" / "core" / "tolerances.py"
    tol.write_text(tol.read_text().replace("EPS_S = 1e-6", "EPS_S = 1e-9"))
    assert probe() == "1"


KERNELS = Path(feint._kernels.__file__).parent


def _imported_modules(path: Path) -> set[str]:
    """The feint modules a source file imports from (a name imported from a package is taken
    for the submodule it names, when it is one), the helpers that build and cache the kernels
    left out: no kernel inlines their code."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("feint"):
            assert node.module is not None
            for alias in node.names:
                sub = f"{node.module}.{alias.name}"
                try:
                    importlib.import_module(sub)
                    found.add(sub)
                except ImportError:
                    found.add(node.module)
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("feint")}
    return found - {"feint._kernels._cache", "feint._kernels._jit"}


@pytest.mark.parametrize(
    "name", sorted(p.stem for p in KERNELS.glob("*.py") if not p.stem.startswith("_"))
)
def test_every_kernel_module_fingerprints_what_it_inlines(name: str) -> None:
    """A kernel module's SOURCES hold every module it imports and, for a kernel module among
    them, that one's SOURCES (inlined code inlines in turn), and its cache fingerprint is theirs:
    a change to any source its compiled code was built from drops its cache."""
    module = importlib.import_module(f"feint._kernels.{name}")
    own = set(module.SOURCES)
    for dep_name in _imported_modules(KERNELS / f"{name}.py"):
        dep = importlib.import_module(dep_name)
        assert dep.__file__ in own, f"{name} imports {dep_name} without fingerprinting it"
        missing = set(getattr(dep, "SOURCES", ())) - own
        assert not missing, f"{name} inlines {dep_name}, which depends on {sorted(missing)}"
    assert _cache.source_fingerprint(*module.SOURCES) == module._DEPENDENCIES
    assert module._built_with() == module._DEPENDENCIES
