"""The exact methods' primal side: a plan from OR-Tools' routing library, found before the
solver starts and handed to it (HiGHS's MIP start, CP-SAT's hints).

Problems 1 and 2 are posed to the routing library over the *required elements* of the mission
(thesis §2.2): every reference edge {u, v} ∈ p_r as a pair of routing nodes, one per
direction, in a disjunction that takes exactly one (fly u → v or v → u), and every area of
interest as a routing node whose service time is its loiter. A vehicle's transit between two
elements is the time-shortest path over the model's arcs from the exit of the first to the
entry of the second, at its own speed, plus the first's own service (an edge's flight time,
an area's loiter). Each vehicle starts and ends at its agent's own launch and recovery node
(a mixed fleet's sites, thesis §5.2), and an element is open only to the vehicles whose
service counts (an area requiring a sensor: those carrying it). Endurance, per vehicle, is
the time dimension's capacity; the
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
bound. An area of
interest at an agent's own launch or recovery node, whose sensor it carries, is no element: the
first such agent loiters there on the ground, outside airborne time
(:meth:`~feint.planning.exact.models.routing.RoutingData.airborne`).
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
#: A transit out of reach over the model's arcs, in units of 1/SCALE: beyond every horizon
#: (an endurance, or 10**15 without one), so that no route takes it.
UNREACHABLE = 1e16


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


def ground_loiterer(d: RoutingData, v: int) -> int | None:
    """The first agent that may loiter at area v (it carries v's sensor) and launches or
    recovers there: it loiters on the ground, outside airborne time; None when no such agent
    exists."""
    return next((k for k in d.agents if d.may_loiter(v, k) and v in (d.start(k), d.end(k))), None)


def elements(d: RoutingData) -> list[list[Element]]:
    """The required elements, each a list of alternatives (an edge's two directions); an area
    loitered on the ground (:func:`ground_loiterer`) is none."""
    out: list[list[Element]] = [[Element(u, v), Element(v, u)] for u, v in d.reference_edges]
    out += [[Element(v, v, area=v)] for v, _ in d.areas if ground_loiterer(d, v) is None]
    return out


def serving(d: RoutingData, e: Element) -> list[int]:
    """The agents whose service of element ``e`` counts: those carrying an area's sensor, or
    the reference's."""
    if e.area is not None:
        return [k for k in d.agents if d.may_loiter(e.area, k)]
    return [k for k in d.agents if d.covers(k)]


def _reach(d: RoutingData, sp: ShortestPaths, objective: Objective, speed: float, k: int) -> Any:
    """Agent k's time-shortest (``time``) or cost-shortest (``cost``) values between nodes."""
    if objective == "time":
        return sp.length / speed
    return ShortestPaths.weighted(d, {a: d.cost[a[0], a[1], k] for a in d.arcs}).length


def trip_values(
    scenario: Scenario, d: RoutingData, sp: ShortestPaths, objective: Objective
) -> tuple[dict[Element, float], float] | None:
    """Per element, the cheapest trip s_k → entry, the element, exit → t_k of an agent k
    serving it (:func:`serving`), and the largest over the agents of their own trip
    s_k → t_k: Problem 1 in seconds (an area's airborne loiter included), Problem 2 in cost
    over cost-shortest paths. None under Problem 2 when some arc costs less than zero."""
    if objective == "cost" and any(c < 0 for c in d.cost.values()):
        return None
    out: dict[Element, float] = {}
    direct = 0.0
    alts = [e for group in elements(d) for e in group]
    for k, agent in enumerate(scenario.agents):
        reach = _reach(d, sp, objective, agent.speed, k)
        s, t = d.start(k), d.end(k)
        if s != t:
            direct = max(direct, float(reach[s, t]))
        for e in alts:
            if k not in serving(d, e):
                continue
            if e.area is not None:
                own = d.airborne(k).get(e.area, 0.0) if objective == "time" else 0.0
            else:
                table = d.time if objective == "time" else d.cost
                own = table.get((e.entry, e.exit, k), math.inf)
            value = float(reach[s, e.entry] + own + reach[e.exit, t])
            out[e] = min(out.get(e, math.inf), value)
    return out, direct


def farthest_element_bound(
    scenario: Scenario, d: RoutingData, sp: ShortestPaths, objective: Objective
) -> float | None:
    """A lower bound on the min–max objective of every plan over the model's arcs, whatever
    its visits and multiplicities (so not only the MILP's plans): each required element — a
    reference edge, an area of interest — is reached from its launch node and left for its
    recovery node by some agent that serves it, so w ≥ max over the elements of the cheapest
    such trip through it (:func:`trip_values`; an edge's cheaper direction), and w ≥ every
    agent's own s_k → t_k trip, which it flies. Problem 2 has no such bound when an arc costs
    less than zero (a walk can then gain by shuttling on it): None."""
    found = trip_values(scenario, d, sp, objective)
    if found is None:
        return None
    trips, best = found
    for group in elements(d):
        best = max(best, min(trips.get(e, math.inf) for e in group))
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
    the element of each routing node (None for a depot: the first ``len(depots)`` nodes, at
    the graph nodes ``depots``, every agent's launch and recovery node once) and the dimension
    whose global span is the min–max objective."""

    manager: Any
    routing: Any
    nodes: list[Element | None]
    span: Any
    depots: list[int]

    @classmethod
    def build(
        cls, scenario: Scenario, d: RoutingData, sp: ShortestPaths, objective: Objective
    ) -> _RoutingModel:
        """One depot per launch or recovery node, each agent starting and ending at its own;
        one routing node per element (an edge's two directions in a disjunction), open only to
        the agents serving it (:func:`serving`: the domain of its vehicle variable); the transits
        of each agent at its own speed, its endurance as the time dimension's capacity, and
        the min–max as the span cost of the objective's dimension."""
        from ortools.constraint_solver import pywrapcp

        n_agents = len(scenario.agents)
        ends = [(d.start(k), d.end(k)) for k in range(n_agents)]
        depots = list(dict.fromkeys(i for pair in ends for i in pair))
        nodes: list[Element | None] = [None] * len(depots)
        disjunctions = []
        for group in elements(d):
            disjunctions.append(list(range(len(nodes), len(nodes) + len(group))))
            nodes.extend(group)
        if len(depots) == 1:
            manager = pywrapcp.RoutingIndexManager(len(nodes), n_agents, 0)
        else:
            manager = pywrapcp.RoutingIndexManager(
                len(nodes),
                n_agents,
                [depots.index(s) for s, _ in ends],
                [depots.index(t) for _, t in ends],
            )
        routing = pywrapcp.RoutingModel(manager)
        time_cb, cost_cb = [], []
        for k in range(n_agents):
            t_mat, c_mat = _transits(scenario, d, sp, objective, nodes, depots, k)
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
        for i, e in enumerate(nodes):
            allowed = [] if e is None else serving(d, e)
            if e is not None and len(allowed) < n_agents:
                # the vehicle of an element, -1 when it is not performed (an edge's unused
                # direction); SetAllowedVehiclesForIndex does the same, but its Python binding
                # takes no list in this OR-Tools
                routing.VehicleVar(manager.NodeToIndex(i)).SetValues([-1, *allowed])
        return cls(manager, routing, nodes, span, depots)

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
    depots: list[int],
    k: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Agent k's transit matrices between routing nodes (the first ``len(depots)`` at the
    graph nodes ``depots``), in units of 1/:data:`SCALE`: time (the time-shortest path from
    one's exit to the other's entry, plus the first's service), rounded up so that a route
    within the horizon is within endurance in floats; and cost (the same path's cost plus the
    service's, clipped at zero), or the time again under ``time``. A pair out of reach over
    the model's arcs (another agent's site, or an element it does not serve, in another
    component) is at :data:`UNREACHABLE`, beyond every horizon."""
    entry = [*depots, *(e.entry for e in nodes[len(depots) :] if e is not None)]
    exit_ = [*depots, *(e.exit for e in nodes[len(depots) :] if e is not None)]
    airborne = d.airborne(k)

    def own(e: Element | None, table: dict[tuple[int, int, int], float]) -> float:
        if e is None:
            return 0.0
        if e.area is not None:
            return airborne.get(e.area, 0.0) if table is d.time else 0.0
        return table[e.entry, e.exit, k]

    hop_t = sp.length[np.ix_(exit_, entry)] / scenario.agents[k].speed
    serve_t = np.array([own(e, d.time) for e in nodes])
    t_raw = np.minimum((hop_t + serve_t[:, None]) * SCALE, UNREACHABLE)
    t_mat = np.ceil(t_raw - 1e-9).astype(np.int64)
    if objective != "cost":
        return t_mat, t_mat
    hop_c = sp.along(d, {a: d.cost[a[0], a[1], k] for a in d.arcs}, exit_, entry)
    serve_c = np.array([own(e, d.cost) for e in nodes])
    c_raw = np.minimum(np.maximum(0.0, hop_c + serve_c[:, None]) * SCALE, UNREACHABLE)
    c_mat = np.rint(c_raw).astype(np.int64)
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


def walk_of(d: RoutingData, sp: ShortestPaths, seq: list[Element], k: int) -> list[int]:
    """Agent k's graph walk s_k → each element in turn → t_k along shortest paths."""
    walk = [d.start(k)]
    for e in seq:
        walk += sp.path(walk[-1], e.entry)
        if e.exit != e.entry:
            walk.append(e.exit)
    walk += sp.path(walk[-1], d.end(k))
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
    loiter = sum(d.airborne(k).get(v, 0.0) for v in loiters)
    airborne = loiter + sum(d.time[a, b, k] for a, b in itertools.pairwise(walk))
    neg = sorted(
        ((d.cost[i, j, k] + d.cost[j, i, k]) / (d.time[i, j, k] + d.time[j, i, k]), i, j)
        for i, j in arcs
        if (j, i) in arcs and d.cost[i, j, k] + d.cost[j, i, k] < 0
    )
    while True:
        used = set(itertools.pairwise(walk))
        visits = Counter(walk[:-1] if not d.path(k) else walk)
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
    with deception hops under Problem 2 (:func:`fill_deception`); an area at the launch or
    recovery node of an agent that may loiter there is loitered by it on the ground
    (:func:`ground_loiterer`). None without a solution."""
    sp = ShortestPaths.of(d, graph)
    if not _in_reach(d, sp):
        return None  # some element or site cannot be reached over the model's arcs
    most = SEARCH_MAX_COMPLETE_S if d.complete else SEARCH_MAX_S
    search = None if time_limit is None else min(most, SEARCH_SHARE * time_limit)
    seqs = route_elements(scenario, d, sp, objective, search, floor)
    if seqs is None:
        return None
    walks, loiters = [], []
    for k, seq in enumerate(seqs):
        held = {e.area for e in seq if e.area is not None}
        held |= {v for v, _ in d.areas if ground_loiterer(d, v) == k}
        walk = walk_of(d, sp, seq, k)
        if objective == "cost":
            walk = fill_deception(scenario, graph, d, walk, held, k)
        walks.append(walk)
        loiters.append(held)
    return walks, loiters


def _in_reach(d: RoutingData, sp: ShortestPaths) -> bool:
    """Whether every agent reaches its recovery node from its launch node, and every
    element's alternatives are each reached and left by an agent serving it, over the model's
    arcs."""
    length = sp.length
    if not all(np.isfinite(length[d.start(k), d.end(k)]) for k in d.agents):
        return False
    return all(
        any(
            np.isfinite(length[d.start(k), e.entry]) and np.isfinite(length[e.exit, d.end(k)])
            for k in serving(d, e)
        )
        for group in elements(d)
        for e in group
    )
