"""Separation of the cutset inequalities that eliminate subtours (thesis §2.4, Fig 2-19).

* :func:`separate_fractional` — on an LP point, per agent and node, a max-flow from the agent's
  launch node (SciPy's Dinic, :class:`MinCuts`); a flow below what the node needs gives a
  violated set;
* :func:`seed_component_cuts` — once, before the first MIP solve, the sets the LP point flies
  in full (its likely subtours);
* :func:`separate_integer` — on a MIP incumbent, its components not reached from the launch
  node.

A set S is cut for agent k only when S ∌ s_k (the undirected model's: S ∌ s_k, t_k); a cut
summed over the agents only when S holds no agent's launch or recovery node.

Every cut is added through :func:`feint.planning.exact.models.routing.add_connectivity_cut`, the
model's own constraint family.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable

import networkx as nx
import numpy as np
import pyomo.environ as pyo
from scipy.sparse import csr_array
from scipy.sparse.csgraph import breadth_first_order, maximum_flow

from feint.planning.exact.models.routing import RoutingData, add_connectivity_cut
from feint.planning.exact.models.undirected import EdgeData, add_agent_cut, add_required_cut
from feint.planning.exact.walks import Routes

#: A cutset: (agent, S, the node or arc whose value bounds the flow into S).
Cut = tuple[int, frozenset[int], int | tuple[int, int]]
_EPS = 1e-6


def cut_every_agent(m: pyo.ConcreteModel, d: RoutingData, sets: Iterable[frozenset[int]]) -> int:
    """For each set C, x_k(δ⁻(C)) ≥ y_ik for every node i of C and every agent k with
    s_k ∉ C (valid whatever the agent: every route is connected to its launch node); returns
    how many."""
    added = 0
    for inside in sorted(sets, key=sorted):
        for k in d.agents:
            if d.start(k) in inside:
                continue
            for node in sorted(inside):
                add_connectivity_cut(m, d, k, inside, node)
                added += 1
    return added


def separate_integer(m: pyo.ConcreteModel, d: RoutingData, routes: Routes) -> int:
    """Cutset inequalities for the components of an integer solution's routes not reached
    from the agent's launch node (``routes``, rebuilt from the loaded solution); returns how
    many were added.

    A component C found for one agent is cut for every agent and every node of C
    (:func:`cut_every_agent`): a component one agent flies detached is one the others may
    fly next round, and one row per node also rules out a later subtour on part of C."""
    return cut_every_agent(m, d, {frozenset(cyc) for cs in routes.cycles for cyc in cs})


#: Capacities of the separation's max-flow problems are x_ijk in units of 1/FLOW_SCALE.
FLOW_SCALE = 1_000_000


class MinCuts:
    """Minimum s → i cuts in one agent's LP support graph (capacities x_ijk), by SciPy's
    Dinic max flow (``scipy.sparse.csgraph.maximum_flow``, integer capacities in units of
    1/:data:`FLOW_SCALE`). The sink side returned is the set of nodes that reach i in the
    residual graph: the smallest sink side of a minimum cut, the same whichever maximum flow
    is found, and the one ``networkx.minimum_cut`` returns. It gives stronger cuts than the
    largest sink side (the complement of what s reaches), which leaves the bound lower after
    more rounds (``benchmarks/README.md``, exact methods)."""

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
    """Cutset inequalities violated by an LP solution: for every agent k and node i ≠ s_k, the
    max flow from s_k to i in the graph with capacities x_ijk; when it is below
    r_i = max(y_ik, x_ak over the arcs a at i), the sink side S of the min cut is violated.
    Of the cut's valid right-hand sides (y_jk for j ∈ S, x_ak for an arc a touching S:
    :func:`add_connectivity_cut`) the largest in the LP point is taken: with y_ik alone the
    LP can keep y_ik at half the flow through i, and the arc form lifts the root bound of the
    min–max problem."""
    touching: dict[int, list[tuple[int, int]]] = {i: [] for i in range(d.n)}
    for a in d.arcs:
        touching[a[0]].append(a)
        touching[a[1]].append(a)
    added = 0
    for k in d.agents:
        x = {a: m.x[a[0], a[1], k].value or 0.0 for a in d.arcs}
        y = [m.y[i, k].value or 0.0 for i in range(d.n)]
        cuts = MinCuts(d.n, x)
        seen: set[frozenset[int]] = set()
        s = d.start(k)
        for i in range(d.n):
            if i == s:
                continue
            need = max([y[i]] + [x[a] for a in touching[i]])
            if need <= tol:
                continue
            value, key = cuts.cut(s, i)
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


def connected_unions(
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

    For every agent, the arcs the LP point flies in full (x_ijk = 1) form components; those without
    the agent's launch and recovery nodes, and the unions of up to :data:`SEED_DEPTH` of them
    connected by arcs, are the detached cycles the first MIP round would otherwise find (on
    charles-river: single deception routes out and back, and chains of neighbouring ones).
    Each set S gets x_k(δ⁻(S)) ≥ y_ik for every node i ∈ S and every agent with s_k ∉ S
    (:func:`cut_every_agent`). Returns how many were added. Unions matter: a first
    incumbent often flies two or three neighbouring deception routes as one detached cycle,
    which cuts on single components leave for a later lazy round."""
    arcs = set(d.arcs)
    sets: set[frozenset[int]] = set()
    for k in d.agents:
        full = nx.Graph()
        full.add_edges_from(a for a in d.arcs if (m.x[a[0], a[1], k].value or 0.0) > 1 - _EPS)
        comps = [
            frozenset(c)
            for c in nx.connected_components(full)
            if d.start(k) not in c and d.end(k) not in c and len(c) > 1
        ]
        joined = {
            (p, q)
            for (p, a), (q, b) in itertools.combinations(enumerate(comps), 2)
            if any((i, j) in arcs for i in a for j in b)
        }
        sets.update(connected_unions(comps, joined, SEED_DEPTH))
    return cut_every_agent(m, d, sets)


# ---------------------------------------------------------------------------------------------
# the undirected formulation (feint.planning.exact.models.undirected)


def separate_integer_undirected(m: pyo.ConcreteModel, e: EdgeData, routes: Routes) -> int:
    """Connectivity cuts for the detached components of an integer solution's routes.

    A component C holding a required node gets Σ_k x_k(δ(C)) ≥ 2 — for one agent this is
    the textbook subtour row, and it holds whatever agent serves C — and, with several agents,
    x_k(δ(C)) ≥ 2 y_ik for the agent k flying it. A component with no required node (a
    deception loop flown for its negative cost) gets x_k(δ(C)) ≥ 2 y_ik for every agent and
    every node of C: another agent may fly it next round. With two components or more holding
    required nodes, the rest of the graph beyond the walks gets its row as well (the textbook
    loop's cut of the depot's component). Returns how many rows were added. A row summed over
    the agents needs C free of every launch and recovery node; an agent's row, of its own
    (:func:`add_agent_cut`)."""
    required = e.required_nodes()
    sites = e.d.sites
    added = 0
    seen: set[frozenset[int]] = set()
    for k, cs in enumerate(routes.cycles):
        for cyc in cs:
            comp = frozenset(cyc)
            if comp & required:
                if comp not in seen and not comp & sites:
                    add_required_cut(m, e, comp)
                    added += 1
                if len(e.d.agents) > 1:
                    add_agent_cut(m, e, k, comp, min(comp))
                    added += 1
            elif comp not in seen:
                for kk in e.d.agents:
                    if comp & set(e.ends(kk)):
                        continue
                    for node in sorted(comp):
                        add_agent_cut(m, e, kk, comp, node)
                        added += 1
            seen.add(comp)
    # the far side of the walks, as the textbook loop cuts every component, the depot's too:
    # with two detached components or more, δ(V ∖ walks) is a row none of theirs is
    flown = frozenset().union(*(frozenset(w) for w in routes.walks))
    rest = frozenset(range(e.d.n)) - flown
    detached = [c for c in seen if c & required]
    if len(detached) > 1 and rest & required and rest not in seen and not rest & sites:
        add_required_cut(m, e, rest)
        added += 1
    return added


def _support(
    e: EdgeData, x: dict[tuple[int, int], float], sites: list[int]
) -> dict[tuple[int, int], float]:
    """Both directions of each edge at capacity x_e, every node of ``sites`` merged into the
    first (an arc of capacity 4 per agent each way), for ``sites[0]`` → i cuts whose sink side
    holds none of them."""
    cap = {}
    for (i, j), v in x.items():
        if v > _EPS:
            cap[i, j] = cap[j, i] = v
    s = sites[0]
    for t in sites[1:]:
        cap[s, t] = cap[t, s] = cap.get((s, t), 0.0) + 4.0 * max(1, len(e.d.agents))
    return cap


def _merged(*nodes: int) -> list[int]:
    """``nodes`` each once, in their order."""
    return list(dict.fromkeys(nodes))


def separate_fractional_undirected(m: pyo.ConcreteModel, e: EdgeData, tol: float = 1e-4) -> int:
    """Connectivity cuts violated by an LP point, by max flow from the agent's launch node (its
    recovery node merged into it): per agent k and node i, a minimum s_k → i cut below 2 y_ik
    gives x_k(δ(S)) ≥ 2 y_jk for the node j of the sink side S with the largest y_jk; with
    several agents, on the capacities Σ_k x_ek with every agent's sites merged, a minimum cut
    below 2 around a required node gives Σ_k x_k(δ(S)) ≥ 2. Returns how many rows were
    added."""
    d = e.d
    added = 0
    seen: set[tuple[int | None, frozenset[int]]] = set()
    total: dict[tuple[int, int], float] = dict.fromkeys(e.edges, 0.0)
    for k in d.agents:
        x = {a: m.x[a, k].value or 0.0 for a in e.edges}
        for a, v in x.items():
            total[a] += v
        y = [m.y[i, k].value or 0.0 for i in range(d.n)]
        ends = _merged(*e.ends(k))
        cuts = MinCuts(d.n, _support(e, x, ends))
        for i in range(d.n):
            if i in ends or 2 * y[i] <= tol:
                continue
            value, side = cuts.cut(ends[0], i)
            if value >= 2 * y[i] - tol or (k, side) in seen:
                continue
            seen.add((k, side))
            add_agent_cut(m, e, k, side, max(side, key=lambda j: y[j]))
            added += 1
    if len(d.agents) > 1:
        sites = _merged(*(i for k in d.agents for i in e.ends(k)))
        cuts = MinCuts(d.n, _support(e, total, sites))
        for i in sorted(e.required_nodes() - d.sites):
            value, side = cuts.cut(sites[0], i)
            if value >= 2 - tol or (None, side) in seen:
                continue
            seen.add((None, side))
            add_required_cut(m, e, side)
            added += 1
    return added
