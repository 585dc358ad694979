"""The method table behind ``feint plan`` and :func:`plan`.

Every method is one row of :data:`METHODS`: its name, a one-line description, its params class
(:mod:`feint.core.params`), the function that solves (imported only when the method runs, so that
listing methods or planning with one does not import the others' solvers) and the packages it
needs, which :meth:`Method.is_available` really imports.

Every method's solve function has the signature ``solve(scenario, params, graph) ->
SolveResult``: :func:`plan` builds the scenario's graph once and passes it down.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal, overload

from feint.core.errors import FeintError
from feint.core.params import PARAMS, Params
from feint.planning.exact.model_files import CPSAT_FORMATS, MILP_FORMATS
from feint.planning.fleet import require_one_type

if TYPE_CHECKING:
    # the table itself imports neither NumPy nor the scenario schema: `feint plan --help` and
    # `feint methods` read it
    from feint.core.graph import EnvironmentGraph
    from feint.core.result import SolveResult
    from feint.core.scenario import Scenario
    from feint.planning.exact.cpsat import CpsatStats
    from feint.planning.exact.milp import MilpStats
    from feint.planning.game.solve import GameStats
    from feint.planning.randomized.anneal import DeceptiveStats
    from feint.planning.randomized.paths import RandomizedStats
    from feint.planning.staged import StagedStats

SolveFn = Callable[["Scenario", Any, "EnvironmentGraph"], "SolveResult"]


@dataclass(frozen=True)
class Method:
    """One planning method."""

    name: str
    description: str
    #: ``module:function`` of its solve function
    entry: str
    #: packages it imports beyond the core ones
    requires: tuple[str, ...] = ()
    #: suffixes ``--write-model`` may take (none for methods without a solver model)
    model_formats: tuple[str, ...] = ()

    @property
    def params(self) -> type[Params]:
        return PARAMS[self.name]

    def is_available(self) -> bool:
        """Whether the packages the method needs import here."""
        for name in self.requires:
            try:
                importlib.import_module(name)
            except ImportError:
                return False
        return True

    def solver(self) -> SolveFn:
        module, func = self.entry.split(":")
        fn: SolveFn = getattr(importlib.import_module(module), func)
        return fn


#: the method ``feint plan``, ``feint evaluate`` and :func:`plan` run when none is named
DEFAULT_METHOD = "randomized"

METHODS: dict[str, Method] = {
    m.name: m
    for m in (
        Method(
            "randomized",
            "the mixed strategy (thesis §3.3), by one of two generators: the annealer, which "
            "flies every route in random order (score disclosure, the default), or Algorithm "
            "3.1 scored by eq. 3.1 as the thesis wrote it (score thesis)",
            "feint.planning.randomized:solve",
        ),
        Method(
            "milp",
            "Models 2.2 + 2.3 (thesis §2.4): Pyomo + HiGHS, lazy subtour cuts",
            "feint.planning.exact.milp:solve",
            requires=("pyomo.environ", "highspy"),
            model_formats=MILP_FORMATS,
        ),
        Method(
            "cpsat",
            "Problems 1/2 with OR-Tools CP-SAT (add_circuit per agent) + Model 2.3",
            "feint.planning.exact.cpsat:solve",
            requires=("ortools.sat.python.cp_model", "pyomo.environ", "highspy"),
            model_formats=CPSAT_FORMATS,
        ),
        Method(
            "recursive",
            "Algorithm 2.2 band (or --variant wave: 2.1), thesis §2.3; N = 2, 3",
            "feint.planning.recursive:solve_recursive",
            requires=("pyomo.environ", "highspy"),
        ),
        Method(
            "exhaustive",
            "all staged walk sets of a tiny instance: true min–max of totals",
            "feint.planning.exhaustive:solve",
            requires=("pyomo.environ", "highspy"),
        ),
        Method(
            "game",
            "a flight drawn from the exact game's equilibrium mixture (thesis §3.2, cvxpy); "
            "small scenarios only",
            "feint.planning.game.solve:solve",
            requires=("cvxpy", "pyomo.environ", "highspy"),
        ),
    )
}


def methods() -> dict[str, Method]:
    """All methods by name."""
    return dict(METHODS)


def get_method(name: str) -> Method:
    """The method called ``name``; an unknown or unavailable one is bad input (``method``)."""
    if name not in METHODS:
        raise FeintError("method", f"unknown method {name!r} (known: {', '.join(METHODS)})")
    m = METHODS[name]
    if not m.is_available():
        raise FeintError(
            "method",
            f"method {name!r} needs {', '.join(r.split('.')[0] for r in m.requires)}, "
            "which is not installed",
        )
    return m


def make_params(method: str, **options: Any) -> Params:
    """The params of ``method`` from keyword options, checked (bad values: exit 2)."""
    m = get_method(method)
    if options.get("write_model") is not None and not m.model_formats:
        with_model = ", ".join(n for n, k in METHODS.items() if k.model_formats)
        raise FeintError("write_model", f"method {m.name!r} has no solver model ({with_model})")
    params: Params = m.params.from_options(method, options)
    return params


@overload
def plan(  # the score picks the generator, and so its record
    scenario: Scenario,
    method: Literal["randomized"],
    graph: EnvironmentGraph | None = None,
    *,
    score: Literal["thesis"],
    **options: Any,
) -> SolveResult[RandomizedStats]: ...
@overload
def plan(
    scenario: Scenario,
    method: Literal["randomized"] = "randomized",
    graph: EnvironmentGraph | None = None,
    **options: Any,
) -> SolveResult[DeceptiveStats]: ...
@overload
def plan(
    scenario: Scenario,
    method: Literal["milp"],
    graph: EnvironmentGraph | None = None,
    **options: Any,
) -> SolveResult[MilpStats]: ...
@overload
def plan(
    scenario: Scenario,
    method: Literal["cpsat"],
    graph: EnvironmentGraph | None = None,
    **options: Any,
) -> SolveResult[CpsatStats]: ...
@overload
def plan(
    scenario: Scenario,
    method: Literal["recursive", "exhaustive"],
    graph: EnvironmentGraph | None = None,
    **options: Any,
) -> SolveResult[StagedStats]: ...
@overload
def plan(
    scenario: Scenario,
    method: Literal["game"],
    graph: EnvironmentGraph | None = None,
    **options: Any,
) -> SolveResult[GameStats]: ...
@overload
def plan(
    scenario: Scenario,
    method: str,
    graph: EnvironmentGraph | None = None,
    **options: Any,
) -> SolveResult: ...
def plan(
    scenario: Scenario,
    method: str = DEFAULT_METHOD,
    graph: EnvironmentGraph | None = None,
    **options: Any,
) -> SolveResult:
    """Plan a mission with a method; its options are the fields of its params class.

    The scenario's graph is built once here (or given) and passed down to every step. The
    result is typed by the method's own record: ``plan(sc, "randomized")`` is a
    ``SolveResult[DeceptiveStats]`` (the annealer), with ``score="thesis"`` a
    ``SolveResult[RandomizedStats]`` (Algorithm 3.1).

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> out = plan(load_scenario("toy-game"), "randomized", iterations=2000, seed=1)
    >>> str(out.status), out.plan.feasible
    ('feasible', True)
    """
    params = make_params(method, **options)
    return solve(scenario, method, params, graph)


def solve(
    scenario: Scenario,
    method: str,
    params: Params,
    graph: EnvironmentGraph | None = None,
) -> SolveResult:
    """Run ``method`` with ready-made params. A method that times walks as straight flights
    inside (every one but ``randomized``, whose kernels time legs by the vehicles) runs within
    the endurance the vehicles' turns leave (:func:`feint.planning.endurance.solve_in_rounds`)."""
    m = get_method(method)
    if not isinstance(params, m.params):
        raise FeintError("params", f"method {method!r} takes {m.params.__name__}")
    require_one_type(scenario, m.name)  # a mixed fleet the method does not plan for: exit 2
    if graph is None:
        from feint.core.graph import build_graph

        graph = build_graph(scenario)
    if method == "randomized":
        return m.solver()(scenario, params, graph)
    from feint.planning.endurance import solve_in_rounds

    return solve_in_rounds(scenario, params, graph, m.solver())
