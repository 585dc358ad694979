"""feint: collaborative UAV path planning with deceptive strategies (after Root, MIT 2005).

The data flows one way: scenario → graph → model or generator → solver → result → plan →
check and metrics. The public functions:

>>> from feint import load_scenario, plan, check_plan
>>> sc = load_scenario("toy-game")
>>> out = plan(sc, "randomized", iterations=500, seed=2)
>>> check_plan(sc, out.plan).valid
True
"""

from __future__ import annotations

__version__ = "0.1.0"

from feint.core.environment import StreetSpec, build_environment
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import (
    CpsatParams,
    ExhaustiveParams,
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

__all__ = [
    "METHODS",
    "AgentPath",
    "CheckReport",
    "CpsatParams",
    "EnvironmentGraph",
    "ExhaustiveParams",
    "FeintError",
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
