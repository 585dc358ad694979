"""Plans (docs/formats.md §2): timed waypoints per agent, the one output type of every method.

A method builds walks (node sequences), turns them into timed waypoints with :func:`schedule_walk`,
and hands the :class:`Plan` to :func:`feint.evaluation.check.finalize_plan`, which runs the one
checker and the one metric and sets ``feasible``, ``metrics`` and ``fleet``.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import ConfigDict, Field, ValidationError

from feint.core._io import StrictModel, read_text, schema_error, write_text_atomic
from feint.core.errors import FeintError
from feint.core.fleet import agent_types
from feint.core.graph import EnvironmentGraph
from feint.core.scenario import Agent, Scenario

FORMAT = "feint-plan/1"


@dataclass(frozen=True)
class Waypoint:
    """A visit to a node: the agent arrives at ``arrive`` and leaves at ``depart`` (seconds)."""

    node: str
    x: float
    y: float
    arrive: float
    depart: float

    @property
    def wait(self) -> float:
        return self.depart - self.arrive


@dataclass(frozen=True)
class AgentPath:
    """One agent's timed walk from the source to the target."""

    name: str
    waypoints: tuple[Waypoint, ...]

    @property
    def nodes(self) -> tuple[str, ...]:
        return tuple(w.node for w in self.waypoints)

    @property
    def airborne(self) -> float:
        """Last arrival minus first departure (docs/formats.md §2)."""
        if not self.waypoints:
            return 0.0
        return self.waypoints[-1].arrive - self.waypoints[0].depart


@dataclass(frozen=True)
class FleetType:
    """One agent type of a mixed fleet (thesis §5.2) as a plan records it: its name (None for
    the unnamed type of a one-type file), how many agents, their speed, endurance, sensors and
    launch and recovery nodes."""

    type: str | None
    count: int
    speed: float
    endurance: float
    sensors: tuple[str, ...] = ()
    launch: str | None = None
    recovery: str | None = None


@dataclass(frozen=True)
class Fleet:
    """The fleet a plan was planned for: ``count`` agents of ``speed`` (m/s) and ``endurance``
    (airborne seconds): the ``agents`` of its scenario. A fleet of several types, or one whose
    type is named, carries sensors or has its own sites, also lists its ``types`` (``speed``
    and ``endurance`` are then the first agent's)."""

    count: int
    speed: float
    endurance: float
    types: tuple[FleetType, ...] = ()

    @classmethod
    def of(cls, scenario: Scenario) -> Fleet:
        """A scenario's fleet: how many agents, the first one's speed and endurance, and its
        types unless it is one unnamed type without sensors or sites of its own."""
        first = scenario.agents[0]
        types: list[FleetType] = []
        k = 0
        for agent, count in agent_types(scenario.agents):
            types.append(
                FleetType(
                    agent.kind,
                    count,
                    agent.speed,
                    agent.endurance,
                    tuple(sorted(agent.sensors)),
                    scenario.launch_of(k),
                    scenario.recovery_of(k),
                )
            )
            k += count
        plain = len(types) == 1 and types[0] == FleetType(
            None, len(scenario.agents), first.speed, first.endurance, (), scenario.source,
            scenario.target,
        )  # fmt: skip
        return cls(
            len(scenario.agents), first.speed, first.endurance, () if plain else tuple(types)
        )

    def to_dict(self) -> dict[str, Any]:
        """The plan file's ``fleet`` (docs/formats.md §2)."""
        out: dict[str, Any] = {
            "count": self.count,
            "speed": self.speed,
            "endurance": self.endurance,
        }
        if self.types:
            out["types"] = [
                {
                    "type": t.type,
                    "count": t.count,
                    "speed": t.speed,
                    "endurance": t.endurance,
                    "sensors": list(t.sensors),
                    "launch": t.launch,
                    "recovery": t.recovery,
                }
                for t in self.types
            ]
        return out


@dataclass(frozen=True)
class Plan:
    """A plan file (docs/formats.md §2). ``feasible`` and ``metrics`` are set by the checker, and
    ``fleet`` by :func:`feint.evaluation.check.finalize_plan`; a plan written by another tool may
    have no ``fleet``."""

    scenario: str
    method: str
    agents: tuple[AgentPath, ...]
    feasible: bool = False
    seed: int | None = None
    metrics: dict[str, Any] = field(default_factory=dict)
    solver: dict[str, Any] = field(default_factory=dict)
    fleet: Fleet | None = None

    def to_dict(self) -> dict[str, Any]:
        fleet = {} if self.fleet is None else {"fleet": self.fleet.to_dict()}
        return {
            "format": FORMAT,
            "scenario": self.scenario,
            "method": self.method,
            "seed": self.seed,
            "feasible": self.feasible,
            **fleet,
            "agents": [
                {
                    "name": a.name,
                    "waypoints": [
                        {
                            "node": w.node,
                            "x": w.x,
                            "y": w.y,
                            "arrive": w.arrive,
                            "depart": w.depart,
                        }
                        for w in a.waypoints
                    ],
                }
                for a in self.agents
            ],
            "metrics": self.metrics,
            "solver": self.solver,
        }

    def to_json(self) -> str:
        return json.dumps(_json_safe(self.to_dict()), indent=2, allow_nan=False) + "\n"


def _json_safe(obj: Any) -> Any:
    """Non-finite floats become null: JSON has no NaN or infinity."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    if isinstance(obj, np.generic):
        return _json_safe(obj.item())
    return obj


class _RawWaypoint(StrictModel):
    node: str
    x: float
    y: float
    arrive: float
    depart: float


class _RawAgent(StrictModel):
    name: str
    waypoints: list[_RawWaypoint]


class _RawFleetType(StrictModel):
    type: str | None
    count: int
    speed: float
    endurance: float
    sensors: list[str] = Field(default_factory=list)
    launch: str | None = None
    recovery: str | None = None


class _RawFleet(StrictModel):
    count: int
    speed: float
    endurance: float
    types: list[_RawFleetType] = Field(default_factory=list)


class _RawPlan(StrictModel):
    # fields beside the contract's are kept out of the way: outside tools may add their own
    model_config = ConfigDict(extra="allow")
    format: Literal["feint-plan/1"]
    scenario: str
    method: str
    seed: int | None = None
    feasible: bool
    fleet: _RawFleet | None = None
    agents: list[_RawAgent]
    metrics: dict[str, Any] = Field(default_factory=dict)
    solver: dict[str, Any] = Field(default_factory=dict)


def plan_from_dict(data: Any) -> Plan:
    """Validate a plan given as the mapping its JSON holds."""
    if not isinstance(data, dict):
        raise FeintError("plan", f"expected a JSON object, got {type(data).__name__}")
    try:
        raw = _RawPlan.model_validate(data)
    except ValidationError as exc:
        raise schema_error(exc, expected=FORMAT, within="plan") from None
    agents = tuple(
        AgentPath(
            a.name,
            tuple(Waypoint(w.node, w.x, w.y, w.arrive, w.depart) for w in a.waypoints),
        )
        for a in raw.agents
    )
    return Plan(
        scenario=raw.scenario,
        method=raw.method,
        agents=agents,
        feasible=raw.feasible,
        seed=raw.seed,
        metrics=dict(raw.metrics),
        solver=dict(raw.solver),
        fleet=None if raw.fleet is None else _fleet(raw.fleet),
    )


def _fleet(raw: _RawFleet) -> Fleet:
    types = tuple(
        FleetType(t.type, t.count, t.speed, t.endurance, tuple(t.sensors), t.launch, t.recovery)
        for t in raw.types
    )
    return Fleet(raw.count, raw.speed, raw.endurance, types)


def read_plan(path: str | Path) -> Plan:
    """Read a plan file; bad JSON or fields raise :class:`FeintError` naming the field."""
    text = read_text(path, where="plan")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise FeintError("plan", f"JSON syntax error at line {exc.lineno}: {exc.msg}") from None
    return plan_from_dict(data)


def write_plan(plan: Plan, path: str | Path) -> None:
    """Write a plan as JSON, atomically."""
    write_text_atomic(path, plan.to_json())


def schedule_walk(
    graph: EnvironmentGraph,
    agent: Agent,
    name: str,
    walk: Sequence[int],
    loiter: Sequence[float] | None = None,
    launch: float = 0.0,
) -> AgentPath:
    """Time a walk at full speed: leave the first node at ``launch``, wait ``loiter[k]`` at the
    k-th node, fly straight between consecutive nodes. Consecutive repeats of a node are merged
    (their waits add up)."""
    waits = list(loiter) if loiter is not None else [0.0] * len(walk)
    merged: list[list[float]] = []  # [node, wait]
    for node, wait in zip(walk, waits, strict=True):
        if merged and int(merged[-1][0]) == int(node):
            merged[-1][1] += wait
        else:
            merged.append([float(node), float(wait)])
    out: list[Waypoint] = []
    t = launch
    prev: int | None = None
    for node_f, wait in merged:
        node = int(node_f)
        if prev is not None:
            t += float(graph.distance[prev, node]) / agent.speed
        arrive = t
        depart = arrive + wait
        x, y = graph.xy[node]
        out.append(Waypoint(graph.ids[node], float(x), float(y), arrive, depart))
        t = depart
        prev = node
    return AgentPath(name, tuple(out))


def shift_agent(path: AgentPath, delay: float) -> AgentPath:
    """The same path launched ``delay`` seconds later."""
    return replace(
        path,
        waypoints=tuple(
            replace(w, arrive=w.arrive + delay, depart=w.depart + delay) for w in path.waypoints
        ),
    )
