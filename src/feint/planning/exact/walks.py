"""From a routing solution to timed walks (thesis Fig 2-18, "rebuild each agent's path").

A solution of a routing model is a set of arcs per agent. :func:`walks_from_arcs` rebuilds
each agent's walk from its launch node (an Euler trail) and its detached cycles (subtours,
Fig 2-19);
:func:`patch_walk` splices the cycles a walk needs back into it; :func:`routes_to_plan` times
the walks into a :class:`~feint.core.plan.Plan`, each leg in its vehicle's time
(:mod:`feint.evaluation.timing`; a point mass at full speed). The staged methods
(:mod:`feint.planning.recursive`) reuse :class:`Routes` and :func:`routes_to_plan`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import networkx as nx

from feint.core.graph import EnvironmentGraph
from feint.core.params import Objective
from feint.core.plan import Plan
from feint.core.scenario import Agent, Scenario
from feint.evaluation.timing import schedule_agent
from feint.planning.exact.agents import agent_sites, airborne_loiter, carries, reference_sensor


@dataclass(frozen=True)
class Routes:
    """A solution of a routing model: per agent the walk from its launch node and detached
    cycles, and the areas of interest it loiters at."""

    walks: tuple[tuple[int, ...], ...]
    cycles: tuple[tuple[tuple[int, ...], ...], ...]
    loiters: tuple[frozenset[int], ...]

    @classmethod
    def connected(cls, walks: Iterable[Iterable[int]], loiters: Iterable[Iterable[int]]) -> Routes:
        """Walks with no detached cycle (CP-SAT's circuits, a warm start, the staged methods)."""
        ws = tuple(tuple(w) for w in walks)
        return cls(ws, tuple(() for _ in ws), tuple(frozenset(x) for x in loiters))


def walks_from_arcs(
    sources: Sequence[int],
    targets: Sequence[int],
    chosen: list[list[tuple[int, int]]],
    loiters: list[set[int]],
    directed: bool = True,
) -> Routes:
    """Per agent k, an Euler trail ``sources[k]`` → ``targets[k]`` (its launch and recovery
    node) through the arcs connected to its launch node, and an Euler circuit of every other
    component (a subtour). ``directed=False`` reads each pair as an undirected edge, repeated
    as often as it is flown (the undirected model's multiplicities)."""
    walks, cycles = [], []
    for source, target, arcs in zip(sources, targets, chosen, strict=True):
        net = nx.MultiDiGraph() if directed else nx.MultiGraph()
        net.add_edges_from(arcs)
        net.add_node(source)
        view = net.to_undirected(as_view=True) if directed else net
        main = nx.node_connected_component(view, source)
        sub = net.subgraph(main)
        if sub.number_of_edges() == 0:
            walk = [source]
        elif source == target:
            walk = [source] + [v for _, v in nx.eulerian_circuit(sub, source=source)]
        else:
            walk = [source] + [v for _, v in nx.eulerian_path(sub, source=source)]
        cyc = []
        rest = net.subgraph(set(net.nodes) - main)
        comps = nx.weakly_connected_components(rest) if directed else nx.connected_components(rest)
        for comp in comps:
            c = rest.subgraph(comp)
            if c.number_of_edges():
                start = min(comp)
                cyc.append(
                    tuple([start, *[v for _, v in nx.eulerian_circuit(c, source=start)][:-1]])
                )
        walks.append(tuple(walk))
        cycles.append(tuple(cyc))
    return Routes(tuple(walks), tuple(cycles), tuple(frozenset(x) for x in loiters))


def splice(
    walk: list[int],
    cycle: tuple[int, ...],
    dist: Any,
    keep: frozenset[frozenset[int]] = frozenset(),
) -> list[int]:
    """Insert a closed cycle into a walk where the detour is cheapest (patching a subtour):
    in place of a hop u → w (u → cycle → w), or as an out-and-back from u (u → cycle → u → w).
    A hop whose edge {u, w} is in ``keep`` (a reference edge: it must stay flown) is never
    replaced, so the reference stays covered."""
    best = (math.inf, 0, 0, False)
    for p, u in enumerate(walk):
        w = walk[p + 1] if p + 1 < len(walk) else None
        for r, c in enumerate(cycle):
            if w is not None and frozenset((u, w)) not in keep:
                extra = dist[u, c] + dist[c, w] - dist[u, w]
                if extra < best[0]:
                    best = (extra, p, r, False)
            back = dist[u, c] + dist[c, u]
            if back < best[0]:
                best = (back, p, r, True)
    _, p, r, out_and_back = best
    rotated = [*cycle[r:], *cycle[:r], cycle[r]]
    return walk[: p + 1] + rotated + ([walk[p]] if out_and_back else []) + walk[p + 1 :]


def patch_walk(
    walk: list[int],
    cycles: tuple[tuple[int, ...], ...],
    loiters: frozenset[int],
    graph: EnvironmentGraph,
    agent: Agent,
    reference: frozenset[frozenset[int]],
    objective: Objective,
) -> list[int]:
    """Patch an agent's detached cycles into its walk (a time-limited incumbent with
    subtours). A cycle that flies a reference edge (of ``reference``: the edges whose pass by
    this agent counts) or holds an area the agent loiters at, and is not on the walk, is
    required: it is spliced (:func:`splice`). The others are optional: under ``time`` they are
    dropped (they only add airborne time); under ``cost`` one is spliced when that lowers the
    walk's cost (a deception loop whose negative cost outweighs the detour) and keeps its
    airborne time within the endurance, and is dropped otherwise (so that patching never
    breaks the endurance). An area at the walk's own ends is loitered on the ground."""
    loiter = airborne_loiter(graph.areas, walk[0], walk[-1])

    def edges(seq: tuple[int, ...] | list[int], closed: bool) -> set[frozenset[int]]:
        hops = list(itertools.pairwise(seq)) + ([(seq[-1], seq[0])] if closed else [])
        return {frozenset(h) for h in hops if h[0] != h[1]}

    def cost(w: list[int]) -> float:
        return float(sum(graph.cost(a, b, agent) for a, b in itertools.pairwise(w) if a != b))

    def airborne(w: list[int]) -> float:
        extra = sum(loiter[v] for v in loiters if v in w)
        length = float(sum(graph.distance[a, b] for a, b in itertools.pairwise(w) if a != b))
        return length / agent.speed + extra

    required: list[tuple[int, ...]] = []
    optional: list[tuple[int, ...]] = []
    for cyc in cycles:
        missing = (edges(cyc, True) & reference) - edges(walk, False)
        held = any(v in loiters and v not in walk for v in cyc)
        (required if missing or held else optional).append(cyc)
    for cyc in required:
        walk = splice(walk, cyc, graph.distance, reference)
    if objective == "cost":
        for cyc in optional:
            trial = splice(walk, cyc, graph.distance, reference)
            if cost(trial) < cost(walk) and airborne(trial) <= agent.endurance:
                walk = trial
    return walk


def routes_to_plan(
    scenario: Scenario,
    graph: EnvironmentGraph,
    routes: Routes,
    method: str,
    patch: bool = False,
    objective: Objective = "cost",
) -> Plan:
    """Timed plan of a routing solution, launch 0, loiter at the assigned areas (first visit;
    an area at the agent's recovery node on the last waypoint, where, like one at its launch
    node on the first, its loiter is outside airborne time), each leg in its vehicle's time
    (:func:`feint.evaluation.timing.schedule_agent`; a point mass at full speed); with
    ``patch`` the detached cycles are patched into the walks for ``objective``
    (:func:`patch_walk`; the reference edges count for an agent carrying the reference's
    sensor)."""
    loiter = dict(graph.areas)
    reference = frozenset(
        frozenset((graph.index[u], graph.index[v])) for u, v in scenario.reference_edges
    )
    _, recovery = agent_sites(scenario, graph)
    sensor = reference_sensor(scenario)
    agents = []
    for k, ag in enumerate(scenario.agents):
        walk = list(routes.walks[k])
        if patch:
            own = reference if carries(ag, sensor) else frozenset()  # its pass counts
            walk = patch_walk(walk, routes.cycles[k], routes.loiters[k], graph, ag, own, objective)
        waits = [0.0] * len(walk)
        for v in routes.loiters[k]:
            at = [p for p, node in enumerate(walk) if node == v]
            if at:
                waits[at[-1] if v == recovery[k] else at[0]] = loiter[v]
        agents.append(schedule_agent(scenario, graph, k, walk, waits))
    return Plan(scenario.name, method, tuple(agents))
