"""The exact methods and the pipeline of thesis Fig 2-18: solve Model 2.2 (Pyomo + HiGHS) or its
CP-SAT counterpart, rebuild each agent's walk, space the walks (Model 2.3), check and score.

Subtour elimination for the MILP (``subtours``):

* ``cuts`` (default) — cutset inequalities added lazily (:func:`add_connectivity_cut`). First a
  root loop on the LP relaxation separates fractional cuts (for every agent and node, a
  max-flow from the source; a flow below y_ik or below an arc's x_ak at the node gives the
  violated set), for a stronger bound; :func:`seed_component_cuts` then adds the cutsets of the
  LP point's likely subtours; then a MIP loop separates integer incumbents (connected
  components not reached from the source, for every agent). highspy has no working
  lazy-constraint callback, so "lazy" is a re-solve loop on the persistent Pyomo/HiGHS model.
* ``flow`` — the compact single-commodity flow of :mod:`feint.models.routing`.
* ``none`` — the thesis's Model 2.2 as it was: solutions may hold cycles detached from the
  route (Fig 2-19). Such a solution cannot be flown: it is reported ``not_found`` (no plan is
  presented), with the cycles in ``solver["subtours_found"]`` and the plan of the routes alone
  kept in the :class:`ExactResult` for inspection.

When a time limit stops the cut loop with subtours left, they are spliced into the agent's
route at the cheapest place that keeps every reference hop, and the plan is kept if the checker
accepts it.
"""

from __future__ import annotations

import itertools
import logging
import math
import time
from collections.abc import Iterable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Literal

import networkx as nx
import numpy as np
import pyomo.environ as pyo
from ortools.sat.python import cp_model
from pyomo.contrib.solver.common.results import SolutionStatus, TerminationCondition
from pyomo.contrib.solver.solvers.highs import Highs
from scipy.sparse import csr_array
from scipy.sparse.csgraph import breadth_first_order, maximum_flow

from feint._io import write_atomic
from feint.check import finalize_plan
from feint.errors import FeintError
from feint.graph import EnvironmentGraph, build_graph
from feint.methods import (
    Method,
    PlanOptions,
    PlanOutcome,
    Status,
    check_model_file,
    register,
)
from feint.metrics import route_costs
from feint.models.cpsat import SCALE, build_cpsat_model
from feint.models.routing import (
    Objective,
    RoutingData,
    Subtours,
    add_connectivity_cut,
    add_sum_bound,
    build_routing_model,
    build_shortest_path_model,
    define_sum_objective,
    routing_data,
)
from feint.plan import Plan, schedule_walk
from feint.scenario import Agent, Scenario
from feint.solvers.spacing import space_plan

log = logging.getLogger(__name__)
Cut = tuple[int, frozenset[int], int | tuple[int, int]]  # (agent, S, node or arc): a cutset
_EPS = 1e-6


@dataclass(frozen=True)
class Routes:
    """A solution of a routing model: per agent the walk from the source and detached cycles,
    and the areas of interest it loiters at."""

    walks: tuple[tuple[int, ...], ...]
    cycles: tuple[tuple[tuple[int, ...], ...], ...]
    loiters: tuple[frozenset[int], ...]

    @classmethod
    def connected(cls, walks: Iterable[Iterable[int]], loiters: Iterable[Iterable[int]]) -> Routes:
        """Walks with no detached cycle (CP-SAT's circuits, a warm start, the staged methods)."""
        ws = tuple(tuple(w) for w in walks)
        return cls(ws, tuple(() for _ in ws), tuple(frozenset(x) for x in loiters))


def _walks_from_arcs(
    d: RoutingData, chosen: list[list[tuple[int, int]]], loiters: list[set[int]]
) -> Routes:
    """Per agent, an Euler trail source → target through the arcs connected to the source, and
    an Euler circuit of every other component (a subtour)."""
    walks, cycles = [], []
    for arcs in chosen:
        g = nx.DiGraph(arcs)
        g.add_node(d.source)
        main = nx.node_connected_component(g.to_undirected(as_view=True), d.source)
        sub = g.subgraph(main)
        if sub.number_of_edges() == 0:
            walk = [d.source]
        elif d.source == d.target:
            walk = [d.source] + [v for _, v in nx.eulerian_circuit(sub, source=d.source)]
        else:
            walk = [d.source] + [v for _, v in nx.eulerian_path(sub, source=d.source)]
        cyc = []
        rest = g.subgraph(set(g.nodes) - main)
        for comp in nx.weakly_connected_components(rest):
            c = rest.subgraph(comp)
            if c.number_of_edges():
                start = min(comp)
                cyc.append(
                    tuple([start, *[v for _, v in nx.eulerian_circuit(c, source=start)][:-1]])
                )
        walks.append(tuple(walk))
        cycles.append(tuple(cyc))
    return Routes(tuple(walks), tuple(cycles), tuple(frozenset(x) for x in loiters))


def _splice(
    walk: list[int],
    cycle: tuple[int, ...],
    dist: Any,
    keep: frozenset[frozenset[int]] = frozenset(),
) -> list[int]:
    """Insert a closed cycle into a walk where the detour is cheapest (patching a subtour):
    in place of a hop u → w (u → cycle → w), or as an out-and-back from u (u → cycle → u → w).
    A hop whose edge {u, w} is in ``keep`` (a reference edge: it must stay flown) is never
    replaced; replacing one dropped the edge from the plan, which the checker then refused."""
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


def _patch_walk(
    walk: list[int],
    cycles: tuple[tuple[int, ...], ...],
    loiters: frozenset[int],
    g: EnvironmentGraph,
    agent: Agent,
    reference: frozenset[frozenset[int]],
    objective: Objective,
) -> list[int]:
    """Patch an agent's detached cycles into its walk (a time-limited incumbent with
    subtours). A cycle that flies a reference edge or holds an area the agent loiters at, and
    is not on the walk, is required: it is spliced (:func:`_splice`). The others are optional:
    under ``time`` they are dropped (they only add airborne time); under ``cost`` one is spliced
    when that lowers the walk's cost (a deception loop whose negative cost outweighs the
    detour) and keeps its airborne time within the endurance, and is dropped otherwise.
    Splicing every cycle, as before, could break the endurance: the checker then refused the
    plan (urban-sample, N = 3, 60 s: uav1 5,226 s > 4,800 s)."""
    cost = g.cost_matrix(agent)
    loiter = g.airborne_loiter

    def edges(seq: tuple[int, ...] | list[int], closed: bool) -> set[frozenset[int]]:
        hops = list(itertools.pairwise(seq)) + ([(seq[-1], seq[0])] if closed else [])
        return {frozenset(h) for h in hops if h[0] != h[1]}

    def value(w: list[int], of: Any) -> float:
        return float(sum(of[a, b] for a, b in itertools.pairwise(w) if a != b))

    def airborne(w: list[int]) -> float:
        extra = sum(loiter[v] for v in loiters if v in w)
        return value(w, g.distance) / agent.speed + extra

    required: list[tuple[int, ...]] = []
    optional: list[tuple[int, ...]] = []
    for cyc in cycles:
        missing = (edges(cyc, True) & reference) - edges(walk, False)
        held = any(v in loiters and v not in walk for v in cyc)
        (required if missing or held else optional).append(cyc)
    for cyc in required:
        walk = _splice(walk, cyc, g.distance, reference)
    if objective == "cost":
        for cyc in optional:
            trial = _splice(walk, cyc, g.distance, reference)
            if value(trial, cost) < value(walk, cost) and airborne(trial) <= agent.endurance:
                walk = trial
    return walk


def routes_to_plan(
    scenario: Scenario,
    g: EnvironmentGraph,
    routes: Routes,
    method: str,
    patch: bool = False,
    objective: Objective = "cost",
) -> Plan:
    """Timed plan of a routing solution at full speed, launch 0, loiter at the assigned areas
    (first visit; an area at the target on the last waypoint, where, like one at the source
    on the first, its loiter is outside airborne time); with ``patch`` the detached cycles
    are patched into the walks for ``objective`` (:func:`_patch_walk`)."""
    loiter = dict(g.areas)
    reference = frozenset(frozenset((g.index[u], g.index[v])) for u, v in scenario.reference_edges)
    agents = []
    for k, ag in enumerate(scenario.agents):
        walk = list(routes.walks[k])
        if patch:
            walk = _patch_walk(
                walk, routes.cycles[k], routes.loiters[k], g, ag, reference, objective
            )
        waits = [0.0] * len(walk)
        for v in routes.loiters[k]:
            at = [p for p, node in enumerate(walk) if node == v]
            if at:
                waits[at[-1] if v == g.target else at[0]] = loiter[v]
        agents.append(schedule_walk(g, ag, ag.name, walk, waits))
    return Plan(scenario.name, method, tuple(agents))


# ---------------------------------------------------------------------------------------------
# MILP (Pyomo + HiGHS)


def _selected(
    m: pyo.ConcreteModel, d: RoutingData
) -> tuple[list[list[tuple[int, int]]], list[set[int]]]:
    chosen = [[(i, j) for i, j in d.arcs if (m.x[i, j, k].value or 0) > 0.5] for k in d.agents]
    loiters = [{v for v, _ in d.areas if (m.z[v, k].value or 0) > 0.5} for k in d.agents]
    return chosen, loiters


def _cut_every_agent(m: pyo.ConcreteModel, d: RoutingData, sets: Iterable[frozenset[int]]) -> int:
    """For each set C ∌ s, x_k(δ⁻(C)) ≥ y_ik for every node i of C and every agent k (valid
    whatever the agent: every route is connected to the source); returns how many."""
    added = 0
    for inside in sorted(sets, key=sorted):
        for k in d.agents:
            for node in sorted(inside):
                add_connectivity_cut(m, d, k, inside, node)
                added += 1
    return added


def separate_integer(m: pyo.ConcreteModel, d: RoutingData, routes: Routes) -> int:
    """Cutset inequalities for the components of an integer solution's routes not reached
    from the source (``routes``, rebuilt from the loaded solution); returns how many were
    added.

    A component C found for one agent is cut for every agent and every node of C
    (:func:`_cut_every_agent`): a component one agent flies detached is one the others may
    fly next round (on charles-river's aggregate problem the union of two deception routes
    came back for the other agent), and one row per node also rules out a later subtour on
    part of C."""
    return _cut_every_agent(m, d, {frozenset(cyc) for cs in routes.cycles for cyc in cs})


#: Capacities of the separation's max-flow problems are x_ijk in units of 1/FLOW_SCALE.
FLOW_SCALE = 1_000_000


class _MinCuts:
    """Minimum s → i cuts in one agent's LP support graph (capacities x_ijk), by SciPy's
    Dinic max flow (``scipy.sparse.csgraph.maximum_flow``, integer capacities in units of
    1/:data:`FLOW_SCALE`). The sink side returned is the set of nodes that reach i in the
    residual graph: the smallest sink side of a minimum cut, the same whichever maximum flow
    is found, and the one ``networkx.minimum_cut`` returns, which this replaces (on
    urban-sample, N = 3, its min cuts took ~1 s of each ~1.3-s round of the LP loop). The
    largest sink side (the complement of what s reaches) made weaker cuts: 199 rounds to a
    bound of 183.6 there, against 85 rounds to 198.0."""

    def __init__(self, n: int, x: dict[tuple[int, int], float]) -> None:
        arcs = [(a, round(v * FLOW_SCALE)) for a, v in x.items() if v > _EPS]
        arcs = [(a, c) for a, c in arcs if c > 0]
        rows = np.array([a[0] for a, _ in arcs], dtype=np.int32)
        cols = np.array([a[1] for a, _ in arcs], dtype=np.int32)
        caps = np.array([c for _, c in arcs], dtype=np.int32)
        self.n = n
        self.cap = csr_array((caps, (rows, cols)), shape=(n, n))

    def cut(self, s: int, i: int) -> tuple[float, frozenset[int]]:
        """(value of a minimum s → i cut, its sink side)."""
        res = maximum_flow(self.cap, s, i)
        residual = (self.cap - res.flow).tocsr()
        residual.data[residual.data < 0] = 0
        residual.eliminate_zeros()
        reach_i = breadth_first_order(
            residual.T.tocsr(), i, directed=True, return_predecessors=False
        )
        return res.flow_value / FLOW_SCALE, frozenset(int(v) for v in reach_i)


def separate_fractional(m: pyo.ConcreteModel, d: RoutingData, tol: float = 1e-4) -> int:
    """Cutset inequalities violated by an LP solution: for every agent k and node i ≠ s, the
    max flow from the source to i in the graph with capacities x_ijk; when it is below
    r_i = max(y_ik, x_ak over the arcs a at i), the sink side S of the min cut is violated.
    Of the cut's valid right-hand sides (y_jk for j ∈ S, x_ak for an arc a touching S:
    :func:`add_connectivity_cut`) the largest in the LP point is taken. With y_ik alone the
    LP kept y_ik at half the flow through i; on charles-river's Problem 2 the arc form lifts
    the min–max root bound from 304.2 to 336.9."""
    touching: dict[int, list[tuple[int, int]]] = {i: [] for i in range(d.n)}
    for a in d.arcs:
        touching[a[0]].append(a)
        touching[a[1]].append(a)
    added = 0
    for k in d.agents:
        x = {a: m.x[a[0], a[1], k].value or 0.0 for a in d.arcs}
        y = [m.y[i, k].value or 0.0 for i in range(d.n)]
        cuts = _MinCuts(d.n, x)
        seen: set[frozenset[int]] = set()
        for i in range(d.n):
            if i == d.source:
                continue
            need = max([y[i]] + [x[a] for a in touching[i]])
            if need <= tol:
                continue
            value, key = cuts.cut(d.source, i)
            if value >= need - tol:
                continue
            if key in seen:
                continue
            seen.add(key)
            best_node = max(key, key=lambda j: y[j])
            arcs = {a for j in key for a in touching[j]}
            best_arc = max(arcs, key=lambda a: x[a], default=None)
            if best_arc is not None and x[best_arc] > y[best_node]:
                add_connectivity_cut(m, d, k, key, best_arc)
            else:
                add_connectivity_cut(m, d, k, key, best_node)
            added += 1
    return added


#: How many neighbouring full components :func:`seed_component_cuts` unites at most.
SEED_DEPTH = 3
#: Share of the routing time left after the set-up that the root cut loop may take.
LP_SHARE = 0.5


def _connected_unions(
    comps: list[frozenset[int]], joined: set[tuple[int, int]], depth: int
) -> list[frozenset[int]]:
    """Unions of up to ``depth`` components that are connected through ``joined`` (pairs of
    component indices a < b joined by an arc)."""
    nbrs: dict[int, set[int]] = {q: set() for q in range(len(comps))}
    for a, b in joined:
        nbrs[a].add(b)
        nbrs[b].add(a)
    found: set[frozenset[int]] = {frozenset([q]) for q in nbrs}
    frontier = set(found)
    for _ in range(depth - 1):
        frontier = {grp | {r} for grp in frontier for q in grp for r in nbrs[q] if r not in grp}
        found |= frontier
    return [frozenset().union(*(comps[q] for q in grp)) for grp in found]


def seed_component_cuts(m: pyo.ConcreteModel, d: RoutingData) -> int:
    """Cutsets on likely subtours, added once after the LP loop, before the first MIP solve.

    For every agent, the arcs the LP point flies in full (x_ijk = 1) form components; those
    without the source and the target, and the unions of up to :data:`SEED_DEPTH` of them
    connected by arcs, are the detached cycles the first MIP round would otherwise find (on
    charles-river: single deception routes out and back, and chains of neighbouring ones).
    Each set S gets x_k(δ⁻(S)) ≥ y_ik for every node i ∈ S and every agent
    (:func:`_cut_every_agent`; S ∌ s). Returns how many were added. Charles-river's Problem 2
    (N = 2), with the networkx separation of before: unions of two saved the first of two
    lazy rounds (50.8 s to the proof, against 92.5 s with single components; unions of three
    61.9 s). With the SciPy separation (same bound, other cuts at ties) the first incumbent
    held unions of three deception routes: depth 2 took three rounds (85.7–102.5 s), depth 3
    two rounds (82.2 s)."""
    arcs = set(d.arcs)
    sets: set[frozenset[int]] = set()
    for k in d.agents:
        full = nx.Graph()
        full.add_edges_from(a for a in d.arcs if (m.x[a[0], a[1], k].value or 0.0) > 1 - _EPS)
        comps = [
            frozenset(c)
            for c in nx.connected_components(full)
            if d.source not in c and d.target not in c and len(c) > 1
        ]
        joined = {
            (p, q)
            for (p, a), (q, b) in itertools.combinations(enumerate(comps), 2)
            if any((i, j) in arcs for i in a for j in b)
        }
        sets.update(_connected_unions(comps, joined, SEED_DEPTH))
    return _cut_every_agent(m, d, sets)


def _relax(m: pyo.ConcreteModel, relaxed: bool) -> None:
    for var in (m.x, m.y, m.z):
        for v in var.values():
            v.domain = pyo.UnitInterval if relaxed else pyo.Binary


@dataclass(frozen=True)
class ExactResult:
    status: Status
    plan: Plan | None
    solver: dict[str, Any]


def _mip_start(solver: Highs, values: list[tuple[Any, float]]) -> bool:
    """Hand a start solution to HiGHS (setSolution on the persistent highspy model)."""
    try:
        import highspy

        h = solver._solver_model
        var_map = solver._pyomo_var_to_solver_var_map
        sol = highspy.HighsSolution()
        col = [0.0] * h.getNumCol()
        for var, val in values:
            col[var_map[id(var)]] = val
        sol.col_value = col
        sol.value_valid = True
        return bool(h.setSolution(sol) == highspy.HighsStatus.kOk)
    except Exception as exc:  # internals of the persistent interface may move
        log.warning("MIP start not passed: %s", exc)
        return False


def _start_values(
    m: pyo.ConcreteModel, d: RoutingData, walks: list[list[int]], loiters: list[set[int]]
) -> list[tuple[Any, float]] | None:
    """Variable values of a warm-start route set, or None when the model cannot hold it (an
    arc flown twice in one direction, or a node visited more than ``max_visits`` times)."""
    from collections import Counter

    arcs = set(d.arcs)
    values: list[tuple[Any, float]] = []
    for k in d.agents:
        walk = walks[k]
        steps = list(itertools.pairwise(walk))
        used = set(steps)
        visits = Counter(walk[:-1] if d.source == d.target else walk)
        if (
            len(used) != len(steps)
            or not used <= arcs
            or max(visits.values(), default=0) > d.max_visits
        ):
            return None
        values += [(m.x[i, j, k], float((i, j) in used)) for i, j in d.arcs]
        values += [(m.y[i, k], float(i in walk)) for i in range(d.n)]
        values += [(m.z[v, k], float(v in loiters[k])) for v, _ in d.areas]
    return values


def _warm_start(
    scenario: Scenario, opts: PlanOptions, g: EnvironmentGraph
) -> tuple[list[list[int]], list[set[int]]] | None:
    from feint.solvers.randomized import solve_randomized

    res = solve_randomized(
        scenario,
        seed=opts.seed,
        time_limit=min(2.0, (opts.time_limit or 10.0) / 5),
        workers=opts.workers,
        graph=g,
    )
    if res.plan is None:
        return None
    walks, loiters = [], []
    areas = {a.node: a.loiter for a in scenario.areas_of_interest}
    for ap in res.plan.agents:
        walks.append([g.index[w.node] for w in ap.waypoints])
        loiters.append(
            {
                g.index[w.node]
                for w in ap.waypoints
                if w.node in areas and w.wait >= areas[w.node] - 1e-9
            }
        )
    return walks, loiters


def _start_arcs(
    start: tuple[list[list[int]], list[set[int]]] | None,
) -> list[tuple[int, int]]:
    """The arcs a warm start flies: added to the model's arc set so that it can hold them."""
    return [a for w in (start[0] if start else []) for a in itertools.pairwise(w)]


def plan_value(scenario: Scenario, g: EnvironmentGraph, plan: Plan, objective: Objective) -> float:
    """The objective of a plan, recomputed in floats: the max over the agents of the airborne
    time (``time``) or the route cost (``cost``); spacing changes neither."""
    per_agent = (
        [ap.airborne for ap in plan.agents]
        if objective == "time"
        else route_costs(scenario, plan, g)
    )
    return max(per_agent) if per_agent else 0.0


def _prefer_warm_start(
    scenario: Scenario,
    g: EnvironmentGraph,
    objective: Objective,
    plan: Plan | None,
    start: tuple[list[list[int]], list[set[int]]] | None,
    method: str,
    info: dict[str, Any],
) -> tuple[Plan | None, bool]:
    """With ``--warm-start``, the randomized planner's plan replaces the solver's when the
    solver has none (stopped before its first incumbent, or the start did not fit the model:
    ``warm_start`` ``incompatible``) or when it is worth less: a run with a warm start never
    returns less than the randomized planner found. Returns the plan and whether it is the
    start's (then it is not proven optimal); ``info["incumbent"]`` says which."""
    if start is None:
        return plan, False
    start_plan = routes_to_plan(scenario, g, Routes.connected(*start), method)
    take = plan is None or plan_value(scenario, g, start_plan, objective) < plan_value(
        scenario, g, plan, objective
    )
    info["incumbent"] = "warm_start" if take else "solver"
    return (start_plan, True) if take else (plan, False)


def _highs_threads(workers: int | None) -> int | None:
    """The ``threads`` option for every HiGHS solve of one run. HiGHS keeps one thread
    scheduler per process, sized by the first solve; a later solve asking for another size
    fails ("the scheduler has already been initialized"), so an explicit thread count resets
    it first (no other solve runs in this process meanwhile: the sweep uses processes)."""
    if workers is None:
        return None
    import highspy

    highspy.Highs.resetThreadScheduler(False)
    return workers


def _termination(tc: TerminationCondition) -> str:
    names: dict[TerminationCondition, str] = {
        TerminationCondition.convergenceCriteriaSatisfied: "optimal",
        TerminationCondition.maxTimeLimit: "time_limit",
        TerminationCondition.provenInfeasible: "infeasible",
        TerminationCondition.infeasibleOrUnbounded: "infeasible",
    }
    return names.get(tc, str(tc.name))


#: Share of a method's ``time_limit`` kept for the spacing step (Model 2.3) after the routing:
#: the whole run, routing and spacing, ends within the limit.
SPACING_SHARE = 0.1


def _deadlines(t0: float, time_limit: float | None) -> tuple[float, float]:
    """(routing deadline, end of the run) of a run started at ``t0``; ``inf`` without limit."""
    if time_limit is None:
        return math.inf, math.inf
    return t0 + (1.0 - SPACING_SHARE) * time_limit, t0 + time_limit


def _remaining(deadline: float) -> float | None:
    return None if math.isinf(deadline) else max(0.05, deadline - time.perf_counter())


def _lp_cut_rounds(
    m: pyo.ConcreteModel,
    d: RoutingData,
    solver: Highs,
    threads: int | None,
    deadline: float,
    info: dict[str, Any],
) -> None:
    """The root loop of ``cuts``: solve the LP relaxation, add the violated fractional cutset
    inequalities, repeat until none is violated (or 100 rounds, or the deadline)."""
    _relax(m, True)
    for _ in range(100):
        if time.perf_counter() > deadline:
            break
        res = solver.solve(
            m,
            time_limit=_remaining(deadline),
            load_solutions=False,
            raise_exception_on_nonoptimal_result=False,
            threads=threads,
        )
        if res.termination_condition != TerminationCondition.convergenceCriteriaSatisfied:
            break
        res.solution_loader.load_vars()
        info["lp_rounds"] += 1
        info["lp_bound"] = float(res.incumbent_objective)
        n_cuts = separate_fractional(m, d)
        info["cuts_added"] += n_cuts
        if not n_cuts:
            break
    _relax(m, False)


def _mip_cut_rounds(
    m: pyo.ConcreteModel,
    d: RoutingData,
    solver: Highs,
    threads: int | None,
    deadline: float,
    gap: float,
    subtours: Subtours,
    info: dict[str, Any],
    start: list[tuple[Any, float]] | None = None,
) -> tuple[str, float | None, float | None, Routes | None]:
    """Solve the MIP; with ``cuts``, add the cutsets of the incumbent's detached components
    and solve again until it has none (or the deadline). ``start`` is a MIP start for the
    first solve.

    Returns (termination, objective, bound, routes), routes None when proved ``infeasible``
    or when no round found a solution; the bound is the best over the rounds, each round's
    model being a relaxation of the full one."""
    termination = "unknown"
    objective_value = bound = None
    routes: Routes | None = None
    while True:
        if start is not None and info["cut_rounds"] == 0:
            solver.set_instance(m)
            info["warm_start"] = "accepted" if _mip_start(solver, start) else "rejected"
        res = solver.solve(
            m,
            time_limit=_remaining(deadline),
            rel_gap=gap,
            load_solutions=False,
            raise_exception_on_nonoptimal_result=False,
            threads=threads,
        )
        info["cut_rounds"] += 1
        termination = _termination(res.termination_condition)
        if termination == "infeasible":
            return termination, None, None, None
        if res.objective_bound is not None and math.isfinite(res.objective_bound):
            bound = max(float(res.objective_bound), -math.inf if bound is None else bound)
        if res.solution_status not in (SolutionStatus.feasible, SolutionStatus.optimal):
            break
        res.solution_loader.load_vars()
        objective_value = float(res.incumbent_objective)
        chosen, loiters = _selected(m, d)
        routes = _walks_from_arcs(d, chosen, loiters)
        if subtours != "cuts" or time.perf_counter() >= deadline:
            break
        n_cuts = separate_integer(m, d, routes)
        info["cuts_added"] += n_cuts
        if not n_cuts:
            break
    return termination, objective_value, bound, routes


def _aggregate_bound(
    d: RoutingData,
    objective: Objective,
    subtours: Subtours,
    gap: float,
    threads: int | None,
    deadline: float,
    info: dict[str, Any],
) -> tuple[float, list[Cut]] | Literal["infeasible"] | None:
    """``--sum-bound``: solve the aggregate problem min Σ_k v_k (:func:`define_sum_objective`)
    with the same subtour handling (lazy cuts without the seeding of
    :func:`seed_component_cuts`, which was measured on the min–max model only) until
    ``deadline``; its best proven bound S gives the min–max model Σ_k v_k ≥ S and
    w ≥ S / N (:func:`add_sum_bound`).

    Returns (S, cuts) — S less a relative 1e-6 for the solver's tolerances, and the cutsets
    found, each valid for every agent — or ``"infeasible"`` (the constraints are the min–max
    model's, so it is infeasible too), or None when no bound above -inf was proved."""
    t0 = time.perf_counter()
    ms = build_routing_model(d, objective, subtours)
    define_sum_objective(ms, d, objective)
    solver = Highs()
    sub: dict[str, Any] = {"cut_rounds": 0, "cuts_added": 0, "lp_rounds": 0}
    if subtours == "cuts":
        _lp_cut_rounds(ms, d, solver, threads, deadline, sub)
    termination, value, bound, _ = _mip_cut_rounds(
        ms, d, solver, threads, deadline, gap, subtours, sub
    )
    info["sum_phase"] = {
        "termination": termination,
        "objective": value,
        "bound": bound,
        "lp_bound": sub.get("lp_bound"),
        "cut_rounds": sub["cut_rounds"],
        "cuts_added": sub["cuts_added"],
        "wall_s": time.perf_counter() - t0,
    }
    if termination == "infeasible":
        return "infeasible"
    if bound is None:
        return None
    lb = bound - 1e-6 * max(1.0, abs(bound))
    info["sum_bound"] = lb
    found = {(inside, rhs) for _, inside, rhs in ms.cut_log}
    cuts = [(k, inside, rhs) for inside, rhs in found for k in d.agents]
    return lb, cuts


def solve_milp(
    scenario: Scenario,
    *,
    objective: Objective = "cost",
    subtours: Subtours = "cuts",
    time_limit: float | None = None,
    gap: float = 1e-4,
    warm_start: bool = False,
    seed: int = 0,
    workers: int | None = None,
    graph: EnvironmentGraph | None = None,
    sum_bound: bool = False,
    write_model: str | Path | None = None,
) -> ExactResult:
    """Problems 1/2 by Model 2.2 with Pyomo + HiGHS, then the spacing step (Fig 2-18).

    ``write_model`` (``--write-model``, ``.mps`` or ``.lp``, checked before solving) writes
    the routing model as HiGHS solved it last, every cutset found included
    (:func:`write_routing_model`), once the routing has stopped, whatever it found.

    ``sum_bound`` first solves the aggregate problem min Σ_k v_k (at most half of
    ``time_limit``) and adds its bound S as Σ_k v_k ≥ S and w ≥ S / N, with its cutsets
    (:func:`_aggregate_bound`): on Problem 2 the min–max LP bound averages two identical
    agents' routes, while the aggregate problem's integer optimum is close to the min–max one.

    Returns
    -------
    ExactResult
        ``status`` ``optimal`` (proved within ``gap``), ``feasible`` (time limit, with a plan),
        ``not_found`` or ``infeasible`` (proved), and the finalized plan.
    """
    t0 = time.perf_counter()
    if write_model is not None:
        check_model_file(write_model, MILP_FORMATS, "milp")
    deadline, end = _deadlines(t0, time_limit)
    g = graph if graph is not None else build_graph(scenario)
    opts = PlanOptions(seed=seed, time_limit=time_limit, workers=workers)
    start = _warm_start(scenario, opts, g) if warm_start else None
    d = routing_data(scenario, g, _start_arcs(start))
    m = build_routing_model(d, objective, subtours)
    solver = Highs()
    threads = _highs_threads(workers)
    info: dict[str, Any] = {
        "objective_kind": objective,
        "subtours": subtours,
        "cut_rounds": 0,
        "cuts_added": 0,
        "lp_rounds": 0,
        "arcs": len(d.arcs),
    }

    if sum_bound and len(d.agents) > 1:
        sum_deadline = deadline if time_limit is None else t0 + 0.5 * time_limit
        found = _aggregate_bound(d, objective, subtours, gap, threads, sum_deadline, info)
        if found == "infeasible":
            info.update(termination="infeasible", status="infeasible")
            info["wall_s"] = time.perf_counter() - t0
            if write_model is not None:
                write_routing_model(m, write_model)  # its constraints are the aggregate's
            return ExactResult("infeasible", None, info)
        if found is not None:
            lb, cuts = found
            for k, inside, rhs in cuts:
                add_connectivity_cut(m, d, k, inside, rhs)
            add_sum_bound(m, d, objective, lb)

    if subtours == "cuts":
        # the root cut loop may take at most half of what is left for the routing, so that
        # the MIP has time to find a plan (urban-sample, N = 3, 60 s: the loop took 52.5 s)
        lp_deadline = time.perf_counter() + LP_SHARE * (deadline - time.perf_counter())
        _lp_cut_rounds(m, d, solver, threads, lp_deadline, info)
        info["seed_cuts"] = seed_component_cuts(m, d)
        info["cuts_added"] += info["seed_cuts"]

    values = None
    if start is not None:
        values = _start_values(m, d, *start)
        info["warm_start"] = "incompatible" if values is None else "given"
    termination, objective_value, bound, routes = _mip_cut_rounds(
        m, d, solver, threads, deadline, gap, subtours, info, values
    )
    if write_model is not None:
        write_routing_model(m, write_model)

    lp_bound = info.get("lp_bound")
    if lp_bound is not None and (bound is None or bound < lp_bound):
        bound = lp_bound  # the cut loop's LP relaxation, when the MIP stopped without a bound
    info.update(termination=termination, wall_s=time.perf_counter() - t0)
    plan, has_cycles = None, False
    if routes is not None:
        has_cycles = any(routes.cycles)
        info["subtours_found"] = [[[d.ids[i] for i in c] for c in cs] for cs in routes.cycles]
        patch = has_cycles and subtours != "none"
        plan = routes_to_plan(scenario, g, routes, "milp", patch=patch, objective=objective)
    from_start = False
    if subtours != "none":  # `none` shows the model's own solution, cycles and all (Fig 2-19)
        plan, from_start = _prefer_warm_start(scenario, g, objective, plan, start, "milp", info)
    if plan is None:
        status: Status = "infeasible" if termination == "infeasible" else "not_found"
        info.update(status=status)
        return ExactResult(status, None, info)
    res = _finish(
        scenario,
        g,
        plan,
        info,
        objective,
        objective_value,
        bound,
        gap,
        proven=(termination == "optimal" and not has_cycles and not from_start),
        time_limit=_remaining(end),
    )
    if subtours == "none" and has_cycles:
        # the model's solution is the route plus detached cycles: it cannot be flown. The plan
        # of the routes alone stays in the result for inspection (Fig 2-19), not as the answer.
        solver = res.solver | {"status": "not_found"}
        assert res.plan is not None
        return ExactResult("not_found", replace(res.plan, solver=solver), solver)
    return res


#: the model files ``--write-model`` writes: MPS or CPLEX LP for the MILP, CP-SAT's protocol
#: buffer (binary, or text for ``.pbtxt``)
MILP_FORMATS = (".mps", ".lp")
CPSAT_FORMATS = (".pb", ".pbtxt")


def write_routing_model(m: pyo.ConcreteModel, path: str | Path) -> None:
    """Write a routing model (Model 2.2 with its cutsets) as MPS (``.mps``) or CPLEX LP
    (``.lp``), with the model's names (``x(i_j_k)`` for x_ijk, node indices in
    ``EnvironmentGraph.ids`` order), atomically. The file is the MILP HiGHS solved last, for
    another solver or a re-solve: a cut found on the last incumbent after the deadline is not
    in it, and ``--sum-bound``'s aggregate model is not written (its bound rows are)."""
    check_model_file(path, MILP_FORMATS, "milp")
    fmt = Path(path).suffix.lower()[1:]  # Pyomo's writer names: mps, lp
    write_atomic(
        path,
        lambda tmp: m.write(str(tmp), format=fmt, io_options={"symbolic_solver_labels": True}),
    )


def _finish(
    scenario: Scenario,
    g: EnvironmentGraph,
    plan: Plan,
    info: dict[str, Any],
    objective: Objective,
    objective_value: float | None,
    bound: float | None,
    gap: float,
    proven: bool,
    time_limit: float | None,
) -> ExactResult:
    spaced = space_plan(plan, g, scenario.spacing, time_limit)
    final, report = finalize_plan(scenario, spaced.plan, g)
    value = plan_value(scenario, g, final, objective)  # recomputed in floats from the plan
    if final.feasible:
        status: Status = "optimal" if proven else "feasible"
    else:
        status = "not_found"
    rel_gap = None
    if bound is not None:
        # the gap of the plan returned: a plan patched from a solution with subtours is worth
        # more than the model's objective of that solution
        ref = value if final.agents else objective_value
        if ref is not None:
            rel_gap = abs(ref - bound) / max(1e-9, abs(ref))
    solver = {
        "termination": info.get("termination"),
        "status": status,
        "objective": value,
        "model_objective": objective_value,
        "bound": bound,
        "gap": rel_gap,
        "gap_limit": gap,
        **{k: v for k, v in info.items() if k not in ("termination", "status")},
        "spacing": spaced.info,
        "launch_delays": list(spaced.delays),
    }
    if not report.rules_hold:
        solver["violations"] = [str(v) for v in report.violations[:5]]
        log.info("exact plan infeasible: %s", "; ".join(solver["violations"]))
    info_plan = replace(final, solver=solver)
    return ExactResult(status, info_plan, solver)


def solve_shortest_path_baseline(
    scenario: Scenario, graph: EnvironmentGraph | None = None
) -> ExactResult:
    """Model 2.1 (thesis §2.4), the baseline: min–max shortest paths with no coverage, so the
    plan it yields skips the costly reference edges and is infeasible for the mission."""
    g = graph if graph is not None else build_graph(scenario)
    d = routing_data(scenario, g)
    m = build_shortest_path_model(d)
    res = Highs().solve(m, load_solutions=False, raise_exception_on_nonoptimal_result=False)
    if res.solution_status not in (SolutionStatus.feasible, SolutionStatus.optimal):
        return ExactResult(
            "infeasible", None, {"termination": _termination(res.termination_condition)}
        )
    res.solution_loader.load_vars()
    chosen, loiters = _selected(m, d)
    plan = routes_to_plan(scenario, g, _walks_from_arcs(d, chosen, loiters), "model-2.1")
    final, _ = finalize_plan(scenario, plan, g)
    return ExactResult(
        "feasible" if final.feasible else "not_found",
        final,
        {"objective": float(res.incumbent_objective)},
    )


# ---------------------------------------------------------------------------------------------
# CP-SAT


def _hint(cm: Any, d: RoutingData, walks: list[list[int]], loiters: list[set[int]]) -> str:
    """Hint a warm-start route set to CP-SAT: the k-th visit of a node takes its k-th copy."""
    u = cm.copies
    hinted = 0
    for k in d.agents:
        walk = walks[k]
        seen: dict[int, int] = {}
        copies = []
        for p, node in enumerate(walk):
            last = p == len(walk) - 1 and p > 0
            if last and d.source == d.target and node == d.source:
                copies.append(cm.closing)
                continue
            copy = seen.get(node, 0)
            seen[node] = copy + 1
            copies.append(node * u + copy)
        if any(c > u for c in seen.values()):
            continue  # visits a node more often than the model allows
        steps = set(itertools.pairwise(copies))
        if d.source != d.target:
            steps.add((copies[-1], cm.closing))
        for tail, heads in cm.succ[k].items():
            for head, lit in heads:
                if tail != head and tail != cm.closing:
                    cm.model.add_hint(lit, (tail, head) in steps)
        for (v, kk), z in cm.loiter.items():
            if kk == k:
                cm.model.add_hint(z, v in loiters[k])
        hinted += 1
    return "hinted" if hinted == len(d.agents) else f"hinted {hinted} of {len(d.agents)} agents"


def _export_cpsat(model: cp_model.CpModel, path: Path) -> None:
    if not model.export_to_file(str(path)):
        raise OSError(f"CP-SAT could not write its model to {path}")


def solve_cpsat(
    scenario: Scenario,
    *,
    objective: Objective = "cost",
    time_limit: float | None = None,
    gap: float = 1e-4,
    warm_start: bool = False,
    seed: int = 0,
    workers: int | None = None,
    graph: EnvironmentGraph | None = None,
    write_model: str | Path | None = None,
) -> ExactResult:
    """Problems 1/2 with OR-Tools CP-SAT (one circuit per agent), then the spacing step.

    CP-SAT runs with one worker and ``linearization_level = 2``: with two workers its default
    portfolio has no LP-based subsolver and the routing bound stays weak. ``write_model``
    (``--write-model``, checked first) writes the CP-SAT model, hints included, as a protocol
    buffer before solving: text for ``.pbtxt``, binary for ``.pb``.
    """
    t0 = time.perf_counter()
    if write_model is not None:
        check_model_file(write_model, CPSAT_FORMATS, "cpsat")
    deadline, end = _deadlines(t0, time_limit)
    g = graph if graph is not None else build_graph(scenario)
    opts = PlanOptions(seed=seed, time_limit=time_limit, workers=workers)
    start = _warm_start(scenario, opts, g) if warm_start else None
    d = routing_data(scenario, g, _start_arcs(start))
    cm = build_cpsat_model(d, objective)
    info: dict[str, Any] = {"objective_kind": objective, "arcs": len(d.arcs)}
    if start is not None:
        info["warm_start"] = _hint(cm, d, *start)
    if write_model is not None:
        write_atomic(write_model, lambda tmp: _export_cpsat(cm.model, tmp))
    solver = cp_model.CpSolver()
    solver.parameters.num_workers = 1
    solver.parameters.linearization_level = 2
    solver.parameters.random_seed = seed
    solver.parameters.relative_gap_limit = gap
    if time_limit is not None:
        solver.parameters.max_time_in_seconds = max(0.1, deadline - time.perf_counter())
    code = solver.solve(cm.model)
    termination = {
        cp_model.OPTIMAL: "optimal",
        cp_model.FEASIBLE: "time_limit",
        cp_model.INFEASIBLE: "infeasible",
        cp_model.MODEL_INVALID: "model_invalid",
    }.get(code, "unknown")
    info.update(
        termination=termination,
        wall_s=time.perf_counter() - t0,
        branches=solver.num_branches,
        conflicts=solver.num_conflicts,
    )
    plan = None
    found = code in (cp_model.OPTIMAL, cp_model.FEASIBLE)
    if found:
        loiters = [
            {v for (v, kk), z in cm.loiter.items() if kk == k and solver.value(z)} for k in d.agents
        ]
        routes = Routes.connected((cm.walk(solver, d, k) for k in d.agents), loiters)
        plan = routes_to_plan(scenario, g, routes, "cpsat")
    plan, from_start = _prefer_warm_start(scenario, g, objective, plan, start, "cpsat", info)
    if plan is None:
        status: Status = "infeasible" if code == cp_model.INFEASIBLE else "not_found"
        return ExactResult(status, None, info | {"status": status})
    return _finish(
        scenario,
        g,
        plan,
        info,
        objective,
        solver.objective_value / SCALE if found else None,
        solver.best_objective_bound / SCALE
        if code not in (cp_model.INFEASIBLE, cp_model.MODEL_INVALID)
        else None,
        gap,
        proven=code == cp_model.OPTIMAL and not from_start,
        time_limit=_remaining(end),
    )


# ---------------------------------------------------------------------------------------------
# registry


def _outcome(res: ExactResult) -> PlanOutcome:
    """A method's outcome: a plan only with a feasible status."""
    if res.status in ("optimal", "feasible"):
        return PlanOutcome(res.status, res.plan, "", dict(res.solver))
    msg = (
        "proven infeasible" if res.status == "infeasible" else "no feasible plan within the budget"
    )
    cycles = [c for per_agent in res.solver.get("subtours_found", []) for c in per_agent]
    if cycles:
        msg = (
            f"the solution holds {len(cycles)} subtours (cycles detached from the route, thesis "
            "Fig 2-19): it cannot be flown"
        )
    return PlanOutcome(res.status, None, msg, dict(res.solver))


def _check_options(opts: PlanOptions) -> None:
    if opts.time_limit is not None and opts.time_limit <= 0:
        raise FeintError("--time-limit", f"must be > 0, got {opts.time_limit!r}")
    if not 0 <= opts.gap < 1:
        raise FeintError("--gap", f"must be in [0, 1), got {opts.gap!r}")
    if opts.iterations is not None:
        raise FeintError("--iterations", "applies to the randomized method only")


def _run_milp(scenario: Scenario, opts: PlanOptions) -> PlanOutcome:
    _check_options(opts)
    return _outcome(
        solve_milp(
            scenario,
            objective=opts.objective,
            subtours=opts.subtours,
            time_limit=opts.time_limit,
            gap=opts.gap,
            warm_start=opts.warm_start,
            seed=opts.seed,
            workers=opts.workers,
            sum_bound=opts.sum_bound,
            write_model=opts.write_model,
        )
    )


def _run_cpsat(scenario: Scenario, opts: PlanOptions) -> PlanOutcome:
    _check_options(opts)
    return _outcome(
        solve_cpsat(
            scenario,
            objective=opts.objective,
            time_limit=opts.time_limit,
            gap=opts.gap,
            warm_start=opts.warm_start,
            seed=opts.seed,
            workers=opts.workers,
            write_model=opts.write_model,
        )
    )


def _available(names: Iterable[str]) -> bool:
    import importlib.util

    return all(importlib.util.find_spec(n) is not None for n in names)


register(
    Method(
        "milp",
        "Models 2.2 + 2.3 (thesis §2.4): Pyomo + HiGHS, lazy subtour cuts",
        _run_milp,
        lambda: _available(["highspy", "pyomo"]),
        model_formats=MILP_FORMATS,
    )
)
register(
    Method(
        "cpsat",
        "Problems 1/2 with OR-Tools CP-SAT (add_circuit per agent) + Model 2.3",
        _run_cpsat,
        lambda: _available(["ortools"]),
        model_formats=CPSAT_FORMATS,
    )
)
