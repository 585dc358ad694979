"""The flight check of thesis §4.2: can a real vehicle fly the plan's waypoints on time?

The thesis flew its plans with two vehicles on a 9-m grid at 3.5 m/s (§4.2, Fig 4-2) and found
the spacing dynamically realisable. :func:`fly_plan` simulates each agent following its waypoints
with its own kinematic vehicle (:func:`vehicle_for`), integrated by
:func:`feint._kernels.flight.fly_waypoints`, the integrator the planners' leg times come from too
(:mod:`feint.evaluation.timing`): a unicycle at the agent's speed whose heading turns toward the
next waypoint at most at ``turn_rate`` (pure-pursuit guidance on the waypoint), pushed by an
optional constant wind, reaching a waypoint within ``accept`` metres; a waypoint straight behind
is turned to on the left. At a wait a ``point-mass`` vehicle (a multirotor) holds its position; a
``dubins`` vehicle (a fixed wing) cannot stop and circles at its turn rate. A wait is flown as
the exported mission flies it (:mod:`feint.readwrite.export`): a hold of the planned duration
from the flown arrival, so lateness carries on. The flown times at each waypoint then replace the
plan's, and the one checker (:func:`feint.evaluation.check.check_plan`) says whether the
endurance and the ΔT spacing still hold on the flown timing at the plan's shared points; and the
flown tracks themselves are checked for ΔT: wherever two agents' tracks come within the largest
acceptance radius of each other (or one integration step, if that is longer; off the launch and
recovery legs), their passes must be ΔT apart (:func:`track_spacing`).
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal, cast

import numpy as np

from feint.core.errors import FeintError
from feint.core.plan import AgentPath, Plan
from feint.core.report import Report, markdown_table
from feint.core.scenario import Scenario
from feint.evaluation.check import check_plan, require_plan_of

Model = Literal["point-mass", "dubins"]
MODELS: tuple[Model, ...] = ("point-mass", "dubins")
#: Integration step, s.
DT = 0.05
#: A waypoint not reached within this many times its planned leg (plus a minute) is missed.
PATIENCE = 20.0


@dataclass(frozen=True)
class Vehicle:
    """The kinematic vehicle: ``model``, turn-rate limit (rad/s), acceptance radius (m), wind
    (east, north, m/s)."""

    model: Model = "point-mass"
    turn_rate: float = math.radians(90.0)
    accept: float = 1.0
    wind: tuple[float, float] = (0.0, 0.0)
    #: where ``accept`` was given (the parameter, or the scenario's field), for the message
    #: that refuses it
    accept_from: str = dataclasses.field(default="accept", compare=False)

    def __post_init__(self) -> None:
        if self.model not in MODELS:
            raise FeintError("model", f"must be one of {', '.join(MODELS)}, got {self.model!r}")
        if not (math.isfinite(self.turn_rate) and self.turn_rate > 0):
            raise FeintError("turn_rate", f"must be > 0, got {self.turn_rate!r}")
        if not (math.isfinite(self.accept) and self.accept > 0):
            raise FeintError("accept", f"must be > 0, got {self.accept!r}")
        if not all(math.isfinite(w) for w in self.wind):
            raise FeintError("wind", f"must be finite, got {self.wind!r}")


def vehicle_for(
    scenario: Scenario,
    model: Model | None = None,
    turn_rate: float | None = None,
    accept: float | None = None,
    wind: tuple[float, float] = (0.0, 0.0),
    agent: int = 0,
) -> Vehicle:
    """The vehicle to fly agent number ``agent`` (from 0) of ``scenario`` with: each of
    ``model``, ``turn_rate`` (degrees per second) and ``accept`` as given, else the agent's own
    ``vehicle`` or the scenario's ``agents.vehicle`` (a lateral acceleration turned into a turn
    rate at the agent's speed), else :class:`Vehicle`'s."""
    base = Vehicle()
    ag = scenario.agents[min(agent, len(scenario.agents) - 1)]
    af = ag.vehicle if ag.vehicle is not None else scenario.airframe
    if model is None:
        model = cast(Model, af.model) if af is not None else base.model
    if turn_rate is None and af is not None:
        turn_rate = af.turn_rate_at(ag.speed)
    where = "accept"
    if accept is None:
        if af is not None and af.accept is not None:
            accept, where = af.accept, "agents.vehicle.accept"
        else:
            accept = base.accept
    rate = base.turn_rate if turn_rate is None else math.radians(turn_rate)
    return Vehicle(model, rate, accept, wind, accept_from=where)


def has_vehicle(scenario: Scenario, agent: int) -> bool:
    """Whether agent number ``agent`` has a vehicle block (its own or the scenario's): the
    planners time its legs with the vehicle (:mod:`feint.evaluation.timing`), else as a
    point mass at full speed."""
    ag = scenario.agents[min(agent, len(scenario.agents) - 1)]
    return ag.vehicle is not None or scenario.airframe is not None


@dataclass(frozen=True)
class FlownAgent:
    """One agent as flown: its track (t, x, y), the flown arrival and departure at each
    waypoint, the largest and mean cross-track error (m, from the planned leg) and the
    largest arrival slip (s, flown − planned)."""

    name: str
    track: np.ndarray
    arrive: tuple[float, ...]
    depart: tuple[float, ...]
    max_cross_track: float
    mean_cross_track: float
    max_slip: float
    reached: bool
    min_slip: float = 0.0
    #: flown − planned arrival at each waypoint after the source (s), as far as it was flown
    slips: tuple[float, ...] = ()


def fly_agent(path: AgentPath, speed: float, vehicle: Vehicle) -> FlownAgent:
    """Simulate one agent's waypoints (module docstring) with the one integrator,
    :func:`feint._kernels.flight.fly_waypoints`."""
    from feint._kernels.flight import fly_waypoints

    wps = path.waypoints
    if not wps:
        return FlownAgent(path.name, np.zeros((0, 3)), (), (), 0.0, 0.0, 0.0, True)
    waits = np.array([max(0.0, w.depart - w.arrive) for w in wps])
    track, arr, dep, reached, max_cross, sum_cross, steps = fly_waypoints(
        np.array([w.x for w in wps]),
        np.array([w.y for w in wps]),
        wps[0].arrive,
        wps[0].depart,
        waits,
        speed,
        vehicle.turn_rate,
        vehicle.accept,
        vehicle.wind[0],
        vehicle.wind[1],
        vehicle.model == "dubins",
        DT,
        PATIENCE,
        True,
    )
    arrive = tuple(float(a) for a in arr[:reached])
    depart = tuple(float(d) for d in dep[:reached])
    slips = [fa - w.arrive for fa, w in zip(arrive[1:], wps[1:], strict=False)]
    return FlownAgent(
        path.name,
        track,
        arrive,
        depart,
        max_cross,
        sum_cross / steps if steps else 0.0,
        max(slips, default=0.0),
        reached == len(wps),
        min(slips, default=0.0),
        tuple(slips),
    )


@dataclass(frozen=True)
class TrackGap:
    """Two agents' flown tracks where they come within ``separation`` of each other: the
    smallest time between their passes there (inf where the tracks never meet) and the place."""

    agents: tuple[str, str]
    gap: float
    at: tuple[float, float] | None


def track_spacing(agents: Sequence[FlownAgent], separation: float) -> list[TrackGap]:
    """ΔT on the flown trajectories: for every two agents, the smallest |t_a − t_b| over the
    samples of their tracks that lie within ``separation`` metres of each other (a KD-tree's
    pairs, scipy). The launch leg (source to the first waypoint) and the recovery leg (the last
    waypoint before the target to the target) are left out: two vehicles climb out of and back
    into the same site, which the plan's rule exempts too (docs/formats.md §2), and the
    checker's shared-point rule still judges those legs on the flown times."""
    from scipy.spatial import cKDTree

    def kept(a: FlownAgent) -> np.ndarray:
        track = a.track
        if len(a.arrive) < 3 or not len(track):
            return track[:0]
        t = track[:, 0]
        return track[(t >= a.arrive[1]) & (t <= a.depart[-2])]

    tracks = [kept(a) for a in agents]
    trees = [cKDTree(t[:, 1:3]) if len(t) else None for t in tracks]
    out = []
    for i, j in itertools.combinations(range(len(agents)), 2):
        ti, tj = trees[i], trees[j]
        gap, at = math.inf, None
        if ti is not None and tj is not None:
            pairs = ti.sparse_distance_matrix(tj, separation, output_type="ndarray")
            if len(pairs):
                dt = np.abs(tracks[i][pairs["i"], 0] - tracks[j][pairs["j"], 0])
                k = int(np.argmin(dt))
                gap = float(dt[k])
                row = tracks[i][pairs["i"][k]]
                at = (float(row[1]), float(row[2]))
        out.append(TrackGap((agents[i].name, agents[j].name), gap, at))
    return out


@dataclass(frozen=True)
class FlightReport(Report):
    """The flight check: each agent as flown, the plan with the flown times, the violations
    (endurance and spacing on the flown timing, and spacing on the flown tracks; empty when
    they hold), and the tracks' smallest time gaps per pair of agents."""

    agents: tuple[FlownAgent, ...]
    flown: Plan | None
    violations: tuple[str, ...]
    track_gaps: tuple[TrackGap, ...] = ()
    #: the distance within which two tracks meet: the acceptance radius, or one step if longer
    separation: float = 0.0
    #: the scenario's ΔT (s) the tracks' gaps are judged against
    spacing: float = 0.0

    @property
    def holds(self) -> bool:
        return self.flown is not None and not self.violations

    def _agent_rows(self) -> list[dict[str, Any]]:
        return [
            {
                "agent": a.name,
                "reached": a.reached,
                "max_cross_track_m": a.max_cross_track,
                "mean_cross_track_m": a.mean_cross_track,
                "max_slip_s": a.max_slip,
                "min_slip_s": a.min_slip,
                "slips_s": list(a.slips),
                "flown_end_s": a.depart[-1] if a.depart else None,
            }
            for a in self.agents
        ]

    def _gap_rows(self) -> list[dict[str, Any]]:
        return [
            {
                "agents": list(pair.agents),
                "gap_s": pair.gap if math.isfinite(pair.gap) else None,
                "at": None if pair.at is None else list(pair.at),
            }
            for pair in self.track_gaps
        ]

    def to_dict(self) -> dict[str, Any]:
        """``holds``, ``violations``, ``separation_m``, the ``agents`` rows and the
        ``track_gaps`` of docs/formats.md §8 (the tracks themselves left out)."""
        return {
            "holds": self.holds,
            "violations": list(self.violations),
            "separation_m": self.separation,
            "agents": self._agent_rows(),
            "track_gaps": self._gap_rows(),
        }

    def lines(self) -> list[str]:
        """The report as text: per agent its cross-track error and arrival slip, per two agents
        whose tracks meet their smallest gap, each violation, and the verdict."""
        out = [
            f"{a.name}: cross-track max {a.max_cross_track:.2f} m, mean "
            f"{a.mean_cross_track:.2f} m; arrival slip max {a.max_slip:.2f} s"
            + ("" if a.reached else "; waypoints not reached")
            for a in self.agents
        ]
        out += [
            f"{pair.agents[0]}, {pair.agents[1]}: flown tracks within {self.separation:g} m "
            f"at least {pair.gap:.2f} s apart (spacing {self.spacing:g} s)"
            for pair in self.track_gaps
            if math.isfinite(pair.gap)
        ]
        out += list(self.violations)
        out.append("flown plan holds" if self.holds else "flown plan breaks the mission")
        return out

    def markdown_sections(self) -> list[tuple[str, str]]:
        """The verdict, a table of the agents and one of the track gaps, and the violations."""
        head = markdown_table(
            ["field", "value"],
            [["holds", self.holds], ["separation_m", self.separation], ["spacing", self.spacing]],
        )
        agents = self._agent_rows()
        parts = [("", head)]
        if agents:
            cols = [c for c in agents[0] if c != "slips_s"]
            parts.append(("agents", markdown_table(cols, [[r[c] for c in cols] for r in agents])))
        gaps = self._gap_rows()
        if gaps:
            cols = list(gaps[0])
            parts.append(("track_gaps", markdown_table(cols, [[r[c] for c in cols] for r in gaps])))
        if self.violations:
            parts.append(("violations", "\n".join(f"- {v}" for v in self.violations)))
        return parts


def fly_plan(
    scenario: Scenario, plan: Plan, vehicle: Vehicle | Sequence[Vehicle] | None = None
) -> FlightReport:
    """The flight check of thesis §4.2 on ``plan`` (module docstring).

    Parameters
    ----------
    scenario : Scenario
        The mission; its fleet's speeds and ΔT judge the flight.
    plan : Plan
        A valid plan of ``scenario``.
    vehicle : Vehicle or sequence of Vehicle, optional
        The kinematic vehicle of every agent, or one per agent of the plan; by default each
        agent's own (:func:`vehicle_for`: the agent's vehicle, else the scenario's, else
        :class:`Vehicle`).

    Returns
    -------
    FlightReport
        Each agent as flown, the plan with the flown times (None when a waypoint is not
        reached) and the violations on the flown timing and tracks.

    Raises
    ------
    FeintError
        At ``plan`` for a plan that is not a valid plan of ``scenario``; at the acceptance
        radius's source (``accept`` or ``agents.vehicle.accept``) for a radius of half the
        shortest leg or more.
    """
    n = len(plan.agents)
    if vehicle is None:
        vehicles = tuple(vehicle_for(scenario, agent=k) for k in range(n))
    elif isinstance(vehicle, Vehicle):
        vehicles = (vehicle,) * n
    else:
        vehicles = tuple(vehicle)
    require_plan_of(scenario, plan, valid=True, doing="nothing flown")
    for p, v in zip(plan.agents, vehicles, strict=True):
        legs = [
            math.hypot(b.x - a.x, b.y - a.y)
            for a, b in itertools.pairwise(p.waypoints)
            if (a.x, a.y) != (b.x, b.y)
        ]
        if legs and v.accept >= 0.5 * min(legs):
            raise FeintError(
                v.accept_from,
                f"{v.accept:g} m is half the shortest leg ({min(legs):.3g} m) or more: "
                "waypoints would count as reached before they are flown",
            )
    # the checker matches agents by position; so do the fleet's speeds
    flown_agents = tuple(
        fly_agent(p, scenario.agents[min(k, len(scenario.agents) - 1)].speed, v)
        for k, (p, v) in enumerate(zip(plan.agents, vehicles, strict=True))
    )
    if not all(a.reached for a in flown_agents):
        missed = [a.name for a in flown_agents if not a.reached]
        return FlightReport(
            flown_agents,
            None,
            (f"waypoints not reached by {', '.join(missed)}",),
            spacing=scenario.spacing,
        )
    paths = []
    for p, f in zip(plan.agents, flown_agents, strict=True):
        wps = tuple(
            dataclasses.replace(w, arrive=a, depart=d)
            for w, a, d in zip(p.waypoints, f.arrive, f.depart, strict=True)
        )
        paths.append(dataclasses.replace(p, waypoints=wps))
    flown = dataclasses.replace(plan, agents=tuple(paths), feasible=True)
    report = check_plan(scenario, flown)
    kept = [
        f"{v.kind}: {v.agent + ' ' if v.agent else ''}{v.message}"
        for v in report.violations
        if v.kind in ("endurance", "spacing")
    ]
    # samples lie a step apart: two tracks crossing are always found within a step of each other
    wind = max((math.hypot(*v.wind) for v in vehicles), default=0.0)
    step = (max(a.speed for a in scenario.agents) + wind) * DT
    separation = max([step, *(v.accept for v in vehicles)])
    gaps = tuple(track_spacing(flown_agents, separation))
    for pair in gaps:
        if pair.gap < scenario.spacing - 1e-6 and pair.at is not None:
            kept.append(
                f"spacing: {pair.agents[0]} and {pair.agents[1]} fly within {separation:g} m of "
                f"each other at ({pair.at[0]:.2f}, {pair.at[1]:.2f}) only {pair.gap:.3f} s apart < "
                f"spacing {scenario.spacing:g} s (flown tracks)"
            )
    return FlightReport(flown_agents, flown, tuple(kept), gaps, separation, scenario.spacing)


__all__ = [
    "DT",
    "MODELS",
    "FlightReport",
    "FlownAgent",
    "TrackGap",
    "Vehicle",
    "fly_agent",
    "fly_plan",
    "has_vehicle",
    "track_spacing",
    "vehicle_for",
]
