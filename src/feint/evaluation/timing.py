"""Leg times the vehicle can fly: the one timing model of every planner and of ``feint fly``.

Thesis §5.2 calls the planners' missing "dynamic realizability" "a significant shortcoming": a plan
timed as straight flights at cruise speed is flown late wherever the vehicle turns. Where an agent
has a vehicle block (its own ``vehicle`` or the scenario's ``agents.vehicle``), its legs are timed
here with the flight check's own kinematics: :func:`leg_timing` flies canonical turns — every
heading at entry, every turn, every leg length, every wait that changes the vehicle's state —
once per speed and vehicle with the integrator that :func:`~feint.evaluation.fly.fly_agent` flies
plans with (:func:`feint._kernels.flight.pursue`), and keeps them as the turn table of
:mod:`feint._kernels.turns`. The generators read that table in their hot loops; every other
planner times its walks with :func:`LegTiming.time_path`, which reads the same table. An agent
without a vehicle block is timed as today, a point mass at full speed.

A plan states, per leg, the vehicle's time but never less than the straight flight at full speed
(the plan's speed rule): the vehicle flies it up to its acceptance radius's share
(``accept / speed``) early at the first waypoint, and stays within that and the model's error
after. The planners keep two margins (:attr:`LegTiming.endurance_margin`,
:func:`spacing_margin`) so that the flown tracks keep the endurance and ΔT that the stated times
keep.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from feint.core.graph import EnvironmentGraph
from feint.core.plan import AgentPath, schedule_walk
from feint.core.scenario import Scenario
from feint.evaluation.fly import DT, FlightReport, Vehicle, has_vehicle, vehicle_for

#: The turn table's grid: headings at entry within ±PSI_MAX on K_PSI points, K_ALPHA turns
#: over the full circle, K_Z leg lengths, each entry the mean over PHASES entries into the
#: acceptance circle spread over one integration step.
PSI_MAX = math.radians(90.0)
K_PSI, K_ALPHA, K_Z, PHASES = 17, 73, 9, 4
#: Share of the vehicle's longest turn (a reversal) that the endurance margin allows for the
#: model's error, besides one integration step.
TURN_ERROR = 0.25
#: The most (s) a plan's stated arrival may lie from the flown one for the generators to keep
#: it (:func:`flown_as_stated`): the stated times are the times the vehicle flies, within this.
STATED_SLIP = 1.0


@dataclass(frozen=True, eq=False)
class LegTiming:
    """The leg times of one speed and vehicle: the turn table of :mod:`feint._kernels.turns`
    (``table``, ``grid``), the waits it has a table for (``waits``, the first 0: a vehicle that
    holds keeps its state through any wait), the largest cross-track error of the canonical
    flights it can fly (``deviation``, m) and the time a reversal costs on a long leg
    (``reversal``, s)."""

    speed: float
    vehicle: Vehicle
    waits: tuple[float, ...]
    table: np.ndarray
    grid: np.ndarray
    deviation: float
    reversal: float

    @property
    def turn_radius(self) -> float:
        """speed / turn rate, m."""
        return self.speed / self.vehicle.turn_rate

    @property
    def endurance_margin(self) -> float:
        """Seconds of endurance the planners keep back for the timing model's error: one
        integration step and :data:`TURN_ERROR` of a reversal."""
        return DT + TURN_ERROR * self.reversal

    @property
    def spacing_share(self) -> float:
        """This agent's share of the spacing margin (s): how far in time its flown track can
        lie from its stated one at a shared point — the largest cross-track error of its turns
        and the acceptance radius, flown at its speed, and the endurance margin for the
        model's error."""
        return (self.deviation + self.vehicle.accept) / self.speed + self.endurance_margin

    def wait_index(self, wait: float) -> int:
        """The table of a wait of ``wait`` seconds: its own where the vehicle circles and the
        table has one, else 0 (the vehicle's state is the same after the wait)."""
        if wait <= 0.0 or self.vehicle.model != "dubins":
            return 0
        for k, w in enumerate(self.waits):
            if k and abs(w - wait) <= 1e-9:
                return k
        return 0

    def time_path(
        self, xy: np.ndarray, waits: Sequence[float], launch: float = 0.0
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The times of a path: waypoints ``xy`` (no two consecutive ones equal), held
        ``waits[k]`` at waypoint k, launched at ``launch``. Returns the stated arrivals and
        departures and the arrivals the vehicle flies (:func:`feint._kernels.turns.time_path`)."""
        from feint._kernels.turns import time_path

        xy = np.ascontiguousarray(xy, dtype=np.float64)
        w = np.asarray(waits, dtype=np.float64)
        wix = np.array([self.wait_index(float(v)) for v in w], dtype=np.int64)
        return time_path(xy[:, 0].copy(), xy[:, 1].copy(), w, wix, launch, self.table, self.grid)


@lru_cache(maxsize=32)
def leg_timing(speed: float, vehicle: Vehicle, waits: tuple[float, ...] = ()) -> LegTiming:
    """The :class:`LegTiming` of ``vehicle`` at ``speed``, with a table of its own for each
    of ``waits`` where the vehicle circles through a wait (dubins); built once per process.

    Legs shorter than half the turn radius (or twice the acceptance radius) are read as that
    length: the shortest the table holds."""
    from feint._kernels.turns import UNREACHABLE, canonical_table

    circles = vehicle.model == "dubins"
    kept = (0.0, *sorted({float(w) for w in waits if w > 0})) if circles else (0.0,)
    radius = speed / vehicle.turn_rate
    l_min = max(2.0 * vehicle.accept, 0.5 * radius)
    table, dev = canonical_table(
        float(speed), float(vehicle.turn_rate), float(vehicle.accept), circles,
        np.array(kept), PSI_MAX, l_min, K_PSI, K_ALPHA, K_Z, PHASES, DT,
    )  # fmt: skip
    grid = np.array([PSI_MAX, l_min, vehicle.accept, speed], dtype=np.float64)
    flyable = table[..., 0] < UNREACHABLE / 2
    i0 = K_PSI // 2  # a straight approach, the longest leg: the reversal's column is the last
    return LegTiming(
        speed=float(speed),
        vehicle=vehicle,
        waits=kept,
        table=table,
        grid=grid,
        deviation=float(dev[flyable].max(initial=0.0)),
        reversal=float(table[0, i0, K_ALPHA - 1, 0, 0]),
    )


def agent_timing(scenario: Scenario, agent: int) -> LegTiming | None:
    """The leg times of agent number ``agent`` (from 0): its vehicle at its speed, with the
    scenario's loiters as waits; None where it has no vehicle block (a point mass)."""
    if not has_vehicle(scenario, agent):
        return None
    ag = scenario.agents[min(agent, len(scenario.agents) - 1)]
    vehicle = vehicle_for(scenario, agent=agent)
    loiters = tuple(sorted({a.loiter for a in scenario.areas_of_interest}))
    return leg_timing(ag.speed, vehicle, loiters)


def fleet_timing(scenario: Scenario) -> tuple[LegTiming | None, ...]:
    """:func:`agent_timing` of every agent of the fleet."""
    return tuple(agent_timing(scenario, k) for k in range(len(scenario.agents)))


def schedule_agent(
    scenario: Scenario,
    graph: EnvironmentGraph,
    agent: int,
    walk: Sequence[int],
    loiter: Sequence[float] | None = None,
    launch: float = 0.0,
) -> AgentPath:
    """The walk of agent number ``agent`` (graph node indices) timed by its vehicle
    (:meth:`LegTiming.time_path`), leaving the first node at ``launch`` and waiting
    ``loiter[k]`` at the k-th node, consecutive repeats merged; a point mass's at full speed
    (:func:`feint.core.plan.schedule_walk`)."""
    ag = scenario.agents[agent]
    path = schedule_walk(graph, ag, ag.name, walk, loiter, launch)
    timing = agent_timing(scenario, agent)
    if timing is None or len(path.waypoints) < 2:
        return path
    wps = path.waypoints
    arrive, depart, _ = timing.time_path(
        np.array([(w.x, w.y) for w in wps]), [w.depart - w.arrive for w in wps], launch
    )
    return replace(
        path,
        waypoints=tuple(
            replace(w, arrive=float(a), depart=float(d))
            for w, a, d in zip(wps, arrive, depart, strict=True)
        ),
    )


def airborne_with(scenario: Scenario, agent: int, path: AgentPath) -> float:
    """The airborne time of agent number ``agent``'s path retimed by its vehicle (the path's
    own for a point mass)."""
    timing = agent_timing(scenario, agent)
    wps = path.waypoints
    if timing is None or len(wps) < 2:
        return path.airborne
    arrive, _, _ = timing.time_path(
        np.array([(w.x, w.y) for w in wps]), [w.depart - w.arrive for w in wps], wps[0].depart
    )
    return float(arrive[-1] - wps[0].depart)


def flown_as_stated(report: FlightReport) -> bool:
    """Whether a flight (:func:`~feint.evaluation.fly.fly_plan`) keeps the endurance and ΔT on
    the flown timing and tracks and reaches every waypoint within :data:`STATED_SLIP` of its
    stated arrival. The second holds by the timing model but for early arrivals that add up:
    a corner cut inside an acceptance circle gains on the straight flight, which the plan may
    not state faster (docs/modelling.md, turn-aware timing)."""
    return report.holds and all(abs(s) <= STATED_SLIP for a in report.agents for s in a.slips)


def spacing_margin(timings: Sequence[LegTiming | None]) -> float:
    """Seconds the planners add to ΔT so that the flown tracks keep it: the two largest
    :attr:`LegTiming.spacing_share` of the fleet (two agents meet), 0 for point masses."""
    shares = sorted((t.spacing_share for t in timings if t is not None), reverse=True)
    return float(sum(shares[:2]))


def endurance_margins(timings: Sequence[LegTiming | None]) -> np.ndarray:
    """Per agent, the seconds of endurance the planners keep back (0 for a point mass)."""
    return np.array([0.0 if t is None else t.endurance_margin for t in timings])


__all__ = [
    "LegTiming",
    "agent_timing",
    "airborne_with",
    "endurance_margins",
    "fleet_timing",
    "flown_as_stated",
    "leg_timing",
    "schedule_agent",
    "spacing_margin",
]
