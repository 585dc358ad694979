"""The method registry behind ``feint plan`` and :func:`plan`.

Each method module registers a :class:`Method`: a name, a one-line description, whether its
solver is available here, and a ``run`` function from a scenario and :class:`PlanOptions` to a
:class:`PlanOutcome`. Every outcome's plan has been through :func:`feint.check.finalize_plan`.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from feint.errors import FeintError
from feint.plan import Plan
from feint.scenario import Scenario

#: What a method found, as CONTRACT §4's exit codes need it.
Status = Literal["optimal", "feasible", "not_found", "infeasible"]


@dataclass(frozen=True)
class PlanOptions:
    """Options of ``feint plan`` shared by all methods; each method reads those it knows."""

    objective: Literal["time", "cost"] = "cost"
    seed: int = 0
    time_limit: float | None = None
    iterations: int | None = None
    workers: int | None = None
    gap: float = 1e-4
    subtours: Literal["cuts", "flow", "none"] = "cuts"
    warm_start: bool = False
    sum_bound: bool = False
    variant: Literal["band", "wave"] = "band"
    band: int = 0
    write_model: str | None = None
    progress: Callable[[float], None] | None = field(default=None, compare=False)


@dataclass(frozen=True)
class PlanOutcome:
    """A method's answer: the plan (None when there is none to present) and why it stopped.

    ``status`` is ``optimal``/``feasible`` with a feasible plan, ``not_found`` when the budget
    ran out without one (exit 3), ``infeasible`` when the method proved there is none (exit 4).
    """

    status: Status
    plan: Plan | None
    message: str = ""
    summary: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Method:
    name: str
    description: str
    run: Callable[[Scenario, PlanOptions], PlanOutcome]
    is_available: Callable[[], bool] = lambda: True
    #: suffixes ``--write-model`` may take: the model files this method can write (none for
    #: methods without a solver model)
    model_formats: tuple[str, ...] = ()


_REGISTRY: dict[str, Method] = {}
#: modules that register methods when imported
_METHOD_MODULES = ("feint.solvers.randomized", "feint.solvers.exact", "feint.solvers.recursive")


def register(method: Method) -> Method:
    _REGISTRY[method.name] = method
    return method


def methods() -> dict[str, Method]:
    """All registered methods by name."""
    for mod in _METHOD_MODULES:
        importlib.import_module(mod)
    return dict(_REGISTRY)


def plan(scenario: Scenario, method: str = "randomized", **options: Any) -> PlanOutcome:
    """Plan a mission with a registered method.

    Examples
    --------
    >>> from feint.scenario import load_scenario
    >>> out = plan(load_scenario("toy-game"), "randomized", iterations=2000, seed=1)
    >>> out.status, out.plan.feasible
    ('feasible', True)
    """
    table = methods()
    if method not in table:
        raise FeintError("--method", f"unknown method {method!r} (known: {', '.join(table)})")
    m = table[method]
    if not m.is_available():
        raise FeintError("--method", f"method {method!r} needs a solver that is not installed")
    try:
        opts = PlanOptions(**options)
    except TypeError as exc:
        raise FeintError("options", str(exc)) from None
    if opts.write_model is not None and not m.model_formats:
        with_model = ", ".join(n for n, k in _REGISTRY.items() if k.model_formats)
        raise FeintError("--write-model", f"method {m.name!r} has no solver model ({with_model})")
    return m.run(scenario, opts)


def check_model_file(path: str | Path, formats: tuple[str, ...], method: str) -> None:
    """``--write-model``, checked before any solving: a suffix the method writes, an existing
    folder."""
    p = Path(path)
    if p.suffix.lower() not in formats:
        raise FeintError(
            "--write-model", f"{path}: method {method!r} writes {' or '.join(formats)} files"
        )
    if not p.parent.is_dir():
        raise FeintError("--write-model", f"{path}: folder {str(p.parent)!r} does not exist")
