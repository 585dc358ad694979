"""What each agent of a fleet, mixed or not (thesis §5.2), brings to the exact methods: its own
launch and recovery node, the areas of interest whose loiter it may fly (it carries their
sensor), whether its pass over the reference counts (it carries the reference's sensor, where
the scenario names one), and its airborne loiter — an area's t_v, or 0 at its own launch and
recovery node, where it loiters on the ground (docs/formats.md §2).

Written once for the models (:class:`~feint.planning.exact.models.routing.RoutingData`), the
walks (:func:`feint.planning.exact.walks.routes_to_plan`) and the warm starts. Plain Python
on node indices of the environment graph.
"""

from __future__ import annotations

from collections.abc import Iterable

from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph
from feint.core.parts import Agent
from feint.core.scenario import Scenario


def agent_sites(
    scenario: Scenario, graph: EnvironmentGraph
) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """Per agent, the graph index of its launch node and of its recovery node
    (:meth:`Scenario.launch_of`, :meth:`Scenario.recovery_of`: its own, else ``source`` and
    ``target``)."""
    n = len(scenario.agents)
    starts = tuple(graph.index[scenario.launch_of(k)] for k in range(n))
    ends = tuple(graph.index[scenario.recovery_of(k)] for k in range(n))
    return starts, ends


def airborne_loiter(
    areas: Iterable[tuple[int, float]], launch: int, recovery: int
) -> dict[int, float]:
    """One agent's airborne loiter at each area of interest v: t_v, or 0 at its own launch
    or recovery node, where it loiters before its take-off or after its landing, outside
    airborne time (:attr:`EnvironmentGraph.airborne_loiter` for an agent at ``source`` and
    ``target``)."""
    return {v: (0.0 if v in (launch, recovery) else t) for v, t in areas}


def carries(agent: Agent, sensor: str | None) -> bool:
    """Whether ``agent`` may observe what requires ``sensor`` (None: any agent may)."""
    return sensor is None or sensor in agent.sensors


def reference_sensor(scenario: Scenario) -> str | None:
    """The sensor an agent must carry for its pass over a reference edge to count: the
    scenario's ``reference_sensor``, or None (any agent's pass counts)."""
    return scenario.reference_sensor


def reference_coverers(scenario: Scenario) -> tuple[int, ...] | None:
    """The agents whose pass over a reference edge counts (those carrying
    :func:`reference_sensor`); None when the reference requires no sensor.

    Raises
    ------
    FeintError
        At ``reference_sensor`` when no agent carries it.
    """
    sensor = reference_sensor(scenario)
    if sensor is None:
        return None
    out = tuple(k for k, a in enumerate(scenario.agents) if carries(a, sensor))
    if not out:
        raise FeintError("reference_sensor", f"no agent carries {sensor!r}")
    return out


def barred_loiters(scenario: Scenario, graph: EnvironmentGraph) -> frozenset[tuple[int, int]]:
    """The pairs (v, k) of an area of interest v that requires a sensor agent k does not
    carry: k may fly over v, but its loiter there does not count (thesis §5.2).

    Raises
    ------
    FeintError
        At ``areas_of_interest[i].sensor`` when no agent carries the sensor area i requires.
    """
    out: set[tuple[int, int]] = set()
    for i, area in enumerate(scenario.areas_of_interest):
        barred = [k for k, a in enumerate(scenario.agents) if not carries(a, area.sensor)]
        if len(barred) == len(scenario.agents):
            raise FeintError(f"areas_of_interest[{i}].sensor", f"no agent carries {area.sensor!r}")
        out.update((graph.index[area.node], k) for k in barred)
    return frozenset(out)


__all__ = [
    "agent_sites",
    "airborne_loiter",
    "barred_loiters",
    "carries",
    "reference_coverers",
    "reference_sensor",
]
