"""Scenario files (docs/formats.md §1): the environment graph of thesis §2.2 and the mission on it.

A scenario is read from YAML, checked against every rule of the contract and the extra rules below,
and held as an immutable :class:`Scenario`. Errors name the field path and the value at fault
(``deception_routes[2][4]: unknown node 'd9'``) and raise :class:`~feint.core.errors.FeintError`.

Rules checked beyond the contract's (thesis §2.2, §3.2):

* consecutive reference nodes are street edges (E1) and the reference is a simple path, so that
  the distance ``s`` along it (docs/formats.md §3) is well defined;
* deception routes (E_d ⊂ Em \\ p_r) are simple paths over military streets that share no edge
  with the reference;
* areas of interest are distinct nodes with loiter ≥ 0;
* speed and endurance > 0, spacing ≥ 0, a_r ≥ 1, a_d ≤ 0, adjacency_radius > 0 or null;
* ``stages`` name each node at most once;
* unknown keys are rejected at every level, duplicate YAML keys, anchors and aliases too.

Two optional fields extend the contract without changing it: ``edge_costs`` (explicit Problem 2
costs c_ij of some edges, used for the three-stage example of thesis Fig 2-13) and, inside
``agents``, nothing new yet: agents are held one by one internally (:class:`Agent`) so that mixed
fleets can be added later.
"""

from __future__ import annotations

import io
import itertools
import math
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any, Literal

import yaml
from pydantic import Field, ValidationError

from feint.core._io import StrictModel, load_yaml, read_text, schema_error, write_text_atomic
from feint.core.errors import FeintError

FORMAT = "feint-scenario/1"
#: What a scenario ``name`` may be.
NAME_RE = re.compile(r"^[a-z0-9-]+$")

Edge = tuple[str, str]


def edge_key(u: str, v: str) -> frozenset[str]:
    """The undirected edge {u, v} as a hashable key."""
    return frozenset((u, v))


# ---------------------------------------------------------------------------------------------
# The immutable scenario


@dataclass(frozen=True)
class Street:
    """A street polyline of E1 (thesis §2.2): consecutive nodes are street edges."""

    nodes: tuple[str, ...]
    military: bool = False
    name: str | None = None


@dataclass(frozen=True)
class AreaOfInterest:
    """A vertex of V_A with its loiter time t_v in seconds (thesis §2.2)."""

    node: str
    loiter: float


@dataclass(frozen=True)
class Agent:
    """One UAV: cruise speed (m/s) and endurance T_max (airborne seconds)."""

    name: str
    speed: float
    endurance: float


@dataclass(frozen=True)
class Airframe:
    """The fleet's kinematic vehicle for the flight check of thesis §4.2
    (:mod:`feint.evaluation.fly`): ``point-mass`` (holds at waits, like a multirotor) or ``dubins``
    (circles, like a fixed wing), a turn-rate limit in degrees per second or a lateral-acceleration
    limit in m/s² (turn rate = a / speed), and the acceptance radius of a waypoint in metres."""

    model: str = "point-mass"
    turn_rate: float | None = None
    lateral_acceleration: float | None = None
    accept: float | None = None

    def turn_rate_at(self, speed: float) -> float | None:
        """The turn-rate limit in degrees per second at ``speed`` (None when unset)."""
        if self.lateral_acceleration is not None:
            return math.degrees(self.lateral_acceleration / speed)
        return self.turn_rate


@dataclass(frozen=True)
class Altitude:
    """Cruise altitudes above the launch site (m): agent i flies ``cruise`` (one for all, or
    one per agent, the last for agents beyond the list) plus i × ``stack``, so that agents
    stacked apart in height are separated vertically as well as by ΔT."""

    cruise: tuple[float, ...]
    stack: float = 0.0

    def base(self, agent: int) -> float:
        """The cruise altitude given for the agent at index ``agent`` (from 0), before stacking."""
        return self.cruise[min(agent, len(self.cruise) - 1)]


@dataclass(frozen=True)
class FragmentLengths:
    """A distribution over fragment edge counts (P_r or P_d of thesis §3.3.2)."""

    lengths: tuple[int, ...]
    probabilities: tuple[float, ...]

    @classmethod
    def uniform(cls, low: int, high: int) -> FragmentLengths:
        n = high - low + 1
        return cls(tuple(range(low, high + 1)), tuple([1.0 / n] * n))

    def to_yaml(self) -> Any:
        lo, hi = self.lengths[0], self.lengths[-1]
        if self == FragmentLengths.uniform(lo, hi):
            return [lo, hi]
        return {k: p for k, p in zip(self.lengths, self.probabilities, strict=True)}


@dataclass(frozen=True)
class RandomizedParams:
    """Parameters of Algorithm 3.1 (thesis §3.3.2); defaults are those of §3.4."""

    reference_fragment_edges: FragmentLengths = field(
        default_factory=lambda: FragmentLengths.uniform(4, 6)
    )
    deception_fragment_edges: FragmentLengths = field(
        default_factory=lambda: FragmentLengths.uniform(4, 6)
    )
    deception_probability: float = 0.6
    budget_seconds: float | None = 10.0
    budget_iterations: int | None = None


@dataclass(frozen=True)
class Scenario:
    """An immutable mission on an environment graph (docs/formats.md §1, thesis §2.2).

    Build one with :func:`load_scenario`, :func:`parse_scenario` or
    :func:`feint.core.environment.build_environment`; all three validate.
    """

    name: str
    nodes: Mapping[str, tuple[float, float]]
    agents: tuple[Agent, ...]
    source: str
    target: str
    description: str | None = None
    origin: tuple[float, float] | None = None
    streets: tuple[Street, ...] = ()
    reference_route: tuple[str, ...] = ()
    deception_routes: tuple[tuple[str, ...], ...] = ()
    areas_of_interest: tuple[AreaOfInterest, ...] = ()
    spacing: float = 0.0
    cost_reference: float = 1.0
    cost_deception: float = 0.0
    adjacency_radius: float | None = None
    stages: tuple[tuple[str, ...], ...] | None = None
    randomized: RandomizedParams = field(default_factory=RandomizedParams)
    edge_costs: Mapping[frozenset[str], float] = field(default_factory=lambda: MappingProxyType({}))
    altitude: Altitude | None = None
    airframe: Airframe | None = None

    # --- derived views (cheap; computed on demand) ---
    @property
    def node_ids(self) -> tuple[str, ...]:
        return tuple(self.nodes)

    @property
    def street_edges(self) -> frozenset[frozenset[str]]:
        """E1 as undirected node pairs."""
        return frozenset(
            edge_key(a, b) for st in self.streets for a, b in zip(st.nodes, st.nodes[1:])
        )

    @property
    def military_edges(self) -> frozenset[frozenset[str]]:
        """Em ⊂ E1."""
        return frozenset(
            edge_key(a, b)
            for st in self.streets
            if st.military
            for a, b in zip(st.nodes, st.nodes[1:])
        )

    @property
    def reference_edges(self) -> tuple[Edge, ...]:
        """The edges of p_r in route order."""
        r = self.reference_route
        return tuple(itertools.pairwise(r))

    @property
    def agent_count(self) -> int:
        return len(self.agents)

    def with_agent_count(self, count: int) -> Scenario:
        """The same mission flown by ``count`` agents like the first one (``--agents N``)."""
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise FeintError("agents.count", f"must be an integer >= 1, got {count!r}")
        template = self.agents[0]
        agents = tuple(replace(template, name=f"uav{i + 1}") for i in range(count))
        return replace(self, agents=agents)

    def with_endurance(self, endurance: float) -> Scenario:
        """The same mission with every agent's endurance set to ``endurance`` (seconds)."""
        if (
            isinstance(endurance, bool)
            or not isinstance(endurance, (int, float))
            or not (endurance > 0)
        ):
            raise FeintError("agents.endurance", f"must be > 0, got {endurance!r}")
        return replace(
            self, agents=tuple(replace(a, endurance=float(endurance)) for a in self.agents)
        )

    def routes(self) -> list[tuple[str, tuple[str, ...]]]:
        """Observed routes of docs/formats.md §3: ``reference`` then ``deception-1``, … in file
        order."""
        out: list[tuple[str, tuple[str, ...]]] = []
        if self.reference_route:
            out.append(("reference", self.reference_route))
        out.extend((f"deception-{i + 1}", r) for i, r in enumerate(self.deception_routes))
        return out


# ---------------------------------------------------------------------------------------------
# Raw schema (structure and types); the rules of each section follow in _build


class _RawStreet(StrictModel):
    nodes: list[str] = Field(min_length=2)
    military: bool = False
    name: str | None = None


class _RawArea(StrictModel):
    node: str
    loiter: float


class _RawVehicle(StrictModel):
    model: Literal["point-mass", "dubins"] = "point-mass"
    turn_rate: float | None = None
    lateral_acceleration: float | None = None
    accept: float | None = None


class _RawAgents(StrictModel):
    count: int
    speed: float
    endurance: float
    vehicle: _RawVehicle | None = None


class _RawAltitude(StrictModel):
    cruise: float | list[float]
    stack: float = 0.0


class _RawCosts(StrictModel):
    reference: float = 1.0
    deception: float = 0.0


class _RawOrigin(StrictModel):
    lat: float
    lon: float


class _RawBudget(StrictModel):
    seconds: float | None = None
    iterations: int | None = None


class _RawRandomized(StrictModel):
    reference_fragment_edges: Any = None
    deception_fragment_edges: Any = None
    deception_probability: float = 0.6
    budget: _RawBudget | None = None


class _RawEdgeCost(StrictModel):
    edge: list[str] = Field(min_length=2, max_length=2)
    cost: float


class _RawScenario(StrictModel):
    format: Literal["feint-scenario/1"]
    name: str
    description: str | None = None
    origin: _RawOrigin | None = None
    altitude: _RawAltitude | None = None
    nodes: dict[str, list[float]] = Field(min_length=1)
    streets: list[_RawStreet] = Field(default_factory=list)
    reference: list[str] | None = None
    deception_routes: list[list[str]] = Field(default_factory=list)
    areas_of_interest: list[_RawArea] = Field(default_factory=list)
    source: str | None = None
    target: str | None = None
    agents: _RawAgents
    spacing: float = 0.0
    costs: _RawCosts = _RawCosts()
    adjacency_radius: float | None = None
    stages: list[list[str]] | None = None
    randomized: _RawRandomized = _RawRandomized()
    edge_costs: list[_RawEdgeCost] = Field(default_factory=list)


# ---------------------------------------------------------------------------------------------
# Semantic validation: one check per section of the file, run in the order of the sections
# above; the first rule broken is the error reported.

#: Why a route may not take an edge (None: it may), for :func:`_check_simple_path`.
EdgeRule = Callable[[frozenset[str]], str | None]


def _check_known(nodes: Mapping[str, Any], ids: Iterable[str], where: str) -> None:
    for j, n in enumerate(ids):
        if n not in nodes:
            raise FeintError(f"{where}[{j}]", f"unknown node {n!r}")


def _check_simple_path(
    nodes: Mapping[str, Any], route: Sequence[str], where: str, repeat: str, edge_rule: EdgeRule
) -> None:
    """A route of at least two known nodes, none of them twice (so that the distance ``s``
    along it is well defined), whose every step is an edge ``edge_rule`` allows.

    ``repeat`` words the error of a node met again: ``node 'r0' <repeat> reference[0]``.
    """
    if len(route) < 2:
        raise FeintError(where, f"needs at least two nodes, got {list(route)!r}")
    _check_known(nodes, route, where)
    seen: dict[str, int] = {}
    for j, n in enumerate(route):
        if n in seen:
            raise FeintError(f"{where}[{j}]", f"node {n!r} {repeat} {where}[{seen[n]}]")
        seen[n] = j
        if j:
            broken = edge_rule(edge_key(route[j - 1], n))
            if broken is not None:
                raise FeintError(f"{where}[{j}]", f"{route[j - 1]!r}-{n!r} {broken}")


def _check_name(raw: _RawScenario) -> None:
    if not NAME_RE.match(raw.name):
        raise FeintError("name", f"must match [a-z0-9-]+, got {raw.name!r}")


def _nodes(raw: _RawScenario) -> dict[str, tuple[float, float]]:
    nodes: dict[str, tuple[float, float]] = {}
    for nid, xy in raw.nodes.items():
        if nid == "":
            raise FeintError("nodes", "node ids must be non-empty strings")
        if len(xy) != 2:
            raise FeintError(f"nodes.{nid}", f"expected [east, north], got {xy!r}")
        nodes[nid] = (float(xy[0]), float(xy[1]))
    return nodes


def _streets(raw: _RawScenario, nodes: Mapping[str, Any]) -> tuple[Street, ...]:
    """E1 as polylines; a street may pass a node twice, but never stay on it."""
    streets: list[Street] = []
    for i, st in enumerate(raw.streets):
        where = f"streets[{i}].nodes"
        _check_known(nodes, st.nodes, where)
        for j in range(1, len(st.nodes)):
            if st.nodes[j] == st.nodes[j - 1]:
                raise FeintError(f"{where}[{j}]", f"repeats the previous node {st.nodes[j]!r}")
        streets.append(Street(tuple(st.nodes), st.military, st.name))
    return tuple(streets)


def _edges(route: Sequence[str]) -> set[frozenset[str]]:
    return {edge_key(a, b) for a, b in itertools.pairwise(route)}


def _reference(
    raw: _RawScenario, nodes: Mapping[str, Any], streets: Sequence[Street]
) -> tuple[str, ...]:
    """p_r: a simple path over street edges (E1)."""
    if raw.reference is None:
        return ()
    street_edges = {e for s in streets for e in _edges(s.nodes)}
    _check_simple_path(
        nodes,
        raw.reference,
        "reference",
        "already at",
        lambda e: None if e in street_edges else "is not a street edge",
    )
    return tuple(raw.reference)


def _deception_routes(
    raw: _RawScenario,
    nodes: Mapping[str, Any],
    streets: Sequence[Street],
    reference: Sequence[str],
) -> tuple[tuple[str, ...], ...]:
    """E_d ⊂ Em \\ p_r: simple paths over military street edges that are not the reference's."""
    military = {e for s in streets if s.military for e in _edges(s.nodes)}
    ref_edges = _edges(reference)

    def rule(e: frozenset[str]) -> str | None:
        if e not in military:
            return "is not a military street edge"
        return "is an edge of the reference" if e in ref_edges else None

    for i, route in enumerate(raw.deception_routes):
        _check_simple_path(nodes, route, f"deception_routes[{i}]", "repeats", rule)
    return tuple(tuple(r) for r in raw.deception_routes)


def _areas_of_interest(raw: _RawScenario, nodes: Mapping[str, Any]) -> tuple[AreaOfInterest, ...]:
    """V_A: distinct nodes with loiter t_v >= 0."""
    areas: list[AreaOfInterest] = []
    seen: dict[str, int] = {}
    for i, a in enumerate(raw.areas_of_interest):
        if a.node not in nodes:
            raise FeintError(f"areas_of_interest[{i}].node", f"unknown node {a.node!r}")
        if a.node in seen:
            raise FeintError(
                f"areas_of_interest[{i}].node",
                f"{a.node!r} is already areas_of_interest[{seen[a.node]}]",
            )
        seen[a.node] = i
        if a.loiter < 0:
            raise FeintError(f"areas_of_interest[{i}].loiter", f"must be >= 0, got {a.loiter!r}")
        areas.append(AreaOfInterest(a.node, float(a.loiter)))
    return tuple(areas)


def _source_and_target(
    raw: _RawScenario,
    nodes: Mapping[str, Any],
    reference: Sequence[str],
    areas: Sequence[AreaOfInterest],
) -> tuple[str, str]:
    """The mission (a reference or an area of interest) and where it starts and ends: the
    reference's ends unless given."""
    if not reference and not areas:
        raise FeintError(
            "reference", "a mission needs a reference route or at least one area of interest"
        )
    source = raw.source if raw.source is not None else (reference[0] if reference else None)
    target = raw.target if raw.target is not None else (reference[-1] if reference else None)
    for key, val in (("source", source), ("target", target)):
        if val is None:
            raise FeintError(key, "required when there is no reference")
        if val not in nodes:
            raise FeintError(key, f"unknown node {val!r}")
    assert source is not None and target is not None
    return source, target


def _agents(raw: _RawScenario) -> tuple[Agent, ...]:
    ag = raw.agents
    if ag.count < 1:
        raise FeintError("agents.count", f"must be >= 1, got {ag.count!r}")
    if ag.speed <= 0:
        raise FeintError("agents.speed", f"must be > 0, got {ag.speed!r}")
    if ag.endurance <= 0:
        raise FeintError("agents.endurance", f"must be > 0, got {ag.endurance!r}")
    return tuple(
        Agent(f"uav{i + 1}", float(ag.speed), float(ag.endurance)) for i in range(ag.count)
    )


def _positive(value: float | None, where: str) -> None:
    if value is not None and not (math.isfinite(value) and value > 0):
        raise FeintError(where, f"must be > 0, got {value!r}")


def _airframe(raw: _RawScenario) -> Airframe | None:
    v = raw.agents.vehicle
    if v is None:
        return None
    if v.turn_rate is not None and v.lateral_acceleration is not None:
        raise FeintError("agents.vehicle", "give turn_rate or lateral_acceleration, not both")
    _positive(v.turn_rate, "agents.vehicle.turn_rate")
    _positive(v.lateral_acceleration, "agents.vehicle.lateral_acceleration")
    _positive(v.accept, "agents.vehicle.accept")
    return Airframe(
        v.model,
        None if v.turn_rate is None else float(v.turn_rate),
        None if v.lateral_acceleration is None else float(v.lateral_acceleration),
        None if v.accept is None else float(v.accept),
    )


def _altitude(raw: _RawScenario) -> Altitude | None:
    a = raw.altitude
    if a is None:
        return None
    cruise = [a.cruise] if isinstance(a.cruise, (int, float)) else list(a.cruise)
    if not cruise:
        raise FeintError("altitude.cruise", "needs at least one altitude")
    for i, c in enumerate(cruise):
        where = "altitude.cruise" if isinstance(a.cruise, (int, float)) else f"altitude.cruise[{i}]"
        _positive(c, where)
    if not (math.isfinite(a.stack) and a.stack >= 0):
        raise FeintError("altitude.stack", f"must be >= 0, got {a.stack!r}")
    return Altitude(tuple(float(c) for c in cruise), float(a.stack))


def _check_scalars(raw: _RawScenario) -> None:
    """ΔT >= 0, a_r >= 1 and a_d <= 0 (Problem 2), r_min > 0 or null."""
    if raw.spacing < 0:
        raise FeintError("spacing", f"must be >= 0, got {raw.spacing!r}")
    if raw.costs.reference < 1:
        raise FeintError("costs.reference", f"a_r must be >= 1, got {raw.costs.reference!r}")
    if raw.costs.deception > 0:
        raise FeintError("costs.deception", f"a_d must be <= 0, got {raw.costs.deception!r}")
    if raw.adjacency_radius is not None and raw.adjacency_radius <= 0:
        raise FeintError("adjacency_radius", f"must be > 0 or null, got {raw.adjacency_radius!r}")


def _stages(raw: _RawScenario, nodes: Mapping[str, Any]) -> tuple[tuple[str, ...], ...] | None:
    """The recursive method's stages: non-empty, each node in at most one."""
    if raw.stages is None:
        return None
    placed: dict[str, str] = {}
    for d, stage in enumerate(raw.stages):
        if not stage:
            raise FeintError(f"stages[{d}]", "a stage needs at least one node")
        _check_known(nodes, stage, f"stages[{d}]")
        for j, n in enumerate(stage):
            if n in placed:
                raise FeintError(f"stages[{d}][{j}]", f"node {n!r} already in {placed[n]}")
            placed[n] = f"stages[{d}]"
    return tuple(tuple(s) for s in raw.stages)


def _fragment_lengths(value: Any, where: str) -> FragmentLengths | None:
    if value is None:
        return None
    if isinstance(value, list):
        if len(value) != 2 or not all(type(v) is int for v in value):
            raise FeintError(where, f"expected [low, high] integers or a map, got {value!r}")
        lo, hi = value
        if lo < 1 or hi < lo:
            raise FeintError(where, f"need 1 <= low <= high, got {value!r}")
        return FragmentLengths.uniform(lo, hi)
    if isinstance(value, dict) and value:
        lengths: list[int] = []
        probs: list[float] = []
        for k, p in sorted(value.items(), key=lambda kv: str(kv[0])):
            if type(k) is not int or k < 1:
                raise FeintError(f"{where}.{k}", "fragment lengths must be integers >= 1")
            if isinstance(p, bool) or not isinstance(p, (int, float)) or not 0 <= p <= 1:
                raise FeintError(f"{where}.{k}", f"probability must be in [0, 1], got {p!r}")
            lengths.append(k)
            probs.append(float(p))
        order = sorted(range(len(lengths)), key=lambda i: lengths[i])
        if abs(sum(probs) - 1.0) > 1e-9:
            raise FeintError(where, f"probabilities must sum to 1, got {sum(probs):g}")
        return FragmentLengths(tuple(lengths[i] for i in order), tuple(probs[i] for i in order))
    raise FeintError(where, f"expected [low, high] integers or a map, got {value!r}")


def _randomized(raw: _RawScenario) -> RandomizedParams:
    """Algorithm 3.1's parameters (thesis §3.3.2), the defaults of §3.4 where not given."""
    rz = raw.randomized
    if not 0 <= rz.deception_probability <= 1:
        raise FeintError(
            "randomized.deception_probability",
            f"must be in [0, 1], got {rz.deception_probability!r}",
        )
    ref_frag = _fragment_lengths(rz.reference_fragment_edges, "randomized.reference_fragment_edges")
    dec_frag = _fragment_lengths(rz.deception_fragment_edges, "randomized.deception_fragment_edges")
    seconds: float | None = 10.0
    iterations: int | None = None
    if rz.budget is not None:
        b = rz.budget
        if (b.seconds is None) == (b.iterations is None):
            raise FeintError("randomized.budget", "give exactly one of seconds or iterations")
        if b.seconds is not None and b.seconds <= 0:
            raise FeintError("randomized.budget.seconds", f"must be > 0, got {b.seconds!r}")
        if b.iterations is not None and b.iterations < 1:
            raise FeintError("randomized.budget.iterations", f"must be >= 1, got {b.iterations!r}")
        seconds, iterations = b.seconds, b.iterations
    defaults = RandomizedParams()
    return RandomizedParams(
        reference_fragment_edges=ref_frag or defaults.reference_fragment_edges,
        deception_fragment_edges=dec_frag or defaults.deception_fragment_edges,
        deception_probability=float(rz.deception_probability),
        budget_seconds=seconds,
        budget_iterations=iterations,
    )


def _edge_costs(raw: _RawScenario, nodes: Mapping[str, Any]) -> dict[frozenset[str], float]:
    """Explicit Problem 2 costs c_ij of some edges, each edge at most once."""
    edge_costs: dict[frozenset[str], float] = {}
    for i, ec in enumerate(raw.edge_costs):
        _check_known(nodes, ec.edge, f"edge_costs[{i}].edge")
        if ec.edge[0] == ec.edge[1]:
            raise FeintError(f"edge_costs[{i}].edge", f"a loop {ec.edge!r} has no cost")
        pair = edge_key(*ec.edge)
        if pair in edge_costs:
            raise FeintError(f"edge_costs[{i}].edge", f"edge {ec.edge!r} given twice")
        edge_costs[pair] = float(ec.cost)
    return edge_costs


def _build(raw: _RawScenario) -> Scenario:
    """The scenario of a file whose structure and types are valid, once every rule holds."""
    _check_name(raw)
    nodes = _nodes(raw)
    streets = _streets(raw, nodes)
    reference = _reference(raw, nodes, streets)
    deception = _deception_routes(raw, nodes, streets, reference)
    areas = _areas_of_interest(raw, nodes)
    source, target = _source_and_target(raw, nodes, reference, areas)
    agents = _agents(raw)
    airframe = _airframe(raw)
    altitude = _altitude(raw)
    _check_scalars(raw)
    stages = _stages(raw, nodes)
    randomized = _randomized(raw)
    edge_costs = _edge_costs(raw, nodes)
    return Scenario(
        name=raw.name,
        description=raw.description,
        origin=(raw.origin.lat, raw.origin.lon) if raw.origin is not None else None,
        nodes=MappingProxyType(nodes),
        streets=streets,
        reference_route=reference,
        deception_routes=deception,
        areas_of_interest=areas,
        source=source,
        target=target,
        agents=agents,
        spacing=float(raw.spacing),
        cost_reference=float(raw.costs.reference),
        cost_deception=float(raw.costs.deception),
        adjacency_radius=None if raw.adjacency_radius is None else float(raw.adjacency_radius),
        stages=stages,
        randomized=randomized,
        edge_costs=MappingProxyType(edge_costs),
        altitude=altitude,
        airframe=airframe,
    )


# ---------------------------------------------------------------------------------------------
# YAML in and out


def parse_scenario(text: str, *, where: str = "scenario") -> Scenario:
    """Validate a scenario given as YAML text.

    Raises
    ------
    FeintError
        Naming the field and the value at fault.
    """
    data = load_yaml(text, where=where)
    if data is None:
        raise FeintError(where, "the scenario file is empty")
    return scenario_from_dict(data, where=where)


def scenario_from_dict(data: Any, *, where: str = "scenario") -> Scenario:
    """Validate a scenario given as the mapping a YAML file holds."""
    if not isinstance(data, dict):
        raise FeintError(where, f"expected a mapping at the top level, got {type(data).__name__}")
    try:
        raw = _RawScenario.model_validate(data)
    except ValidationError as exc:
        raise schema_error(exc, expected=FORMAT, keys="node ids") from None
    return _build(raw)


def bundled_dir() -> Path:
    """Where the bundled scenarios live (inside the wheel, or the source tree's ``scenarios/``)."""
    packaged = Path(str(resources.files("feint"))) / "_scenarios"
    if packaged.is_dir():
        return packaged
    return Path(__file__).resolve().parents[3] / "scenarios"


def bundled_scenarios() -> dict[str, str]:
    """Bundled scenario names with their one-line descriptions."""
    out: dict[str, str] = {}
    for path in sorted(bundled_dir().glob("*.yaml")):
        data = load_yaml(read_text(path, where=path.name), where=path.name)
        desc = str(data.get("description") or "").strip().splitlines()
        out[path.stem] = desc[0] if desc else ""
    return out


def load_scenario(source: str | Path) -> Scenario:
    """Load a scenario from a YAML path, or by bundled name (``urban-sample``).

    Examples
    --------
    >>> sc = load_scenario("toy-game")
    >>> sc.reference_route
    ('s', 'y', 't')
    """
    path = Path(source)
    if not path.exists() and isinstance(source, str) and NAME_RE.match(source):
        candidate = bundled_dir() / f"{source}.yaml"
        if candidate.exists():
            path = candidate
        else:
            names = ", ".join(bundled_scenarios())
            raise FeintError(
                "scenario", f"no file or bundled scenario {source!r} (bundled: {names})"
            )
    return parse_scenario(read_text(path, where="scenario"))


def _number(x: float) -> float | int:
    return int(x) if float(x).is_integer() and abs(x) < 1e15 else float(x)


def scenario_to_dict(sc: Scenario) -> dict[str, Any]:
    """The YAML mapping of a scenario; :func:`scenario_from_dict` reads it back unchanged."""
    d: dict[str, Any] = {"format": FORMAT, "name": sc.name}
    if sc.description is not None:
        d["description"] = sc.description
    if sc.origin is not None:
        d["origin"] = {"lat": sc.origin[0], "lon": sc.origin[1]}
    if sc.altitude is not None:
        cruise = [_number(c) for c in sc.altitude.cruise]
        d["altitude"] = {"cruise": cruise[0] if len(cruise) == 1 else cruise}
        if sc.altitude.stack:
            d["altitude"]["stack"] = _number(sc.altitude.stack)
    d["nodes"] = {k: [_number(x), _number(y)] for k, (x, y) in sc.nodes.items()}
    if sc.streets:
        d["streets"] = []
        for st in sc.streets:
            s: dict[str, Any] = {"nodes": list(st.nodes)}
            if st.military:
                s["military"] = True
            if st.name is not None:
                s["name"] = st.name
            d["streets"].append(s)
    if sc.reference_route:
        d["reference"] = list(sc.reference_route)
    if sc.deception_routes:
        d["deception_routes"] = [list(r) for r in sc.deception_routes]
    if sc.areas_of_interest:
        d["areas_of_interest"] = [
            {"node": a.node, "loiter": _number(a.loiter)} for a in sc.areas_of_interest
        ]
    d["source"] = sc.source
    d["target"] = sc.target
    a0 = sc.agents[0]
    d["agents"] = {
        "count": len(sc.agents),
        "speed": _number(a0.speed),
        "endurance": _number(a0.endurance),
    }
    if sc.airframe is not None:
        af = sc.airframe
        v: dict[str, Any] = {"model": af.model}
        for key in ("turn_rate", "lateral_acceleration", "accept"):
            value = getattr(af, key)
            if value is not None:
                v[key] = _number(value)
        d["agents"]["vehicle"] = v
    d["spacing"] = _number(sc.spacing)
    d["costs"] = {"reference": _number(sc.cost_reference), "deception": _number(sc.cost_deception)}
    d["adjacency_radius"] = None if sc.adjacency_radius is None else _number(sc.adjacency_radius)
    if sc.stages is not None:
        d["stages"] = [list(s) for s in sc.stages]
    rz = sc.randomized
    budget: dict[str, Any] = (
        {"iterations": rz.budget_iterations}
        if rz.budget_iterations is not None
        else {"seconds": _number(10.0 if rz.budget_seconds is None else rz.budget_seconds)}
    )
    d["randomized"] = {
        "reference_fragment_edges": rz.reference_fragment_edges.to_yaml(),
        "deception_fragment_edges": rz.deception_fragment_edges.to_yaml(),
        "deception_probability": _number(rz.deception_probability),
        "budget": budget,
    }
    if sc.edge_costs:
        d["edge_costs"] = [
            {"edge": sorted(k), "cost": _number(c)} for k, c in sc.edge_costs.items()
        ]
    return d


class _FlowDumper(yaml.SafeDumper):
    """Short lists (coordinates, routes) on one line, mappings in block style."""


def _represent_list(dumper: yaml.SafeDumper, data: list[Any]) -> yaml.Node:
    flow = all(not isinstance(x, (dict, list)) for x in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_FlowDumper.add_representer(list, _represent_list)


def dump_scenario(sc: Scenario, header: str | None = None) -> str:
    """The YAML text of a scenario, with an optional comment header."""
    buf = io.StringIO()
    if header:
        for line in header.strip().splitlines():
            buf.write(f"# {line}".rstrip() + "\n")
    yaml.dump(
        scenario_to_dict(sc),
        buf,
        Dumper=_FlowDumper,
        sort_keys=False,
        allow_unicode=True,
        width=100,
    )
    return buf.getvalue()


def write_scenario(sc: Scenario, path: str | Path, header: str | None = None) -> None:
    """Write a scenario as YAML; :func:`load_scenario` reads it back equal to ``sc``.

    The file is written to a temporary name and renamed, so a failure leaves nothing half-way.
    """
    write_text_atomic(path, dump_scenario(sc, header))
