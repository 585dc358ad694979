"""What a planning method honours of a mixed fleet (thesis §5.2: "heterogeneous vehicle types
and those with potential mission limitations").

A scenario's fleet may differ from one type flying from ``source`` to ``target`` in the ways
:data:`FEATURES` names. Every method either plans for such a fleet or refuses it in one line
(exit 2): :func:`require_one_type`, called for every method by
:func:`feint.planning.methods.solve` with the features the method's row of the method table
says it honours (``Method.honours``). Agents that differ only in cruise altitude need nothing
of a planner (the plan is flat; the exports give each agent its own altitude).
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

#: What the exact models (``milp``, ``cpsat``) honour: nothing until their models take the
#: fleet's types; making them fleet-aware is lifting this one entry to :data:`ALL_FEATURES`.
EXACT_HONOURS: frozenset[str] = frozenset()

#: What the staged methods (Algorithms 2.1/2.2, exhaustive search) honour: their state is one
#: agent template's moves from ``source`` to ``target`` (one speed, one endurance, no sensors),
#: so only a vehicle of its own, which the flat plan does not depend on (each agent's vehicle
#: is the exports' and ``feint fly``'s).
STAGED_HONOURS: frozenset[str] = frozenset({"vehicles"})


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


def require_one_type(scenario: Scenario, method: str, honours: Collection[str] = ()) -> None:
    """Refuse a fleet with a feature (:func:`fleet_features`) that ``method`` does not honour.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    method : str
        The method's name, for the message.
    honours : collection of str
        The :data:`FEATURES` the method plans for.

    Raises
    ------
    FeintError
        At ``agents``, naming the method and each feature it does not honour.
    """
    missing = [FEATURES[f] for f in fleet_features(scenario) if f not in honours]
    if missing:
        raise FeintError(
            "agents",
            f"method {method!r} plans for one agent type; this fleet has {'; '.join(missing)}",
        )


__all__ = [
    "ALL_FEATURES",
    "EXACT_HONOURS",
    "FEATURES",
    "STAGED_HONOURS",
    "fleet_features",
    "require_one_type",
]
