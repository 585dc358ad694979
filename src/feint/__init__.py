"""feint: collaborative UAV path planning with deceptive strategies (after Root, MIT 2005).

The data flows one way: scenario → graph → model or generator → solver → result → plan →
check and metrics. The layers are subpackages (docs/architecture.md): :mod:`feint.core`,
:mod:`feint.evaluation`, :mod:`feint.planning`, :mod:`feint.study`, :mod:`feint.readwrite`,
:mod:`feint.drawing` and :mod:`feint.cli`. The public functions are importable from here, each
loaded when first used, so that ``import feint`` stays cheap:

>>> from feint import load_scenario, plan, check_plan
>>> sc = load_scenario("toy-game")
>>> out = plan(sc, "randomized", iterations=500, seed=2)
>>> check_plan(sc, out.plan).valid
True
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from feint.core.lazy import lazy_exports

__version__ = "0.1.0"

#: public name → the module that defines it
_EXPORTS: dict[str, str] = {
    "CheckReport": "feint.evaluation.check",
    "Violation": "feint.evaluation.check",
    "check_plan": "feint.evaluation.check",
    "StreetSpec": "feint.core.environment",
    "build_environment": "feint.core.environment",
    "FeintError": "feint.core.errors",
    "EnvironmentGraph": "feint.core.graph",
    "build_graph": "feint.core.graph",
    "METHODS": "feint.planning.methods",
    "Method": "feint.planning.methods",
    "methods": "feint.planning.methods",
    "plan": "feint.planning.methods",
    "solve": "feint.planning.methods",
    "correlations": "feint.evaluation.metrics",
    "plan_metrics": "feint.evaluation.metrics",
    "CpsatParams": "feint.core.params",
    "ExhaustiveParams": "feint.core.params",
    "GameParams": "feint.core.params",
    "MilpParams": "feint.core.params",
    "RandomizedSearchParams": "feint.core.params",
    "RecursiveParams": "feint.core.params",
    "AgentPath": "feint.core.plan",
    "Plan": "feint.core.plan",
    "Waypoint": "feint.core.plan",
    "read_plan": "feint.core.plan",
    "write_plan": "feint.core.plan",
    "SolveResult": "feint.core.result",
    "Status": "feint.core.result",
    "Termination": "feint.core.result",
    "Scenario": "feint.core.scenario",
    "load_scenario": "feint.core.scenario",
    "parse_scenario": "feint.core.scenario",
    "write_scenario": "feint.core.scenario",
    "finalize_plan": "feint.planning.finish",
}

if TYPE_CHECKING:
    from feint.core.environment import StreetSpec, build_environment
    from feint.core.errors import FeintError
    from feint.core.graph import EnvironmentGraph, build_graph
    from feint.core.params import (
        CpsatParams,
        ExhaustiveParams,
        GameParams,
        MilpParams,
        RandomizedSearchParams,
        RecursiveParams,
    )
    from feint.core.plan import AgentPath, Plan, Waypoint, read_plan, write_plan
    from feint.core.result import SolveResult, Status, Termination
    from feint.core.scenario import Scenario, load_scenario, parse_scenario, write_scenario
    from feint.evaluation.check import CheckReport, Violation, check_plan
    from feint.evaluation.metrics import correlations, plan_metrics
    from feint.planning.finish import finalize_plan
    from feint.planning.methods import METHODS, Method, methods, plan, solve


__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)


__all__ = [
    "METHODS",
    "AgentPath",
    "CheckReport",
    "CpsatParams",
    "EnvironmentGraph",
    "ExhaustiveParams",
    "FeintError",
    "GameParams",
    "Method",
    "MilpParams",
    "Plan",
    "RandomizedSearchParams",
    "RecursiveParams",
    "Scenario",
    "SolveResult",
    "Status",
    "StreetSpec",
    "Termination",
    "Violation",
    "Waypoint",
    "__version__",
    "build_environment",
    "build_graph",
    "check_plan",
    "correlations",
    "finalize_plan",
    "load_scenario",
    "methods",
    "parse_scenario",
    "plan",
    "plan_metrics",
    "read_plan",
    "solve",
    "write_plan",
    "write_scenario",
]
