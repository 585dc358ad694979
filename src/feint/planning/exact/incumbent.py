"""The exact methods' primal side: a plan from OR-Tools' routing library, found before the
solver starts and handed to it (HiGHS's MIP start, CP-SAT's hints).

Problems 1 and 2 are posed to the routing library over the *required elements* of the mission
(thesis §2.2): every reference edge {u, v} ∈ p_r as a pair of routing nodes, one per
direction, in a disjunction that takes exactly one (fly u → v or v → u), and every area of
interest away from the source and the target as a routing node whose service time is its
loiter. A vehicle's transit between two elements is the time-shortest path over the model's
arcs from the exit of the first to the entry of the second, plus the first's own service
(an edge's flight time, an area's loiter). Endurance is the time dimension's capacity; the
min–max objective is the dimension's global span cost (Problem 1: time; Problem 2: cost, the
arc costs c_ij of :meth:`feint.core.graph.EnvironmentGraph.cost`, clipped at zero because the
library takes none below it), the sum of the arc costs its tie-breaker.

Under Problem 2 a negative-cost deception edge pays for being flown, and the routing library
cannot see it: :func:`fill_deception` then adds out-and-back hops over such edges at the
walks' nodes while the endurance allows, best price per second first.

The first solution (cheapest arc, then local descent to a local optimum) takes well under a
second at the sizes feint plans; with more agents than one and a time budget, guided local
search continues for :data:`SEARCH_SHARE` of it (at most :data:`SEARCH_MAX_S`, or
:data:`SEARCH_MAX_COMPLETE_S` over a complete arc set), or until it meets the farthest-element
bound. Areas of
interest at the source or the target are loitered outside airborne time
(:attr:`~feint.core.graph.EnvironmentGraph.airborne_loiter`) by the first agent.
"""

from __future__ import annotations

import itertools
import math
from collections import Counter
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.sparse import csr_array
from scipy.sparse.csgraph import shortest_path

from feint.core import clock
from feint.core.graph import EnvironmentGraph
from feint.core.params import Objective
from feint.core.scenario import Scenario
from feint.planning.exact.models.routing import RoutingData

#: Routing works in integers: times and costs in units of 1/SCALE.
SCALE = 1000
#: Share of the routing budget that guided local search may take after the first solution,
#: and the most seconds it takes whatever the budget (the solver has the rest).
SEARCH_SHARE = 0.25
SEARCH_MAX_S = 3.0
#: The most over a complete arc set (every pair of nodes adjacent). There, with several
#: agents, the MILP's bound stays near the farthest element's and neither solver improves the
#: start, so the plan is the search's, and SEARCH_MAX_S leaves it short of where longer
#: searches end; on street graphs the MILP proves what the search found (benchmarks/README.md,
#: Exact methods at scale).
SEARCH_MAX_COMPLETE_S = 6.0
#: Seconds the local descent after the first solution may take (it stops at a local optimum
#: sooner on small instances).
DESCENT_S = 1.0
#: The same for one agent over a complete arc set: its MILP is the textbook tour loop, strong
#: from its first LP, so the start has only to exist (benchmarks/README.md, Exact methods at
#: scale). When no first solution comes within it, the descent runs again with DESCENT_S.
DESCENT_ONE_S = 0.2
#: Global span coefficient: the min–max term's weight against the sum of arc costs.
SPAN_WEIGHT = 100


@dataclass(frozen=True)
class Element:
    """A required element: an area of interest (``node``, entry = exit) or one direction of
    a reference edge (entry → exit)."""

    entry: int
    exit: int
    area: int | None = None


@dataclass(frozen=True)
class ShortestPaths:
    """Time-shortest paths over the model's arcs: metres and predecessors (SciPy Dijkstra)."""

    length: np.ndarray
    pred: np.ndarray

    @classmethod
    def weighted(cls, d: RoutingData, weight: dict[tuple[int, int], float]) -> ShortestPaths:
        """Shortest paths for arc weights ≥ 0 (a tiny floor keeps zero-weight arcs)."""
        tail, head = np.array(d.arcs, dtype=np.int64).reshape(-1, 2).T
        w = np.array([max(0.0, weight[a]) for a in d.arcs], dtype=float) + 1e-12
        adj = csr_array((w, (tail, head)), shape=(d.n, d.n))
        length, pred = shortest_path(adj, method="D", directed=True, return_predecessors=True)
        return cls(length, pred)

    @classmethod
    def of(cls, d: RoutingData, graph: EnvironmentGraph) -> ShortestPaths:
        """Metres over the model's arcs."""
        return cls.weighted(d, {(i, j): float(graph.distance[i, j]) for i, j in d.arcs})

    def path(self, i: int, j: int) -> list[int]:
        """Nodes after i up to j on a shortest path (empty when i = j)."""
        out = []
        while j != i:
            out.append(int(j))
            j = int(self.pred[i, j])
            if j < 0:
                raise ValueError("no path")
        return out[::-1]

    def along(
        self, d: RoutingData, value: dict[tuple[int, int], float], rows: list[int], cols: list[int]
    ) -> np.ndarray:
        """Σ value over the arcs of the shortest path from each of ``rows`` to each of
        ``cols``: one pass per row down its shortest-path tree, in order of length."""
        out = np.zeros((len(rows), len(cols)))
        memo: dict[int, np.ndarray] = {}
        for a, i in enumerate(rows):
            if i not in memo:
                acc = np.full(d.n, np.inf)
                acc[i] = 0.0
                for j in np.argsort(self.length[i], kind="stable"):
                    p = int(self.pred[i, j])
                    if p >= 0:
                        acc[j] = acc[p] + value[p, int(j)]
                memo[i] = acc
            out[a] = memo[i][cols]
        return out


def elements(d: RoutingData) -> list[list[Element]]:
    """The required elements, each a list of alternatives (an edge's two directions)."""
    ends = {d.source, d.target}
    out: list[list[Element]] = [[Element(u, v), Element(v, u)] for u, v in d.reference_edges]
    out += [[Element(v, v, area=v)] for v, _ in d.areas if v not in ends]
    return out


def trip_values(
    scenario: Scenario, d: RoutingData, sp: ShortestPaths, objective: Objective
) -> dict[Element, float] | None:
    """Per element, the cheapest round trip s → entry, the element, exit → t of any agent:
    Problem 1 in seconds (an area's airborne loiter included), Problem 2 in cost over
    cost-shortest paths. None under Problem 2 when some arc costs less than zero."""
    s, t = d.source, d.target
    if objective == "cost" and any(c < 0 for c in d.cost.values()):
        return None
    out: dict[Element, float] = {}
    alts = [e for group in elements(d) for e in group] + ([Element(s, s)] if s != t else [])
    for k, agent in enumerate(scenario.agents):
        if objective == "time":
            reach = sp.length / agent.speed
        else:
            reach = ShortestPaths.weighted(d, {a: d.cost[a[0], a[1], k] for a in d.arcs}).length
        for e in alts:
            if e.area is not None:
                own = d.airborne_loiter.get(e.area, 0.0) if objective == "time" else 0.0
            elif e.entry == e.exit:
                own = 0.0
            else:
                table = d.time if objective == "time" else d.cost
                own = table.get((e.entry, e.exit, k), math.inf)
            value = float(reach[s, e.entry] + own + reach[e.exit, t])
            out[e] = min(out.get(e, math.inf), value)
    return out


def farthest_element_bound(
    scenario: Scenario, d: RoutingData, sp: ShortestPaths, objective: Objective
) -> float | None:
    """A lower bound on the min–max objective of every plan over the model's arcs, whatever
    its visits and multiplicities (so not only the MILP's plans): each required element — a
    reference edge, an area of interest — is reached from the source and left for the target
    by some agent, so w ≥ max over the elements of the cheapest round trip through it
    (:func:`trip_values`; an edge's cheaper direction), and w ≥ the s → t trip when s ≠ t,
    since every agent flies it. Problem 2 has no such bound when an arc costs less than zero
    (a walk can then gain by shuttling on it): None."""
    trips = trip_values(scenario, d, sp, objective)
    if trips is None:
        return None
    best = 0.0
    for group in elements(d):
        best = max(best, min(trips[e] for e in group))
    if d.source != d.target:
        best = max(best, trips[Element(d.source, d.source)])
    if not math.isfinite(best):
        return None  # an element out of reach: the model decides (infeasible)
    # less the shortest paths' rounding (each arc weighs 1e-12 more than it is)
    return best - 1e-9 * max(1.0, abs(best))


def route_elements(
    scenario: Scenario,
    d: RoutingData,
    sp: ShortestPaths,
    objective: Objective,
    time_limit: float | None,
    floor: float | None = None,
    stall: float = math.inf,
) -> list[list[Element]] | None:
    """Order the required elements into one sequence per agent with OR-Tools routing (the
    module's docstring gives the model); None when it finds no solution within endurance.
    Guided local search (``time_limit`` above :data:`DESCENT_S`, two agents or more) stops
    early when the largest agent's value meets ``floor`` (a lower bound: nothing better
    exists) or, given ``stall``, has not improved for that many seconds (off by default: with
    many agents the search improves in rare steps, and a stall rule ends it too soon:
    benchmarks/README.md, Exact methods at scale)."""
    rm = _RoutingModel.build(scenario, d, sp, objective)
    n_agents = len(scenario.agents)
    params, search, retry = _search_parameters(n_agents, d.complete, time_limit)
    if search:
        rm.routing.AddAtSolutionCallback(
            _StopWhenDone(rm.routing, rm.span, n_agents, floor, stall, clock.now())
        )
    solution = rm.routing.SolveWithParameters(params)
    if solution is None and retry is not None:
        # the limit covers the first solution too, which a large tour may not reach in the
        # short descent: the usual budget once more
        params.time_limit.FromMilliseconds(max(1, int(1000 * retry)))
        solution = rm.routing.SolveWithParameters(params)
    if solution is None:
        return None
    return rm.sequences(solution, n_agents)


@dataclass(frozen=True)
class _RoutingModel:
    """The routing library's model of the required elements: its index manager, the model,
    the element of each routing node (None for the source and the target) and the dimension
    whose global span is the min–max objective."""

    manager: Any
    routing: Any
    nodes: list[Element | None]
    span: Any

    @classmethod
    def build(
        cls, scenario: Scenario, d: RoutingData, sp: ShortestPaths, objective: Objective
    ) -> _RoutingModel:
        """One routing node per element (an edge's two directions in a disjunction), the
        transits of each agent, endurance as the time dimension's capacity, and the min–max
        as the span cost of the objective's dimension."""
        from ortools.constraint_solver import pywrapcp

        nodes: list[Element | None] = [None] if d.source == d.target else [None, None]
        disjunctions = []
        for group in elements(d):
            disjunctions.append(list(range(len(nodes), len(nodes) + len(group))))
            nodes.extend(group)
        n_agents = len(scenario.agents)
        if d.source == d.target:
            manager = pywrapcp.RoutingIndexManager(len(nodes), n_agents, 0)
        else:
            manager = pywrapcp.RoutingIndexManager(
                len(nodes), n_agents, [0] * n_agents, [1] * n_agents
            )
        routing = pywrapcp.RoutingModel(manager)
        time_cb, cost_cb = [], []
        for k in range(n_agents):
            t_mat, c_mat = _transits(scenario, d, sp, objective, nodes, k)
            time_cb.append(routing.RegisterTransitMatrix(t_mat.tolist()))
            cost_cb.append(routing.RegisterTransitMatrix(c_mat.tolist()))
        horizon = [
            int(min(a.endurance, 1e12) * SCALE) if math.isfinite(a.endurance) else 10**15
            for a in scenario.agents
        ]
        routing.AddDimensionWithVehicleTransitAndCapacity(time_cb, 0, horizon, True, "time")
        if objective == "cost":
            routing.AddDimensionWithVehicleTransitAndCapacity(
                cost_cb, 0, [10**15] * n_agents, True, "cost"
            )
        span = routing.GetDimensionOrDie("time" if objective == "time" else "cost")
        span.SetGlobalSpanCostCoefficient(SPAN_WEIGHT)
        for k in range(n_agents):
            routing.SetArcCostEvaluatorOfVehicle(cost_cb[k], k)
        for alternatives in disjunctions:
            routing.AddDisjunction([manager.NodeToIndex(i) for i in alternatives])
        return cls(manager, routing, nodes, span)

    def sequences(self, solution: Any, n_agents: int) -> list[list[Element]]:
        """The elements each agent serves, in order, in a routing solution."""
        out = []
        for k in range(n_agents):
            seq = []
            index = solution.Value(self.routing.NextVar(self.routing.Start(k)))
            while not self.routing.IsEnd(index):
                e = self.nodes[self.manager.IndexToNode(index)]
                assert e is not None
                seq.append(e)
                index = solution.Value(self.routing.NextVar(index))
            out.append(seq)
        return out


def _transits(
    scenario: Scenario,
    d: RoutingData,
    sp: ShortestPaths,
    objective: Objective,
    nodes: list[Element | None],
    k: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Agent k's transit matrices between routing nodes, in units of 1/:data:`SCALE`: time
    (the time-shortest path from one's exit to the other's entry, plus the first's service),
    rounded up so that a route within the horizon is within endurance in floats; and cost
    (the same path's cost plus the service's, clipped at zero), or the time again under
    ``time``."""
    entry = [d.source if e is None else e.entry for e in nodes]
    exit_ = [d.source if e is None else e.exit for e in nodes]
    if d.source != d.target:
        entry[1] = exit_[1] = d.target

    def own(e: Element | None, table: dict[tuple[int, int, int], float]) -> float:
        if e is None:
            return 0.0
        if e.area is not None:
            return d.airborne_loiter.get(e.area, 0.0) if table is d.time else 0.0
        return table[e.entry, e.exit, k]

    hop_t = sp.length[np.ix_(exit_, entry)] / scenario.agents[k].speed
    serve_t = np.array([own(e, d.time) for e in nodes])
    t_mat = np.ceil((hop_t + serve_t[:, None]) * SCALE - 1e-9).astype(np.int64)
    if objective != "cost":
        return t_mat, t_mat
    hop_c = sp.along(d, {a: d.cost[a[0], a[1], k] for a in d.arcs}, exit_, entry)
    serve_c = np.array([own(e, d.cost) for e in nodes])
    c_mat = np.rint(np.maximum(0.0, hop_c + serve_c[:, None]) * SCALE).astype(np.int64)
    return t_mat, c_mat


def _search_parameters(
    n_agents: int, complete: bool, time_limit: float | None
) -> tuple[Any, bool, float | None]:
    """The routing search's parameters: the cheapest-arc first solution, then guided local
    search for ``time_limit`` (two agents or more, ``time_limit`` above :data:`DESCENT_S`) or
    the local descent alone. Returns (parameters, whether the search runs, the descent's
    usual budget when a shorter one is tried first)."""
    from ortools.constraint_solver import pywrapcp, routing_enums_pb2

    params = pywrapcp.DefaultRoutingSearchParameters()
    params.first_solution_strategy = routing_enums_pb2.FirstSolutionStrategy.PATH_CHEAPEST_ARC
    search = time_limit is not None and n_agents > 1 and time_limit > DESCENT_S
    retry = None
    if search and time_limit is not None:
        params.local_search_metaheuristic = (
            routing_enums_pb2.LocalSearchMetaheuristic.GUIDED_LOCAL_SEARCH
        )
        params.time_limit.FromMilliseconds(max(1, int(1000 * time_limit)))
    else:
        full = DESCENT_S if time_limit is None else min(DESCENT_S, time_limit)
        budget = min(DESCENT_ONE_S, full) if n_agents == 1 and complete else full
        retry = full if budget < full else None
        params.time_limit.FromMilliseconds(max(1, int(1000 * budget)))
    return params, search, retry


class _StopWhenDone:
    """The search's at-solution callback: finish the search once the largest agent's span
    meets the floor or has stalled."""

    def __init__(
        self, routing: Any, span: Any, n_agents: int, floor: float | None, stall: float, t0: float
    ) -> None:
        self.routing, self.span, self.n = routing, span, n_agents
        self.target = None if floor is None else floor * SCALE * (1 + 1e-6) + 1
        self.stall = stall
        self.best = math.inf
        self.since = t0

    def __call__(self) -> None:
        value = max(self.span.CumulVar(self.routing.End(k)).Value() for k in range(self.n))
        now = clock.now()
        if value < self.best:
            self.best, self.since = value, now
        if (self.target is not None and value <= self.target) or now - self.since > self.stall:
            self.routing.solver().FinishCurrentSearch()


def walk_of(d: RoutingData, sp: ShortestPaths, seq: list[Element]) -> list[int]:
    """The graph walk s → each element in turn → t along shortest paths."""
    walk = [d.source]
    for e in seq:
        walk += sp.path(walk[-1], e.entry)
        if e.exit != e.entry:
            walk.append(e.exit)
    walk += sp.path(walk[-1], d.target)
    return walk


def fill_deception(
    scenario: Scenario,
    graph: EnvironmentGraph,
    d: RoutingData,
    walk: list[int],
    loiters: set[int],
    k: int,
) -> list[int]:
    """Problem 2: add out-and-back hops u → v → u over the agent's unused negative-cost arcs
    at nodes of its walk, most negative cost per second first, while its airborne time stays
    within endurance and no node is visited more than the model's ``max_visits`` times (so
    that the walk stays a MIP start). Each hop lowers the walk's cost."""
    agent = scenario.agents[k]
    arcs = set(d.arcs)
    loiter = sum(d.airborne_loiter.get(v, 0.0) for v in loiters)
    airborne = loiter + sum(d.time[a, b, k] for a, b in itertools.pairwise(walk))
    neg = sorted(
        ((d.cost[i, j, k] + d.cost[j, i, k]) / (d.time[i, j, k] + d.time[j, i, k]), i, j)
        for i, j in arcs
        if (j, i) in arcs and d.cost[i, j, k] + d.cost[j, i, k] < 0
    )
    while True:
        used = set(itertools.pairwise(walk))
        visits = Counter(walk[:-1] if d.source == d.target else walk)
        cap = d.max_visits
        for _, u, v in neg:
            extra = d.time[u, v, k] + d.time[v, u, k]
            if (u, v) in used or (v, u) in used or airborne + extra > agent.endurance:
                continue
            if u not in visits or visits[u] + 1 > cap or visits[v] + 1 > cap:
                continue
            p = walk.index(u)
            walk = [*walk[: p + 1], v, u, *walk[p + 1 :]]
            airborne += extra
            break
        else:
            return walk


def routing_start(
    scenario: Scenario,
    graph: EnvironmentGraph,
    d: RoutingData,
    objective: Objective,
    time_limit: float | None,
    floor: float | None = None,
) -> tuple[list[list[int]], list[set[int]]] | None:
    """The warm start ``routing``: walks and loiter sets from :func:`route_elements`, filled
    with deception hops under Problem 2 (:func:`fill_deception`); None without a solution."""
    sp = ShortestPaths.of(d, graph)
    needed = [e.entry for grp in elements(d) for e in grp] + [d.target]
    if not np.isfinite(sp.length[d.source, needed]).all():
        return None  # some element cannot be reached over the model's arcs
    most = SEARCH_MAX_COMPLETE_S if d.complete else SEARCH_MAX_S
    search = None if time_limit is None else min(most, SEARCH_SHARE * time_limit)
    seqs = route_elements(scenario, d, sp, objective, search, floor)
    if seqs is None:
        return None
    ends = {d.source, d.target}
    walks, loiters = [], []
    for k, seq in enumerate(seqs):
        held = {e.area for e in seq if e.area is not None}
        if k == 0:
            held |= {v for v, _ in d.areas if v in ends}
        walk = walk_of(d, sp, seq)
        if objective == "cost":
            walk = fill_deception(scenario, graph, d, walk, held, k)
        walks.append(walk)
        loiters.append(held)
    return walks, loiters
