"""Model 2.2 over undirected edges (``formulation="undirected"``): per-agent edge
multiplicities, parity and connectivity, as in the branch-and-cut for the min–max K-vehicle
rural postman problem (Benavent, Corberán et al., Networks 2009, 2011).

Travel times and Problem 2 costs are symmetric (times from coordinates; a_r, a_d per edge), so the
direction in which an agent flies an edge carries no information the objective or the constraints
need: the directed model's two arcs of an edge become one integer variable, its multiplicity, and a
walk is recovered from the multigraph of the flown edges by an Euler trail. Notation of
:mod:`feint.planning.exact.models.routing`; edges e = {i, j} ∈ E (the pairs of the arc set), δ(S)
the edges with one end in S.

* x_ek ∈ {0, 1, 2}: times agent k flies edge e (at most once each way, as the directed model);
* y_ik ∈ {0, 1}: agent k visits node i; z_vk ∈ {0, 1}: it loiters at area v;
* p_ik ∈ ℤ≥0: half the degree — x_k(δ(i)) = 2 p_ik + b_ik, b_ik = 1 at the ends of agent k's
  path (s_k ≠ t_k) and 0 elsewhere (**parity**: every node but a path's ends is entered as often
  as left); p_ik ≤ U_i y_ik (U_i − 1 at a path's ends), U_i the visits allowed at node i
  (:func:`feint.planning.exact.models.routing.visit_caps`: ``max_visits``, or 1 where a second visit
  cannot pay);
* **linking**: x_ek ≤ 2 y_ik for e ∋ i, y_ik ≤ p_ik for i ∉ {s_k, t_k};
* **connectivity** (lazy): x_k(δ(S)) ≥ 2 y_ik for S ∌ s_k, t_k and i ∈ S (an agent visiting S
  enters and leaves it), and Σ_k x_k(δ(S)) ≥ 2 for S holding a required element (an area
  of interest, or both ends of a reference edge) and no agent's launch or recovery node;
* coverage, loiter assignment, endurance and the min–max objective as in the directed model,
  with t_e x_ek and c_e x_ek in place of the arcs' terms;
* bounds (several agents): w ≥ the farthest-element round trip
  (:mod:`feint.planning.exact.incumbent`, valid for every plan) and, with ``sum_bound``, the
  aggregate problem's Σ_k v_k ≥ S.

Symmetry of identical agents is handled in the formulation by the area fixings of
:func:`feint.planning.exact.models.routing.symmetry_scheme` (the j-th area of interest goes to an
agent of index ≤ j) and, when agents loiter nowhere, by the value order among them.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import pyomo.environ as pyo

from feint.planning.exact.models import routing
from feint.planning.exact.models.routing import Objective, RoutingData, visit_caps


@dataclass(frozen=True, eq=False)
class EdgeData:
    """The undirected view of :class:`~feint.planning.exact.models.routing.RoutingData`: the edges
    (i < j) of its arc set and the edges at each node."""

    d: RoutingData
    edges: tuple[tuple[int, int], ...]
    at: tuple[tuple[tuple[int, int], ...], ...]

    @cached_property
    def tails(self) -> np.ndarray:
        return np.array([a[0] for a in self.edges], dtype=np.int64)

    @cached_property
    def heads(self) -> np.ndarray:
        return np.array([a[1] for a in self.edges], dtype=np.int64)

    @classmethod
    def of(cls, d: RoutingData) -> EdgeData:
        edges = tuple(sorted({(min(i, j), max(i, j)) for i, j in d.arcs}))
        at: list[list[tuple[int, int]]] = [[] for _ in range(d.n)]
        for e in edges:
            at[e[0]].append(e)
            at[e[1]].append(e)
        return cls(d, edges, tuple(tuple(a) for a in at))

    def time(self, e: tuple[int, int], k: int) -> float:
        return self.d.time[e[0], e[1], k]

    def cost(self, e: tuple[int, int], k: int) -> float:
        return self.d.cost[e[0], e[1], k]

    def ends(self, k: int) -> tuple[int, int]:
        """(s_k, t_k): agent k's launch and recovery node."""
        return self.d.start(k), self.d.end(k)

    def odd(self, i: int, k: int) -> int:
        """b_ik: 1 at the two ends of agent k's path (s_k ≠ t_k), 0 elsewhere."""
        return int(self.d.path(k) and i in self.ends(k))

    def required_nodes(self) -> frozenset[int]:
        """Nodes some agent must visit: the areas of interest and the reference edges' ends."""
        return frozenset(v for v, _ in self.d.areas) | frozenset(
            i for e in self.d.reference_edges for i in e
        )


def define_variables(m: pyo.ConcreteModel, e: EdgeData, caps: list[int]) -> None:
    """x_ek ∈ {0, 1, 2} (≤ 1 between two nodes of U_i = 1), y_ik, z_vk ∈ {0, 1},
    p_ik ∈ {0, …, U_i} (``caps``: :func:`feint.planning.exact.models.routing.visit_caps`)."""
    d = e.d
    m.E = pyo.Set(initialize=list(e.edges), dimen=2, ordered=True)
    m.V = pyo.RangeSet(0, d.n - 1)
    m.K = pyo.Set(initialize=list(d.agents), ordered=True)
    m.VA = pyo.Set(initialize=[v for v, _ in d.areas], ordered=True)
    # an edge between two nodes visited at most once is flown at most once: twice would close
    # it into a cycle of its own, detached from the source
    m.x = pyo.Var(
        m.E,
        m.K,
        domain=pyo.NonNegativeIntegers,
        bounds=lambda m, i, j, k: (0, 1 if caps[i] == caps[j] == 1 else 2),
    )
    m.y = pyo.Var(m.V, m.K, domain=pyo.Binary)
    m.z = pyo.Var(m.VA, m.K, domain=pyo.Binary)
    m.p = pyo.Var(m.V, m.K, domain=pyo.NonNegativeIntegers, bounds=lambda m, i, k: (0, caps[i]))
    routing.bar_loiters(m, d)


def define_degree_constraints(m: pyo.ConcreteModel, e: EdgeData, caps: list[int]) -> None:
    """Parity x_k(δ(i)) = 2 p_ik + b_ik; visits p_ik ≤ U y_ik (U − 1 at a path's ends, whose
    take-off or landing is a visit); linking x_ek ≤ 2 y_ik for e ∋ i and y_ik ≤ p_ik off
    s_k and t_k; y_s_kk = y_t_kk = 1 for a path (every agent takes off and lands),
    y_s_kk ≥ y_ik for a round trip (an agent that flies leaves from its site)."""
    d = e.d

    position = {a: q for q, a in enumerate(e.edges)}

    def parity(m: pyo.ConcreteModel, i: int, k: int) -> object:
        xs = x_vars(m, e, k)
        return pyo.quicksum(xs[position[a]] for a in e.at[i]) == 2 * m.p[i, k] + e.odd(i, k)

    def visits(m: pyo.ConcreteModel, i: int, k: int) -> object:
        cap = caps[i] - 1 if d.path(k) and i in e.ends(k) else caps[i]
        return m.p[i, k] <= cap * m.y[i, k]

    def visited(m: pyo.ConcreteModel, i: int, k: int) -> object:
        if i in e.ends(k):
            if d.path(k):
                return m.y[i, k] == 1
            return pyo.Constraint.Skip
        return m.y[i, k] <= m.p[i, k]

    m.parity = pyo.Constraint(m.V, m.K, rule=parity)
    m.visits = pyo.Constraint(m.V, m.K, rule=visits)
    m.visited = pyo.Constraint(m.V, m.K, rule=visited)
    # a node the agent must visit (one agent: an area of interest; its path's ends) needs no
    # linking row: y_ik = 1 in every solution
    areas = {v for v, _ in d.areas} if len(d.agents) == 1 else set()
    fixed = {k: set(e.ends(k) if d.path(k) else ()) | areas for k in d.agents}
    pairs = [
        (q, i, k) for q, a in enumerate(e.edges) for i in a for k in d.agents if i not in fixed[k]
    ]
    m.link = pyo.Constraint(
        range(len(pairs)),
        rule=lambda m, r: (
            x_vars(m, e, pairs[r][2])[pairs[r][0]] <= 2 * m.y[pairs[r][1], pairs[r][2]]
        ),
    )
    routing.define_leave_from_site(m, d)


def define_reference_constraints(m: pyo.ConcreteModel, e: EdgeData) -> None:
    """Every reference edge is flown by some agent whose pass counts: Σ_k x_ek ≥ 1."""
    ref = [(min(a, b), max(a, b)) for a, b in e.d.reference_edges]
    m.R = pyo.Set(initialize=list(range(len(ref))))
    agents = [k for k in e.d.agents if e.d.covers(k)]
    m.reference = pyo.Constraint(m.R, rule=lambda m, r: sum(m.x[ref[r], k] for k in agents) >= 1)


def define_area_constraints(m: pyo.ConcreteModel, e: EdgeData) -> None:
    """Every area of interest is assigned to one agent that visits it: Σ_k z_vk = 1,
    z_vk ≤ y_vk (z_vk = 0 for an agent without v's sensor)."""
    m.area_assigned = pyo.Constraint(m.VA, rule=lambda m, v: sum(m.z[v, k] for k in m.K) == 1)
    m.area_visited = pyo.Constraint(m.VA, m.K, rule=lambda m, v, k: m.z[v, k] <= m.y[v, k])


def airborne_time(m: pyo.ConcreteModel, e: EdgeData, k: int) -> Any:
    """T_k = Σ_e t_e^k x_ek + Σ_v t_v^k z_vk (airborne loiter only, as the directed model)."""
    loiter = e.d.airborne(k)
    xs = x_vars(m, e, k)
    flown = pyo.quicksum(e.time(a, k) * x for a, x in zip(e.edges, xs, strict=True))
    return flown + sum(loiter[v] * m.z[v, k] for v in loiter if loiter[v])


def route_cost(m: pyo.ConcreteModel, e: EdgeData, k: int) -> Any:
    """C_k = Σ_e c_e x_ek (Problem 2)."""
    xs = x_vars(m, e, k)
    return pyo.quicksum(e.cost(a, k) * x for a, x in zip(e.edges, xs, strict=True))


def per_agent_value(objective: Objective) -> Any:
    return airborne_time if objective == "time" else route_cost


def define_endurance_and_objective(
    m: pyo.ConcreteModel, e: EdgeData, objective: Objective, floor: float | None
) -> None:
    """T_k ≤ T_max,k where it can bind (every edge at its most flights and every loiter
    together exceed T_max,k); min w with w ≥ T_k (``time``) or w ≥ C_k (``cost``), and
    w ≥ the farthest-element bound ``floor`` when one is given. One agent's value is the
    objective itself, with no w and no floor in the model (the driver still reports the
    floor as a bound: :func:`feint.planning.exact.models.routing.define_objective`)."""
    d = e.d
    value = per_agent_value(objective)

    def endurance(m: pyo.ConcreteModel, k: int) -> object:
        xs = x_vars(m, e, k)
        most = sum(e.time(a, k) * x.ub for a, x in zip(e.edges, xs, strict=True))
        if most + sum(d.airborne(k).values()) <= d.endurance[k]:
            return pyo.Constraint.Skip
        return airborne_time(m, e, k) <= d.endurance[k]

    m.endurance = pyo.Constraint(m.K, rule=endurance)
    if len(d.agents) == 1:
        m.objective = pyo.Objective(expr=value(m, e, d.agents[0]), sense=pyo.minimize)
        return
    m.w = pyo.Var(domain=pyo.Reals, bounds=(floor, None))
    m.minmax = pyo.Constraint(m.K, rule=lambda m, k: m.w >= value(m, e, k))
    m.objective = pyo.Objective(expr=m.w, sense=pyo.minimize)


def define_symmetry_constraints(m: pyo.ConcreteModel, e: EdgeData, objective: Objective) -> None:
    """Identical agents: the area fixings and value order of
    :func:`feint.planning.exact.models.routing.define_symmetry_constraints`, over this model's
    values."""
    value = per_agent_value(objective)
    routing.define_symmetry_constraints(m, e.d, objective, lambda m, k: value(m, e, k))


def crossing_edges(e: EdgeData, inside: frozenset[int]) -> np.ndarray:
    """Positions in ``e.edges`` of the edges of δ(S)."""
    mask = np.zeros(e.d.n, dtype=bool)
    mask[list(inside)] = True
    return np.flatnonzero(mask[e.tails] != mask[e.heads])


def x_vars(m: pyo.ConcreteModel, e: EdgeData, k: int) -> list[Any]:
    """Agent k's x_ek in ``e.edges`` order, looked up once per model (indexing a Pyomo
    variable is slow, and every cut reads hundreds of them)."""
    cache: dict[int, list[Any]] = m.__dict__.setdefault("_x_of_agent", {})
    if not cache:
        # one pass over the component's own items: no index validation per lookup
        by_index = dict(m.x.items())
        for kk in e.d.agents:
            cache[kk] = [by_index[(*a, kk)] for a in e.edges]
    return cache[k]


def add_agent_cut(
    m: pyo.ConcreteModel, e: EdgeData, k: int, inside: Iterable[int], node: int
) -> None:
    """x_k(δ(S)) ≥ 2 y_ik for S ∌ s_k, t_k and i ∈ S."""
    s_set = frozenset(inside)
    xs = x_vars(m, e, k)
    crossing = [xs[q] for q in crossing_edges(e, s_set)]
    m.cuts.add(pyo.quicksum(crossing) >= 2 * m.y[node, k])
    m.cut_log.append((k, s_set, node))


def add_required_cut(m: pyo.ConcreteModel, e: EdgeData, inside: Iterable[int]) -> None:
    """Σ_k x_k(δ(S)) ≥ 2 for S holding a required node (:meth:`EdgeData.required_nodes`) and
    no agent's launch or recovery node: some agent flies into S and back out."""
    s_set = frozenset(inside)
    at = crossing_edges(e, s_set)
    crossing = [x_vars(m, e, k)[q] for k in e.d.agents for q in at]
    m.cuts.add(pyo.quicksum(crossing) >= 2)
    m.cut_log.append((None, s_set, None))


def build_undirected_model(
    e: EdgeData, objective: Objective = "cost", floor: float | None = None
) -> pyo.ConcreteModel:
    """The undirected Model 2.2 (module docstring) with an empty ``cuts`` list for the lazy
    connectivity cuts."""
    m = pyo.ConcreteModel(name=f"model-2.2-undirected-{objective}")
    caps = visit_caps(e.d, objective)
    define_variables(m, e, caps)
    define_degree_constraints(m, e, caps)
    define_reference_constraints(m, e)
    define_area_constraints(m, e)
    define_endurance_and_objective(m, e, objective, floor)
    define_symmetry_constraints(m, e, objective)
    m.cuts = pyo.ConstraintList()
    m.cut_log = []
    return m


def define_sum_objective(m: pyo.ConcreteModel, e: EdgeData, objective: Objective) -> None:
    """The aggregate problem behind ``sum_bound``
    (:func:`feint.planning.exact.models.routing.define_sum_objective`) over this model's values."""
    value = per_agent_value(objective)
    routing.define_sum_objective(m, e.d, objective, lambda m, k: value(m, e, k))


def add_sum_bound(m: pyo.ConcreteModel, e: EdgeData, objective: Objective, bound: float) -> None:
    """Σ_k v_k ≥ S and w ≥ S / N (:func:`feint.planning.exact.models.routing.add_sum_bound`)."""
    value = per_agent_value(objective)
    routing.add_sum_bound(m, e.d, objective, bound, lambda m, k: value(m, e, k))
