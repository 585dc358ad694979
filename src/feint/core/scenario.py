"""Scenario files (docs/formats.md §1): the environment graph of thesis §2.2 and the mission on it.

A scenario is read from YAML, checked against every rule of the contract
(:mod:`feint.core.schema`), and held as an immutable :class:`Scenario` made of the parts of
:mod:`feint.core.parts`. Errors name the field path and the value at fault
(``deception_routes[2][4]: unknown node 'd9'``) and raise :class:`~feint.core.errors.FeintError`.
Unknown keys are refused at every level, and so are duplicate YAML keys, anchors and aliases.
This module is the scenario's one entry point: it also gives the parts and the file's format
under their names here.
"""

from __future__ import annotations

import io
import itertools
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

import yaml

from feint.core._io import load_yaml, read_text, write_text_atomic
from feint.core.errors import FeintError
from feint.core.fleet import agent_types, fleet_to_yaml
from feint.core.parts import (
    Agent,
    Airframe,
    Altitude,
    AreaOfInterest,
    Edge,
    FragmentLengths,
    RandomizedParams,
    Street,
    edge_key,
)
from feint.core.schema import FORMAT, NAME_RE, scenario_fields

# ---------------------------------------------------------------------------------------------
# The immutable scenario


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
    #: the sensor an agent must carry for its pass over a reference edge to count (thesis §5.2)
    reference_sensor: str | None = None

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

    def launch_of(self, agent: int) -> str:
        """The node agent number ``agent`` (from 0) launches at: its own, else ``source``."""
        return self.agents[agent].launch or self.source

    def recovery_of(self, agent: int) -> str:
        """The node agent number ``agent`` (from 0) recovers at: its own, else ``target``."""
        return self.agents[agent].recovery or self.target

    def vehicle_of(self, agent: int) -> Airframe | None:
        """The kinematic vehicle of agent number ``agent`` (from 0): its type's own, else the
        scenario's ``airframe`` (None: a point mass, docs/formats.md §8)."""
        return self.agents[agent].vehicle or self.airframe

    def cruise_of(self, agent: int) -> float | None:
        """The cruise altitude above its launch site (m) given for agent number ``agent`` (from
        0), before stacking: its type's own ``cruise``, else ``altitude.cruise`` for it, else
        None. The type's own wins, and ``altitude.stack`` is added per agent on top of either
        (:func:`feint.readwrite.export.cruise_altitude`)."""
        own = self.agents[agent].cruise
        if own is not None:
            return own
        return self.altitude.base(agent) if self.altitude is not None else None

    @property
    def sites(self) -> tuple[str, ...]:
        """Every launch and recovery node, each once, in agent order: the points that
        docs/formats.md §2 exempts from the spacing rule."""
        out: dict[str, None] = {}
        for k in range(len(self.agents)):
            out[self.launch_of(k)] = None
            out[self.recovery_of(k)] = None
        return tuple(out) if out else (self.source, self.target)

    @property
    def required_sensors(self) -> tuple[str, ...]:
        """The sensors the mission requires (areas of interest, then the reference), each once:
        only agents carrying one may observe what requires it (thesis §5.2)."""
        out: dict[str, None] = {a.sensor: None for a in self.areas_of_interest if a.sensor}
        if self.reference_sensor is not None:
            out[self.reference_sensor] = None
        return tuple(out)

    @property
    def mixed(self) -> bool:
        """True when the fleet is not one type flying from ``source`` to ``target``: agents differ
        in speed, endurance, sensors, vehicle or altitude, an agent has its own site, or an area
        of interest or the reference requires a sensor that not every agent carries (one that
        all carry restricts nothing)."""
        first = self.agents[0]
        own = ("speed", "endurance", "sensors", "vehicle", "cruise")
        return (
            any(getattr(a, f) != getattr(first, f) for a in self.agents for f in own)
            or any(a.launch not in (None, self.source) for a in self.agents)
            or any(a.recovery not in (None, self.target) for a in self.agents)
            or any(s not in a.sensors for s in self.required_sensors for a in self.agents)
        )

    def with_agent_count(self, count: int) -> Scenario:
        """The same mission flown by ``count`` agents like the first one (``--agents N``); a
        fleet of several agent types is refused (field ``agents``): which type the count is of
        is not said."""
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise FeintError("agents.count", f"must be an integer >= 1, got {count!r}")
        types = agent_types(self.agents)
        if len(types) > 1:
            names = ", ".join(str(a.kind) for a, _ in types)
            raise FeintError(
                "agents",
                f"a count of agents needs a fleet of one type; this one has {len(types)} ({names})",
            )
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

    def with_point_masses(self) -> Scenario:
        """The same mission with no vehicle block: every agent a point mass flying straight
        legs at its speed, as the thesis times Algorithm 3.1 (§3.3.2; docs/formats.md §8)."""
        return replace(
            self, airframe=None, agents=tuple(replace(a, vehicle=None) for a in self.agents)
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
    return Scenario(**scenario_fields(data, where=where))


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
    if sc.reference_sensor is not None:
        d["reference_sensor"] = sc.reference_sensor
    if sc.deception_routes:
        d["deception_routes"] = [list(r) for r in sc.deception_routes]
    if sc.areas_of_interest:
        d["areas_of_interest"] = [
            {"node": a.node, "loiter": _number(a.loiter)}
            | ({"sensor": a.sensor} if a.sensor else {})
            for a in sc.areas_of_interest
        ]
    d["source"] = sc.source
    d["target"] = sc.target
    d["agents"] = fleet_to_yaml(sc.agents, sc.airframe)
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


__all__ = [
    "FORMAT",
    "NAME_RE",
    "Agent",
    "Airframe",
    "Altitude",
    "AreaOfInterest",
    "Edge",
    "FragmentLengths",
    "RandomizedParams",
    "Scenario",
    "Street",
    "bundled_dir",
    "bundled_scenarios",
    "dump_scenario",
    "edge_key",
    "load_scenario",
    "parse_scenario",
    "scenario_from_dict",
    "scenario_to_dict",
    "write_scenario",
]
