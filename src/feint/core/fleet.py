"""A scenario's fleet (docs/formats.md §1, ``agents``): one agent type, or a list of them for the
"heterogeneous vehicle types" of thesis §5.2, each with its own speed, endurance, vehicle, cruise
altitude, sensors and launch and recovery nodes.

The file's ``agents`` is read in two steps, as the rest of the file is: its structure and types
(:func:`raw_fleet`, with the raw models of the other sections), then its rules
(:func:`fleet_agents`, in the order of the sections). :func:`fleet_to_yaml` writes a fleet back in
the form it was read in: a mapping for one type, a list for several. Agents are named ``uav1`` …
``uavN`` in the order of the types in the file.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any, Literal

from pydantic import Field, ValidationError

from feint.core._io import StrictModel, schema_error
from feint.core.errors import FeintError
from feint.core.parts import Agent, Airframe
from feint.core.tolerances import MAX_SITES


class RawVehicle(StrictModel):
    model: Literal["point-mass", "dubins"] = "point-mass"
    turn_rate: float | None = None
    lateral_acceleration: float | None = None
    accept: float | None = None


class RawAgentType(StrictModel):
    type: str | None = None
    count: int
    speed: float
    endurance: float
    vehicle: RawVehicle | None = None
    cruise: float | None = None
    sensors: list[str] = Field(default_factory=list)
    launch: str | None = None
    recovery: str | None = None


@dataclass(frozen=True)
class RawFleet:
    """The ``agents`` of a file whose structure and types are valid: each type with its field
    path (``agents`` for the one-type mapping, ``agents[k]`` in a list)."""

    types: tuple[tuple[str, RawAgentType], ...]
    listed: bool


def raw_fleet(data: Any, *, format_name: str) -> RawFleet:
    """The structure and types of a file's ``agents``: a mapping (one agent type) or a
    non-empty list of them.

    Raises
    ------
    FeintError
        Naming the field path (``agents[1].speed``) and the value at fault.
    """
    if isinstance(data, dict):
        entries, listed = [("agents", data)], False
    elif isinstance(data, list):
        if not data:
            raise FeintError("agents", "a list of agent types needs at least one")
        entries, listed = [(f"agents[{k}]", d) for k, d in enumerate(data)], True
    else:
        raise FeintError(
            "agents",
            f"expected a mapping (one agent type) or a list of agent types, got {data!r}",
        )
    types: list[tuple[str, RawAgentType]] = []
    for where, entry in entries:
        if not isinstance(entry, dict):
            raise FeintError(where, f"expected a mapping (an agent type), got {entry!r}")
        try:
            types.append((where, RawAgentType.model_validate(entry)))
        except ValidationError as exc:
            raise schema_error(exc, expected=format_name, within=where) from None
    return RawFleet(tuple(types), listed)


def positive(value: float | None, where: str) -> None:
    """A value that is None or finite and > 0 (else :class:`FeintError` at ``where``)."""
    if value is not None and not (math.isfinite(value) and value > 0):
        raise FeintError(where, f"must be > 0, got {value!r}")


def vehicle(v: RawVehicle | None, where: str) -> Airframe | None:
    """An ``agents.vehicle`` block (the flight check of thesis §4.2), checked."""
    if v is None:
        return None
    if v.turn_rate is not None and v.lateral_acceleration is not None:
        raise FeintError(where, "give turn_rate or lateral_acceleration, not both")
    positive(v.turn_rate, f"{where}.turn_rate")
    positive(v.lateral_acceleration, f"{where}.lateral_acceleration")
    positive(v.accept, f"{where}.accept")
    return Airframe(
        v.model,
        None if v.turn_rate is None else float(v.turn_rate),
        None if v.lateral_acceleration is None else float(v.lateral_acceleration),
        None if v.accept is None else float(v.accept),
    )


def check_name(value: str, where: str) -> str:
    """A type's or a sensor's name: non-empty, without surrounding spaces."""
    if not value or value != value.strip():
        raise FeintError(
            where, f"must be a non-empty name without surrounding spaces, got {value!r}"
        )
    return value


def _agent_type(
    t: RawAgentType, where: str, nodes: Mapping[str, Any], listed: bool
) -> tuple[Agent, int]:
    """One type's agent (unnamed) and its count, once every rule of the type holds."""
    if listed and t.type is None:
        raise FeintError(f"{where}.type", "required in a list of agent types")
    kind = None if t.type is None else check_name(t.type, f"{where}.type")
    if t.count < 1:
        raise FeintError(f"{where}.count", f"must be >= 1, got {t.count!r}")
    if t.speed <= 0:
        raise FeintError(f"{where}.speed", f"must be > 0, got {t.speed!r}")
    if t.endurance <= 0:
        raise FeintError(f"{where}.endurance", f"must be > 0, got {t.endurance!r}")
    own = vehicle(t.vehicle, f"{where}.vehicle")
    positive(t.cruise, f"{where}.cruise")
    seen: dict[str, int] = {}
    for j, s in enumerate(t.sensors):
        check_name(s, f"{where}.sensors[{j}]")
        if s in seen:
            raise FeintError(f"{where}.sensors[{j}]", f"{s!r} is already sensors[{seen[s]}]")
        seen[s] = j
    for key in ("launch", "recovery"):
        node = getattr(t, key)
        if node is not None and node not in nodes:
            raise FeintError(f"{where}.{key}", f"unknown node {node!r}")
    agent = Agent(
        "",
        float(t.speed),
        float(t.endurance),
        kind=kind,
        sensors=frozenset(t.sensors),
        launch=t.launch,
        recovery=t.recovery,
        vehicle=own,
        cruise=None if t.cruise is None else float(t.cruise),
    )
    return agent, t.count


def fleet_agents(
    raw: RawFleet, nodes: Mapping[str, Any], source: str, target: str
) -> tuple[tuple[Agent, ...], Airframe | None]:
    """The agents of a fleet and the scenario's ``airframe``, once every rule holds.

    A fleet of one type keeps its vehicle as the scenario's ``airframe`` (each agent's
    ``vehicle`` is then None), as the one-type mapping always has; a fleet of several types
    keeps each type's vehicle on its agents. Agents are ``uav1`` … ``uavN``, types in file
    order. At most :data:`~feint.core.tolerances.MAX_SITES` distinct launch and recovery nodes
    (the spacing kernels are compiled for that many exempt points).
    """
    types: list[tuple[Agent, int]] = []
    named: dict[str, str] = {}
    for where, t in raw.types:
        agent, count = _agent_type(t, where, nodes, raw.listed)
        if agent.kind is not None:
            if agent.kind in named:
                raise FeintError(f"{where}.type", f"{agent.kind!r} is already {named[agent.kind]}")
            named[agent.kind] = where
        types.append((agent, count))
    airframe = None
    if len(types) == 1:
        airframe = types[0][0].vehicle
        types = [(replace(types[0][0], vehicle=None), types[0][1])]
    agents: list[Agent] = []
    for agent, count in types:
        agents += [replace(agent, name=f"uav{len(agents) + k + 1}") for k in range(count)]
    sites = {a.launch or source for a in agents} | {a.recovery or target for a in agents}
    if len(sites) > MAX_SITES:
        raise FeintError(
            "agents", f"at most {MAX_SITES} launch and recovery nodes, got {len(sites)}"
        )
    return tuple(agents), airframe


def agent_types(agents: Sequence[Agent]) -> list[tuple[Agent, int]]:
    """The fleet as its types: runs of consecutive agents alike but for their names, each as
    its first agent and its count (one entry for a fleet of one type)."""
    out: list[tuple[Agent, int]] = []
    for a in agents:
        if out and replace(out[-1][0], name=a.name) == a:
            out[-1] = (out[-1][0], out[-1][1] + 1)
        else:
            out.append((a, 1))
    return out


def vehicle_to_yaml(af: Airframe) -> dict[str, Any]:
    """The ``vehicle`` block of an airframe."""
    v: dict[str, Any] = {"model": af.model}
    for key in ("turn_rate", "lateral_acceleration", "accept"):
        value = getattr(af, key)
        if value is not None:
            v[key] = _number(value)
    return v


def _number(x: float) -> float | int:
    return int(x) if float(x).is_integer() and abs(x) < 1e15 else float(x)


def _type_to_yaml(agent: Agent, count: int, own: Airframe | None) -> dict[str, Any]:
    d: dict[str, Any] = {} if agent.kind is None else {"type": agent.kind}
    d |= {"count": count, "speed": _number(agent.speed), "endurance": _number(agent.endurance)}
    if agent.cruise is not None:
        d["cruise"] = _number(agent.cruise)
    if agent.sensors:
        d["sensors"] = sorted(agent.sensors)
    for key in ("launch", "recovery"):
        if getattr(agent, key) is not None:
            d[key] = getattr(agent, key)
    if own is not None:
        d["vehicle"] = vehicle_to_yaml(own)
    return d


def fleet_to_yaml(agents: Sequence[Agent], airframe: Airframe | None) -> Any:
    """The ``agents`` of a file: the one-type mapping (its vehicle the scenario's ``airframe``)
    when the fleet is one type, else a list of types; :func:`fleet_agents` reads it back."""
    types = agent_types(agents)
    if len(types) == 1:
        agent, count = types[0]
        return _type_to_yaml(agent, count, agent.vehicle or airframe)
    return [_type_to_yaml(agent, count, agent.vehicle) for agent, count in types]


__all__ = [
    "RawAgentType",
    "RawFleet",
    "RawVehicle",
    "agent_types",
    "check_name",
    "fleet_agents",
    "fleet_to_yaml",
    "positive",
    "raw_fleet",
    "vehicle",
    "vehicle_to_yaml",
]
