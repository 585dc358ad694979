"""The scenario file's schema and rules (docs/formats.md §1): from the mapping a YAML file holds
to the validated fields of a :class:`~feint.core.scenario.Scenario`.

The structure and types are checked by the raw models below (pydantic, unknown keys refused at
every level); then one rule per section of the file, in the order of the sections, and the first
rule broken is the error reported, naming the field path and the value at fault
(``deception_routes[2][4]: unknown node 'd9'``).

Rules checked beyond the contract's (thesis §2.2, §3.2):

* consecutive reference nodes are street edges (E1) and the reference is a simple path, so that
  the distance ``s`` along it (docs/formats.md §3) is well defined;
* deception routes (E_d ⊂ Em \\ p_r) are simple paths over military streets that share no edge
  with the reference;
* areas of interest are distinct nodes with loiter ≥ 0;
* speed and endurance > 0, spacing ≥ 0, a_r ≥ 1, a_d ≤ 0, adjacency_radius > 0 or null;
* the fleet's rules (:mod:`feint.core.fleet`), and every sensor an area of interest or the
  reference requires is carried by some agent;
* ``stages`` name each node at most once.

One optional field extends the contract without changing it: ``edge_costs``, explicit Problem 2
costs c_ij of some edges, used for the three-stage example of thesis Fig 2-13.
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from types import MappingProxyType
from typing import Any, Literal, TypedDict

from pydantic import Field, ValidationError

from feint.core._io import StrictModel, schema_error
from feint.core.errors import FeintError
from feint.core.fleet import RawFleet, check_name, fleet_agents, positive, raw_fleet
from feint.core.parts import (
    Agent,
    Airframe,
    Altitude,
    AreaOfInterest,
    FragmentLengths,
    RandomizedParams,
    Street,
    edge_key,
)

FORMAT = "feint-scenario/1"
#: What a scenario ``name`` may be.
NAME_RE = re.compile(r"^[a-z0-9-]+$")


# ---------------------------------------------------------------------------------------------
# Raw schema (structure and types); the rules of each section follow


class _RawStreet(StrictModel):
    nodes: list[str] = Field(min_length=2)
    military: bool = False
    name: str | None = None


class _RawArea(StrictModel):
    node: str
    loiter: float
    sensor: str | None = None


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
    reference_sensor: str | None = None
    deception_routes: list[list[str]] = Field(default_factory=list)
    areas_of_interest: list[_RawArea] = Field(default_factory=list)
    source: str | None = None
    target: str | None = None
    # one agent type (a mapping) or a list of them: read by feint.core.fleet.raw_fleet
    agents: Any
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
        areas.append(AreaOfInterest(a.node, float(a.loiter), a.sensor))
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


def _sensors(
    raw: _RawScenario, areas: Sequence[AreaOfInterest], agents: Sequence[Agent]
) -> str | None:
    """Every sensor an area of interest or the reference requires is carried by some agent
    (thesis §5.2); returns the reference's."""
    carried = {s for a in agents for s in a.sensors}
    required = [(f"areas_of_interest[{i}].sensor", a.sensor) for i, a in enumerate(areas)]
    if raw.reference_sensor is not None and not raw.reference:
        raise FeintError("reference_sensor", "there is no reference to require it on")
    required.append(("reference_sensor", raw.reference_sensor))
    for where, sensor in required:
        if sensor is not None and check_name(sensor, where) not in carried:
            raise FeintError(where, f"no agent carries {sensor!r}")
    return raw.reference_sensor


def _altitude(raw: _RawScenario) -> Altitude | None:
    a = raw.altitude
    if a is None:
        return None
    cruise = [a.cruise] if isinstance(a.cruise, (int, float)) else list(a.cruise)
    if not cruise:
        raise FeintError("altitude.cruise", "needs at least one altitude")
    for i, c in enumerate(cruise):
        where = "altitude.cruise" if isinstance(a.cruise, (int, float)) else f"altitude.cruise[{i}]"
        positive(c, where)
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


class ScenarioFields(TypedDict):
    """The validated fields of a :class:`~feint.core.scenario.Scenario`, by name."""

    name: str
    description: str | None
    origin: tuple[float, float] | None
    nodes: Mapping[str, tuple[float, float]]
    streets: tuple[Street, ...]
    reference_route: tuple[str, ...]
    reference_sensor: str | None
    deception_routes: tuple[tuple[str, ...], ...]
    areas_of_interest: tuple[AreaOfInterest, ...]
    source: str
    target: str
    agents: tuple[Agent, ...]
    spacing: float
    cost_reference: float
    cost_deception: float
    adjacency_radius: float | None
    stages: tuple[tuple[str, ...], ...] | None
    randomized: RandomizedParams
    edge_costs: Mapping[frozenset[str], float]
    altitude: Altitude | None
    airframe: Airframe | None


def _fields(raw: _RawScenario, fleet: RawFleet) -> ScenarioFields:
    """The fields of a file whose structure and types are valid, once every rule holds."""
    _check_name(raw)
    nodes = _nodes(raw)
    streets = _streets(raw, nodes)
    reference = _reference(raw, nodes, streets)
    deception = _deception_routes(raw, nodes, streets, reference)
    areas = _areas_of_interest(raw, nodes)
    source, target = _source_and_target(raw, nodes, reference, areas)
    agents, airframe = fleet_agents(fleet, nodes, source, target)
    reference_sensor = _sensors(raw, areas, agents)
    altitude = _altitude(raw)
    _check_scalars(raw)
    stages = _stages(raw, nodes)
    randomized = _randomized(raw)
    edge_costs = _edge_costs(raw, nodes)
    return ScenarioFields(
        name=raw.name,
        description=raw.description,
        origin=(raw.origin.lat, raw.origin.lon) if raw.origin is not None else None,
        nodes=MappingProxyType(nodes),
        streets=streets,
        reference_route=reference,
        reference_sensor=reference_sensor,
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


def scenario_fields(data: Any, *, where: str = "scenario") -> ScenarioFields:
    """Validate the mapping a scenario file holds: its structure and types, then every rule.

    Raises
    ------
    FeintError
        Naming the field and the value at fault.
    """
    if not isinstance(data, dict):
        raise FeintError(where, f"expected a mapping at the top level, got {type(data).__name__}")
    try:
        raw = _RawScenario.model_validate(data)
    except ValidationError as exc:
        raise schema_error(exc, expected=FORMAT, keys="node ids") from None
    return _fields(raw, raw_fleet(raw.agents, format_name=FORMAT))


__all__ = ["FORMAT", "NAME_RE", "ScenarioFields", "scenario_fields"]
