"""What a planning method honours of a mixed fleet (thesis §5.2: "heterogeneous vehicle types
and those with potential mission limitations").

A scenario's fleet may differ from one type flying from ``source`` to ``target`` in the ways
:data:`FEATURES` names. Every method either plans for such a fleet or refuses it in one line
(exit 2): :func:`require_one_type`, called for every method by
:func:`feint.planning.methods.solve` (and by :func:`feint.planning.game.equilibrium.solve_game`,
which ``feint game`` runs directly) with the features the method honours (:data:`LIMITS`).
Agents that differ only in cruise altitude need nothing of a planner (the plan is flat; the
exports give each agent its own altitude).
"""

from __future__ import annotations

from collections.abc import Collection
from typing import TYPE_CHECKING

from feint.core.errors import FeintError

if TYPE_CHECKING:
    from feint.core.scenario import Scenario

#: What a fleet may ask of a planner beyond one type, with how a refusal names it.
FEATURES: dict[str, str] = {
    "speeds": "mixed speeds",
    "endurance": "mixed endurance",
    "vehicles": "mixed vehicles",
    "sites": "own launch or recovery sites",
    "sensors": "required sensors not every agent carries",
}


#: Every feature: the randomized generators (Algorithm 3.1 and the annealer) fly each agent at
#: its own speed and endurance from its own launch to its own recovery site, and give what
#: requires a sensor only to an agent carrying it (:class:`feint._kernels.problem.Problem`).
ALL_FEATURES: frozenset[str] = frozenset(FEATURES)

#: What the staged methods (Algorithms 2.1/2.2, exhaustive search) honour: their state is one
#: agent template's moves from ``source`` to ``target`` (one speed, one endurance, no sensors),
#: so only a vehicle of its own, which the flat plan does not depend on (each agent's vehicle
#: is the exports' and ``feint fly``'s).
STAGED_HONOURS: frozenset[str] = frozenset({"vehicles"})

#: What each method honours of a mixed fleet where it is not every feature
#: (:data:`ALL_FEATURES`): :func:`honours`. One line per limit, so that a method whose model
#: comes to take the fleet's types loses its limit by deleting its line.
LIMITS: dict[str, frozenset[str]] = {
    "recursive": STAGED_HONOURS,
    "exhaustive": STAGED_HONOURS,
    "game": frozenset(),  # the game's strategies are walks of one agent type (thesis §3.2)
}


def honours(method: str) -> frozenset[str]:
    """The :data:`FEATURES` ``method`` plans for: its :data:`LIMITS`, else every feature.

    Examples
    --------
    >>> sorted(honours("recursive"))
    ['vehicles']
    >>> honours("randomized") == ALL_FEATURES
    True
    """
    return LIMITS.get(method, ALL_FEATURES)


def fleet_features(scenario: Scenario) -> tuple[str, ...]:
    """The :data:`FEATURES` the scenario's fleet has, in their order: agents of different
    speeds, endurances or vehicles; an agent launching or recovering elsewhere than at
    ``source`` and ``target``; a sensor an area of interest or the reference requires that not
    every agent carries.

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> fleet_features(load_scenario("urban-sample"))
    ()
    """
    agents = scenario.agents
    n = len(agents)
    found = {
        "speeds": len({a.speed for a in agents}) > 1,
        "endurance": len({a.endurance for a in agents}) > 1,
        "vehicles": len({scenario.vehicle_of(k) for k in range(n)}) > 1,
        "sites": any(
            (scenario.launch_of(k), scenario.recovery_of(k)) != (scenario.source, scenario.target)
            for k in range(n)
        ),
        "sensors": any(s not in a.sensors for s in scenario.required_sensors for a in agents),
    }
    return tuple(f for f in FEATURES if found[f])


def require_one_type(
    scenario: Scenario, method: str, honoured: Collection[str] | None = None
) -> None:
    """Refuse a fleet with a feature (:func:`fleet_features`) that ``method`` does not honour.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    method : str
        The method's name, for the message.
    honoured : collection of str, optional
        The :data:`FEATURES` the method plans for (default: :func:`honours`).

    Raises
    ------
    FeintError
        At ``agents``, naming the method and each feature it does not honour.
    """
    ok = honours(method) if honoured is None else honoured
    missing = [FEATURES[f] for f in fleet_features(scenario) if f not in ok]
    if missing:
        raise FeintError(
            "agents",
            f"method {method!r} plans for one agent type; this fleet has {'; '.join(missing)}",
        )


__all__ = [
    "ALL_FEATURES",
    "FEATURES",
    "LIMITS",
    "STAGED_HONOURS",
    "fleet_features",
    "honours",
    "require_one_type",
]
