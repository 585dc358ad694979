"""Player one's strategies in the game of passes (``observe="passes"``): every walk of the
scenario's one agent within its endurance, with its timed passes over route edges — what
``feint evaluate``'s observers see (docs/formats.md §3 and §5)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from feint.core import clock
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph
from feint.core.scenario import Scenario
from feint.core.tolerances import EPS_S
from feint.planning.game.errors import GameTimeLimit, GameTooLarge
from feint.planning.game.routes import RouteSet

#: At most this many walks are enumerated for ``observe="passes"``.
MAX_WALKS = 200_000
#: The walk search reads the clock once per this many nodes visited.
_CLOCK_EVERY = 4096


@dataclass(frozen=True)
class Walk:
    """A walk of the one agent: its nodes (ids), the areas it loiters at, and its passes over
    route edges in order as (depart time, edge index, direction)."""

    nodes: tuple[str, ...]
    loiters: tuple[str, ...]
    passes: tuple[tuple[float, int, int], ...]

    @property
    def mask(self) -> int:
        """The route edges the walk flies, as a bit mask."""
        out = 0
        for _, e, _ in self.passes:
            out |= 1 << e
        return out


def _time_to_target(graph: EnvironmentGraph, speed: float) -> dict[int, float]:
    """The least flight time from each node to the target over the model's arcs."""
    import networkx as nx

    dg = nx.DiGraph()
    dg.add_weighted_edges_from((i, j, float(graph.distance[i, j]) / speed) for i, j in graph.arcs())
    if graph.target not in dg:
        return {}
    out: dict[int, float] = nx.single_source_dijkstra_path_length(
        dg.reverse(copy=False), graph.target
    )
    return out


def enumerate_walks(
    scenario: Scenario,
    graph: EnvironmentGraph,
    rs: RouteSet,
    limit: int = MAX_WALKS,
    deadline: float = math.inf,
) -> list[Walk]:
    """Every walk of the scenario's one agent from source to target over the model's arcs
    (``graph.arcs()``) within its endurance that visits every area of interest, loitering at
    the first visit (at the target: on arrival, outside airborne time, as the exact methods
    time it). Depth-first, pruned by the time-shortest path to the target.

    Raises
    ------
    FeintError
        ``observe`` when the fleet has more than one agent; :class:`GameTooLarge`
        (``scenario``) when the walks exceed ``limit``.
    GameTimeLimit
        When the clock passes ``deadline`` before every walk is found.
    """
    if len(scenario.agents) != 1:
        raise FeintError(
            "observe",
            f"passes are enumerated for one agent; the fleet has {len(scenario.agents)}",
        )
    ag = scenario.agents[0]
    budget = ag.endurance + EPS_S
    succ: dict[int, list[int]] = {}
    for i, j in graph.arcs():
        succ.setdefault(i, []).append(j)
    to_target = _time_to_target(graph, ag.speed)
    edge_of: dict[tuple[str, str], tuple[int, int]] = {}
    for e, (u, v) in enumerate(rs.edges):
        edge_of[u, v] = (e, 1)
        edge_of[v, u] = (e, -1)
    loiter = dict(graph.airborne_loiter)
    areas = frozenset(v for v, _ in graph.areas)
    ids, target = graph.ids, graph.target
    out: list[Walk] = []
    visits = [0]

    def visit(
        node: int,
        t: float,
        path: list[int],
        seen: frozenset[int],
        passes: list[tuple[float, int, int]],
    ) -> None:
        visits[0] += 1
        if visits[0] % _CLOCK_EVERY == 0 and clock.now() >= deadline:
            raise GameTimeLimit(f"the time limit ran out after {len(out):,} walks")
        if node == target and len(path) > 1 and seen >= areas - {target}:
            if len(out) >= limit:
                raise GameTooLarge(
                    "scenario",
                    f"more than {limit:,} walks within the endurance: the game of "
                    "passes is for small scenarios (try observe 'set')",
                )
            at = sorted(ids[v] for v in (seen | ({target} & areas)))
            out.append(Walk(tuple(ids[v] for v in path), tuple(at), tuple(passes)))
        for nxt in succ.get(node, ()):
            arrive = t + float(graph.distance[node, nxt]) / ag.speed
            wait = loiter.get(nxt, 0.0) if nxt in areas and nxt not in seen else 0.0
            if arrive + wait + to_target.get(nxt, math.inf) > budget:
                continue
            hop = edge_of.get((ids[node], ids[nxt]))
            if hop:
                passes.append((round(t, 6), *hop))
            path.append(nxt)
            visit(nxt, arrive + wait, path, seen | ({nxt} & areas), passes)
            path.pop()
            if hop:
                passes.pop()

    # the source's loiter is outside airborne time: the walk starts at t = 0
    visit(graph.source, 0.0, [graph.source], frozenset({graph.source}) & areas, [])
    return out


__all__ = ["MAX_WALKS", "Walk", "enumerate_walks"]
