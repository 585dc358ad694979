"""A plan on plain arrays: the adapter between :class:`~feint.core.plan.Plan` and the numba kernels.

Both the checker (:mod:`feint.evaluation.check`) and the metrics (:mod:`feint.evaluation.metrics`)
evaluate a plan through the kernels of :mod:`feint._kernels.spacing` and
:mod:`feint._kernels.correlation`; this module sits below both, so neither imports the other.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from feint.core.graph import EnvironmentGraph
from feint.core.plan import Plan


@dataclass(frozen=True)
class PlanArrays:
    """``node[i], x[i], y[i], arrive[i], depart[i]`` for every waypoint of every agent, agents
    one after the other; ``start[a]:start[a + 1]`` are agent ``a``'s waypoints."""

    node: np.ndarray
    x: np.ndarray
    y: np.ndarray
    arrive: np.ndarray
    depart: np.ndarray
    start: np.ndarray

    @property
    def known(self) -> bool:
        """Every waypoint names a node of the graph."""
        return not bool((self.node < 0).any())


def plan_arrays(plan: Plan, graph: EnvironmentGraph) -> PlanArrays:
    """Flatten a plan; unknown nodes get index -1."""
    wps = [w for a in plan.agents for w in a.waypoints]
    start = np.zeros(len(plan.agents) + 1, dtype=np.int64)
    for k, a in enumerate(plan.agents):
        start[k + 1] = start[k] + len(a.waypoints)
    return PlanArrays(
        node=np.array([graph.index.get(w.node, -1) for w in wps], dtype=np.int64),
        x=np.array([w.x for w in wps], dtype=np.float64),
        y=np.array([w.y for w in wps], dtype=np.float64),
        arrive=np.array([w.arrive for w in wps], dtype=np.float64),
        depart=np.array([w.depart for w in wps], dtype=np.float64),
        start=start,
    )


__all__ = ["PlanArrays", "plan_arrays"]
