"""The plan checker: every rule of ``docs/formats.md`` §2, the one checker of feint.

:func:`check_plan` applies every rule and lists each violation with the agent, the place and
the numbers. Every method's plan goes through it in
:func:`feint.planning.finish.finalize_plan`, which sets ``feasible`` from its verdict, so no
method can mark an invalid plan feasible.
"""

from __future__ import annotations

import itertools
import math
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from types import ModuleType
from typing import Any

from feint.core.arrays import plan_arrays
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.plan import AgentPath, Plan
from feint.core.report import Report, plain
from feint.core.scenario import Agent, Scenario
from feint.core.tolerances import EPS_S, POSITION_TOL_M


@dataclass(frozen=True)
class Violation:
    """One broken rule: ``kind`` is one of ``scenario``, ``fleet`` (more agents than the
    scenario's), ``node``, ``position``, ``source``, ``target``, ``order``, ``speed``,
    ``endurance``, ``reference``, ``area``, ``spacing``, ``flag``."""

    kind: str
    agent: str | None
    message: str

    def __str__(self) -> str:
        who = f"{self.agent}: " if self.agent else ""
        return f"{self.kind}: {who}{self.message}"


@dataclass(frozen=True)
class CheckReport(Report):
    """What :func:`check_plan` found: every violation, the spacing margin and each agent's
    airborne time."""

    violations: tuple[Violation, ...]
    #: smallest time gap at any shared non-exempt point between two agents (inf if none)
    spacing_margin: float
    airborne: tuple[float, ...]

    @property
    def rules_hold(self) -> bool:
        """All rules of docs/formats.md §2 hold (the ``feasible`` flag aside)."""
        return not any(v.kind != "flag" for v in self.violations)

    @property
    def valid(self) -> bool:
        """No violation at all, the ``feasible`` flag included: ``feint check`` exits 0."""
        return not self.violations

    def lines(self) -> list[str]:
        """One line per violation, ``kind: agent: message`` (docs/formats.md §2)."""
        return [str(v) for v in self.violations]

    def summary(self) -> str:
        """One line: valid or not, the count of violations, the airborne times and the
        spacing margin.

        Examples
        --------
        >>> CheckReport((), math.inf, (12.0, 9.5)).summary()
        'valid: 0 violations; airborne [12.0, 9.5] s; spacing margin none shared'
        """
        n = len(self.violations)
        times = ", ".join(f"{t:.1f}" for t in self.airborne)
        margin = (
            "none shared" if math.isinf(self.spacing_margin) else f"{self.spacing_margin:.2f} s"
        )
        verdict = "valid" if self.valid else "INVALID"
        return (
            f"{verdict}: {n} violation{'s' * (n != 1)}; airborne [{times}] s; "
            f"spacing margin {margin}"
        )

    def to_dict(self) -> dict[str, Any]:
        """``valid``, the ``violations`` (kind, agent, message), ``spacing_margin`` (null when
        no point is shared) and ``airborne``."""
        return {
            "valid": self.valid,
            "violations": [plain(v) for v in self.violations],
            "spacing_margin": None if math.isinf(self.spacing_margin) else self.spacing_margin,
            "airborne": list(self.airborne),
        }


def require_plan_of(
    scenario: Scenario, plan: Plan, *, valid: bool = False, doing: str = "nothing to draw"
) -> CheckReport:
    """The check of ``plan``, refusing a plan that is not one of ``scenario``: made for another
    scenario, or naming nodes it does not have; with ``valid``, also one that breaks any rule.

    The one place where "this plan belongs to this scenario" is decided, for every command
    that draws, flies or exports a plan.

    Raises
    ------
    FeintError
        At ``plan``, saying what is wrong and ``doing`` (what is therefore not done).
    """
    report = check_plan(scenario, plan)
    if valid and not report.valid:
        raise FeintError(
            "plan", f"breaks {len(report.violations)} rule(s) of the scenario (feint check)"
        )
    if any(v.kind == "scenario" for v in report.violations):
        raise FeintError("plan", f"is not a plan of {scenario.name}; {doing}")
    if any(v.kind == "node" for v in report.violations):
        raise FeintError("plan", f"names nodes the scenario does not have; {doing}")
    return report


def _piece_name(plan: Plan, agent: int, piece: int) -> str:
    wps = plan.agents[agent].waypoints
    j = piece // 2
    if piece % 2 == 0:
        return f"wait at {wps[j].node}"
    return f"leg {wps[j].node}->{wps[j + 1].node}"


def _plan_rules(scenario: Scenario, plan: Plan) -> list[Violation]:
    """``scenario``: the plan is for this scenario; ``fleet``: it flies no more agents than the
    scenario's fleet has."""
    out: list[Violation] = []
    if plan.scenario != scenario.name:
        out.append(
            Violation("scenario", None, f"plan is for {plan.scenario!r}, not {scenario.name!r}")
        )
    fleet = len(scenario.agents)
    if len(plan.agents) > fleet:
        # fewer agents may fly (the others stay on the ground), but more have no limits to
        # check them against; the extra ones are still checked with the first one's
        n = len(plan.agents)
        out.append(
            Violation(
                "fleet",
                None,
                f"plan flies {n} agents, the scenario's fleet has {fleet} "
                f"(check with --agents {n})",
            )
        )
    return out


def _waypoint_rules(
    scenario: Scenario, graph: EnvironmentGraph, path: AgentPath
) -> list[Violation]:
    """``node``: each waypoint names a node of the scenario; ``position``: at that node's
    coordinates; ``order``: it departs no earlier than it arrives."""
    out: list[Violation] = []
    for j, w in enumerate(path.waypoints):
        if w.node not in graph.index:
            out.append(Violation("node", path.name, f"waypoint {j}: unknown node {w.node!r}"))
            continue
        nx_, ny_ = scenario.nodes[w.node]
        off = math.hypot(w.x - nx_, w.y - ny_)
        if off > POSITION_TOL_M:
            out.append(
                Violation(
                    "position",
                    path.name,
                    f"waypoint {j} at ({w.x:.3f}, {w.y:.3f}) is {off:.3f} m from node "
                    f"{w.node} ({nx_:.3f}, {ny_:.3f})",
                )
            )
        if w.depart < w.arrive - EPS_S:
            out.append(
                Violation(
                    "order",
                    path.name,
                    f"waypoint {j} ({w.node}) departs at {w.depart:.3f} s before it "
                    f"arrives at {w.arrive:.3f} s",
                )
            )
    return out


def _end_rules(scenario: Scenario, k: int, path: AgentPath) -> list[Violation]:
    """``source``, ``target``: the agent starts at its launch node and ends at its recovery
    node (its type's own, else the scenario's source and target)."""
    wps = path.waypoints
    launch, recovery = _sites_of(scenario, k)
    out: list[Violation] = []
    if wps[0].node != launch:
        out.append(Violation("source", path.name, f"starts at {wps[0].node}, not at {launch}"))
    if wps[-1].node != recovery:
        out.append(Violation("target", path.name, f"ends at {wps[-1].node}, not at {recovery}"))
    return out


def _agent_of(scenario: Scenario, k: int) -> Agent:
    """The fleet's agent that judges the plan's agent ``k``: the one at that position, the
    first for agents beyond the fleet (reported as a ``fleet`` violation)."""
    fleet = scenario.agents
    return fleet[k] if k < len(fleet) else fleet[0]


def _sites_of(scenario: Scenario, k: int) -> tuple[str, str]:
    """Launch and recovery nodes of the plan's agent ``k`` (as :func:`_agent_of` matches)."""
    k = k if k < len(scenario.agents) else 0
    return scenario.launch_of(k), scenario.recovery_of(k)


def _speed_rule(agent: Agent, path: AgentPath) -> list[Violation]:
    """``speed``: no leg needs more than the agent's speed (with round-off slack)."""
    out: list[Violation] = []
    for a, b in itertools.pairwise(path.waypoints):
        d = math.hypot(b.x - a.x, b.y - a.y)
        dt = b.arrive - a.depart
        # allowed: d <= speed * dt, with round-off slack on both sides
        if d > agent.speed * dt + 1e-6 * (1.0 + d) + agent.speed * EPS_S:
            v = math.inf if dt <= 0 else d / dt
            out.append(
                Violation(
                    "speed",
                    path.name,
                    f"leg {a.node}->{b.node}: {d:.3f} m from {a.depart:.3f} s to "
                    f"{b.arrive:.3f} s needs {v:.3f} m/s > speed {agent.speed:g} m/s",
                )
            )
    return out


def _endurance_rule(agent: Agent, path: AgentPath) -> list[Violation]:
    """``endurance``: the airborne time is within the agent's endurance."""
    t_air = path.airborne
    if t_air > agent.endurance + EPS_S:
        return [
            Violation(
                "endurance", path.name, f"airborne {t_air:.3f} s > endurance {agent.endurance:g} s"
            )
        ]
    return []


def _without(plan: Plan, agents: Iterable[int], sensor: str) -> str:
    """``uav2, uav3 without 'ir'``: the agents whose observation does not count."""
    return f"{', '.join(plan.agents[k].name for k in agents)} without {sensor!r}"


def _reference_rules(
    scenario: Scenario, plan: Plan, sensors: Sequence[frozenset[str]]
) -> list[Violation]:
    """``reference``: every reference edge is flown by some agent, one carrying the
    reference's sensor when it requires one (``sensors[k]``: what plan agent k carries); an
    agent without it may fly the edge, but its pass does not count."""
    flown: dict[frozenset[str], dict[int, None]] = {}
    for k, ap in enumerate(plan.agents):
        for a, b in itertools.pairwise(ap.waypoints):
            flown.setdefault(frozenset((a.node, b.node)), {})[k] = None
    need = scenario.reference_sensor
    out: list[Violation] = []
    for eu, ev in scenario.reference_edges:
        by = flown.get(frozenset((eu, ev)), {})
        if not by:
            out.append(Violation("reference", None, f"reference edge {eu}-{ev} is not flown"))
        elif need is not None and not any(need in sensors[k] for k in by):
            out.append(
                Violation(
                    "reference",
                    plan.agents[next(iter(by))].name,
                    f"reference edge {eu}-{ev} requires sensor {need!r}: flown only by "
                    f"{_without(plan, by, need)}",
                )
            )
    return out


def _area_rules(
    scenario: Scenario, plan: Plan, sensors: Sequence[frozenset[str]]
) -> list[Violation]:
    """``area``: every area of interest is visited and loitered over long enough, by an agent
    carrying the area's sensor when it requires one (``sensors[k]``: what plan agent k
    carries); an agent without it may pass or wait there, but its wait does not count."""
    waits: dict[str, dict[int, float]] = {}
    for k, ap in enumerate(plan.agents):
        for w in ap.waypoints:
            at = waits.setdefault(w.node, {})
            at[k] = max(at.get(k, -math.inf), w.depart - w.arrive)
    out: list[Violation] = []
    for area in scenario.areas_of_interest:
        here = waits.get(area.node)
        if here is None:
            out.append(Violation("area", None, f"area of interest {area.node} is not visited"))
            continue
        need = area.sensor
        others = [k for k in here if need is not None and need not in sensors[k]]
        got = max((t for k, t in here.items() if k not in others), default=None)
        if got is not None and got >= area.loiter - EPS_S:
            continue
        who = plan.agents[others[0]].name if others else None
        if got is None:
            assert need is not None
            message = (
                f"area of interest {area.node} requires sensor {need!r}: visited only by "
                f"{_without(plan, others, need)}"
            )
        else:
            by = "" if need is None else f" by an agent carrying {need!r}"
            message = (
                f"area of interest {area.node}: longest wait{by} {got:.3f} s < loiter "
                f"{area.loiter:g} s"
            )
        out.append(Violation("area", who, message))
    return out


#: The most piece pairs the spacing rule tests in plain Python (:func:`_spacing_kernel`): the
#: pure twin's cost grows with the pairs, numba's start does not, and at this count the twin,
#: even where every pair's bounding boxes meet, still costs well under numba's start
#: (``benchmarks/bench_cli.py``).
PURE_SPACING_MAX_PAIRS = 30_000


def _spacing_kernel(waypoints: Sequence[int], numba_loaded: bool) -> ModuleType:
    """The module of :func:`feint._kernels.spacing.spacing_conflicts` to check a plan whose
    agents have ``waypoints`` waypoints each: the compiled kernel when numba is loaded already
    (``numba_loaded``) or the agents' pieces form more than :data:`PURE_SPACING_MAX_PAIRS`
    pairs, else its pure twin (:func:`feint._kernels._jit.pure_twin`), the same source run in
    plain Python, which spares a short command numba's start. Both give the same numbers.

    Examples
    --------
    >>> _spacing_kernel([65, 54], numba_loaded=False).__name__
    'feint._kernels._pure_spacing'
    """
    pieces = [max(2 * n - 3, 0) for n in waypoints]  # a move per leg, a wait between legs
    pairs = sum(p * q for p, q in itertools.combinations(pieces, 2))
    if numba_loaded or pairs > PURE_SPACING_MAX_PAIRS:
        import feint._kernels.spacing

        return feint._kernels.spacing
    from feint._kernels._jit import pure_twin

    return pure_twin("feint._kernels.spacing")


def _spacing_rule(
    scenario: Scenario, plan: Plan, graph: EnvironmentGraph
) -> tuple[float, list[Violation]]:
    """``spacing``: wherever two agents' paths share a point off the launch and recovery site,
    their times there differ by at least ΔT (the kernel
    :func:`feint._kernels.spacing.spacing_conflicts`, compiled or in plain Python as
    :func:`_spacing_kernel` picks); with the smallest such gap, infinite where no two agents
    fly."""
    if sum(1 for a in plan.agents if a.waypoints) < 2:
        return math.inf, []
    kernel = _spacing_kernel([len(a.waypoints) for a in plan.agents], "numba" in sys.modules)
    arr = plan_arrays(plan, graph)
    margin, conflicts = kernel.spacing_conflicts(
        arr.x, arr.y, arr.arrive, arr.depart, arr.start, scenario.spacing, graph.exempt_points()
    )
    out = [
        Violation(
            "spacing",
            plan.agents[ka].name,
            f"and {plan.agents[kb].name} share ({px:.2f}, {py:.2f}) only {gap:.3f} s "
            f"apart < spacing {scenario.spacing:g} s ({_piece_name(plan, ka, pa)}; "
            f"{_piece_name(plan, kb, pb)})",
        )
        for ka, pa, kb, pb, gap, px, py in conflicts
    ]
    return float(margin), out


def _flag_rule(plan: Plan, rules_hold: bool) -> list[Violation]:
    """``flag``: the plan's ``feasible`` says whether the rules hold."""
    if plan.feasible == rules_hold:
        return []
    why = (
        "feasible is true but rules are broken"
        if plan.feasible
        else "feasible is false but every rule holds"
    )
    return [Violation("flag", None, why)]


def check_plan(
    scenario: Scenario, plan: Plan, graph: EnvironmentGraph | None = None
) -> CheckReport:
    """Validate a plan against every rule of docs/formats.md §2.

    The rules in the order their violations are listed: the plan's scenario and fleet; per
    agent its waypoints (node, position, order), its ends (source, target), its legs' speed
    and its endurance; the reference and the areas of interest; the spacing; the flag.

    Parameters
    ----------
    scenario : Scenario
        The mission the plan claims to fly.
    plan : Plan
        The plan; its ``feasible`` flag is checked too (``flag`` violation).
    graph : EnvironmentGraph, optional
        The scenario's graph, when the caller has it already.

    Returns
    -------
    CheckReport
        Every violation, the spacing margin and each agent's airborne time.

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> from feint.core.plan import Plan
    >>> sc = load_scenario("toy-game")
    >>> report = check_plan(sc, Plan(sc.name, "manual", agents=()))
    >>> sorted({v.kind for v in report.violations})
    ['reference']
    """
    graph = graph if graph is not None else build_graph(scenario)
    out = _plan_rules(scenario, plan)
    airborne: list[float] = []
    known = True
    for k, ap in enumerate(plan.agents):
        agent = _agent_of(scenario, k)
        if not ap.waypoints:
            out.append(Violation("source", ap.name, "has no waypoints"))
            airborne.append(0.0)
            continue
        at_nodes = _waypoint_rules(scenario, graph, ap)
        known &= not any(v.kind == "node" for v in at_nodes)
        out += at_nodes + _end_rules(scenario, k, ap) + _speed_rule(agent, ap)
        out += _endurance_rule(agent, ap)
        airborne.append(ap.airborne)
    sensors = [_agent_of(scenario, k).sensors for k in range(len(plan.agents))]
    out += _reference_rules(scenario, plan, sensors) + _area_rules(scenario, plan, sensors)
    margin = math.inf
    if known and len(plan.agents) > 1:
        margin, conflicts = _spacing_rule(scenario, plan, graph)
        out += conflicts
    out += _flag_rule(plan, rules_hold=not out)
    return CheckReport(tuple(out), float(margin), tuple(airborne))


__all__ = ["CheckReport", "Violation", "check_plan", "require_plan_of"]
