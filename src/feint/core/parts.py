"""The immutable parts a scenario is made of (thesis §2.2): streets of E1, areas of interest V_A,
the agents and their airframe and cruise altitude, and the parameters of Algorithm 3.1 (§3.3.2).

:class:`~feint.core.scenario.Scenario` holds them; :mod:`feint.core.schema` builds them from a
file's fields once each rule holds. Agents are held one by one: a mixed fleet (thesis §5.2) gives
each its own speed, endurance, sensors, sites, vehicle and altitude.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

Edge = tuple[str, str]


def edge_key(u: str, v: str) -> frozenset[str]:
    """The undirected edge {u, v} as a hashable key."""
    return frozenset((u, v))


@dataclass(frozen=True)
class Street:
    """A street polyline of E1 (thesis §2.2): consecutive nodes are street edges."""

    nodes: tuple[str, ...]
    military: bool = False
    name: str | None = None


@dataclass(frozen=True)
class AreaOfInterest:
    """A vertex of V_A with its loiter time t_v in seconds (thesis §2.2), and the sensor an agent
    must carry for its loiter there to count (thesis §5.2: "one aircraft type may not have the
    sensors required for a particular aspect of the mission"); ``None``: any agent."""

    node: str
    loiter: float
    sensor: str | None = None


@dataclass(frozen=True)
class Agent:
    """One UAV: cruise speed (m/s) and endurance T_max (airborne seconds), and what a mixed fleet
    (thesis §5.2) sets per agent type: the type's name, the sensors carried, the launch and
    recovery nodes (``None``: the scenario's ``source`` and ``target``), the kinematic vehicle
    (``None``: the scenario's ``airframe``) and the cruise altitude above the launch site in
    metres (``None``: the scenario's ``altitude``)."""

    name: str
    speed: float
    endurance: float
    kind: str | None = None
    sensors: frozenset[str] = frozenset()
    launch: str | None = None
    recovery: str | None = None
    vehicle: Airframe | None = None
    cruise: float | None = None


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


__all__ = [
    "Agent",
    "Airframe",
    "Altitude",
    "AreaOfInterest",
    "Edge",
    "FragmentLengths",
    "RandomizedParams",
    "Street",
    "edge_key",
]
