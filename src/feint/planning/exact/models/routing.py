"""Declarative Pyomo models of the exact methods (thesis §2.4): Model 2.1 and Model 2.2.

A model only declares; :mod:`feint.planning.exact` runs it. Each constraint family is one
``define_*`` function whose docstring states its mathematics. Notation: agents k ∈ K, directed
arcs (i, j) ∈ A (pairs within ``adjacency_radius`` and every street edge, both ways), travel
times t_ij^k, Problem 2 costs c_ij^k, agent k's launch node s_k and recovery node t_k (the
scenario's source s and target t unless its type has its own), reference edges p_r, areas of
interest v ∈ V_A with loiter t_v, endurance T_k.

A mixed fleet (thesis §5.2) is the same model with each agent's own data: its speed (t_ij^k,
c_ij^k), endurance, sites (flow conservation, degrees and cutsets at s_k and t_k) and sensors
(z_vk = 0 for an area v whose sensor agent k does not carry: it may fly over v, but its loiter
there does not count); the min–max is over the agents' own values.

Modelling choice (documented in the README): an agent flies each arc at most once per direction
(``x`` binary) and visits each node at most ``max_visits`` = U times (default 2). U = 2 is needed
when the target or the source lies inside the reference (fly past it, come back to it); it keeps
the MILP and the CP-SAT model (one ``add_circuit`` per agent over U copies of every node) the
same problem, and bounds the shuttling on negative-cost deception edges that, with subtours,
gave the thesis its trivial cycles (Fig 2-19).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Literal

import numpy as np
import pyomo.environ as pyo

from feint.core.graph import EnvironmentGraph
from feint.core.scenario import Scenario
from feint.planning.exact.agents import (
    agent_sites,
    airborne_loiter,
    barred_loiters,
    reference_coverers,
)

Objective = Literal["time", "cost"]
Subtours = Literal["cuts", "flow", "none"]


@dataclass(frozen=True, eq=False)
class RoutingData:
    """Plain data of Problems 1 and 2 on the arc set: what every exact model is built from.

    ``source`` and ``target`` are the scenario's; ``starts`` and ``ends`` each agent's launch
    and recovery node (empty: every agent at ``source`` and ``target``), read through
    :meth:`start` and :meth:`end`. ``barred`` holds the (area, agent) pairs whose loiter does
    not count (the agent lacks the area's sensor); ``coverers`` the agents whose pass over a
    reference edge counts (None: every agent). :meth:`airborne` is agent k's airborne
    loiter."""

    n: int
    ids: tuple[str, ...]
    arcs: tuple[tuple[int, int], ...]
    agents: tuple[int, ...]
    time: dict[tuple[int, int, int], float]  # (i, j, k) -> t_ij for agent k
    cost: dict[tuple[int, int, int], float]  # (i, j, k) -> c_ij for agent k
    source: int
    target: int
    endurance: tuple[float, ...]
    reference_edges: tuple[tuple[int, int], ...]
    areas: tuple[tuple[int, float], ...]
    identical_agents: bool
    max_visits: int = 2
    starts: tuple[int, ...] = ()
    ends: tuple[int, ...] = ()
    barred: frozenset[tuple[int, int]] = frozenset()
    coverers: tuple[int, ...] | None = None

    def start(self, k: int) -> int:
        """s_k: agent k's launch node."""
        return self.starts[k] if self.starts else self.source

    def end(self, k: int) -> int:
        """t_k: agent k's recovery node."""
        return self.ends[k] if self.ends else self.target

    def path(self, k: int) -> bool:
        """Whether agent k flies a path (s_k ≠ t_k) rather than a round trip."""
        return self.start(k) != self.end(k)

    @cached_property
    def sites(self) -> frozenset[int]:
        """Every agent's launch and recovery node."""
        return frozenset(self.start(k) for k in self.agents) | frozenset(
            self.end(k) for k in self.agents
        )

    @cached_property
    def _airborne(self) -> dict[int, dict[int, float]]:
        return {k: airborne_loiter(self.areas, self.start(k), self.end(k)) for k in self.agents}

    def airborne(self, k: int) -> dict[int, float]:
        """Agent k's airborne loiter t_v^k at each area: t_v, 0 at s_k and t_k."""
        return self._airborne[k]

    def may_loiter(self, v: int, k: int) -> bool:
        """Whether agent k's loiter at area v counts (it carries the area's sensor)."""
        return (v, k) not in self.barred

    def covers(self, k: int) -> bool:
        """Whether agent k's pass over a reference edge counts (it carries its sensor)."""
        return self.coverers is None or k in self.coverers

    @property
    def complete(self) -> bool:
        """Whether every ordered pair of nodes is an arc (a complete graph, as in the routing
        benchmarks' instances, rather than streets)."""
        return len(self.arcs) == self.n * (self.n - 1)

    def out_arcs(self, i: int) -> list[tuple[int, int]]:
        return [a for a in self.arcs if a[0] == i]

    def in_arcs(self, i: int) -> list[tuple[int, int]]:
        return [a for a in self.arcs if a[1] == i]


def routing_data(
    scenario: Scenario,
    graph: EnvironmentGraph,
    extra_arcs: Iterable[tuple[int, int]] = (),
    max_visits: int = 2,
) -> RoutingData:
    """Routing data of a scenario; ``extra_arcs`` widen the arc set (e.g. a warm start's).
    Agents are identical (:func:`symmetry_scheme`) when they share speed, endurance, sites,
    sensors and vehicle."""
    arcs = sorted(set(graph.arcs()) | {(int(i), int(j)) for i, j in extra_arcs if i != j})
    agents = tuple(range(len(scenario.agents)))
    time: dict[tuple[int, int, int], float] = {}
    cost: dict[tuple[int, int, int], float] = {}
    if arcs:
        tail, head = np.array(arcs, dtype=np.int64).T
        length = graph.distance[tail, head]
    for k, ag in enumerate(scenario.agents):
        for q, (i, j) in enumerate(arcs):
            time[i, j, k] = float(length[q] / ag.speed)
            cost[i, j, k] = graph.cost(i, j, ag)
    starts, ends = agent_sites(scenario, graph)

    def kind(k: int) -> tuple[Any, ...]:
        a = scenario.agents[k]
        return (a.speed, a.endurance, starts[k], ends[k], a.sensors, a.vehicle)

    return RoutingData(
        n=graph.n,
        ids=graph.ids,
        arcs=tuple(arcs),
        agents=agents,
        time=time,
        cost=cost,
        source=graph.source,
        target=graph.target,
        endurance=tuple(a.endurance for a in scenario.agents),
        reference_edges=tuple(
            (graph.index[u], graph.index[v]) for u, v in scenario.reference_edges
        ),
        areas=graph.areas,
        identical_agents=all(kind(k) == kind(0) for k in agents),
        max_visits=max_visits,
        starts=starts,
        ends=ends,
        barred=barred_loiters(scenario, graph),
        coverers=reference_coverers(scenario),
    )


def visit_caps(d: RoutingData, objective: Objective) -> list[int]:
    """Per node, the most visits an agent's walk makes in the model: U = ``max_visits``, or 1
    where a second visit can never pay. That is so when every pair of nodes is an arc and the
    objective obeys the triangle inequality (Problem 1, whose times are straight-line
    distances; Problem 2 when every cost is the time): a walk through i twice, a → i → b,
    is shortcut to a → b at no loss and no gain of airborne time, i keeping its other
    visit (and its loiter). Nodes at a reference edge (whose hops must stay) and every
    agent's launch and recovery node keep U."""
    n = d.n
    metric = objective == "time" or all(
        abs(d.cost[key] - d.time[key]) <= 1e-9 * max(1.0, d.time[key]) for key in d.cost
    )
    if not (d.complete and metric) or d.max_visits < 2:
        return [d.max_visits] * n
    keep = set(d.sites) | {i for e in d.reference_edges for i in e}
    return [d.max_visits if i in keep else 1 for i in range(n)]


# ---------------------------------------------------------------------------------------------
# constraint families


def define_flow_variables(m: pyo.ConcreteModel, d: RoutingData) -> None:
    """x[i, j, k] ∈ {0, 1}: agent k flies arc (i, j); y[i, k] ∈ {0, 1}: agent k visits node i;
    z[v, k] ∈ {0, 1}: agent k loiters at area of interest v."""
    m.A = pyo.Set(initialize=list(d.arcs), dimen=2, ordered=True)
    m.V = pyo.RangeSet(0, d.n - 1)
    m.K = pyo.Set(initialize=list(d.agents), ordered=True)
    m.VA = pyo.Set(initialize=[v for v, _ in d.areas], ordered=True)
    m.x = pyo.Var(m.A, m.K, domain=pyo.Binary)
    m.y = pyo.Var(m.V, m.K, domain=pyo.Binary)
    m.z = pyo.Var(m.VA, m.K, domain=pyo.Binary)
    bar_loiters(m, d)


def bar_loiters(m: pyo.ConcreteModel, d: RoutingData) -> None:
    """z_vk = 0 (its upper bound) where agent k lacks the sensor area v requires."""
    for v, k in sorted(d.barred):
        m.z[v, k].setub(0)


def define_conservation_constraints(
    m: pyo.ConcreteModel, d: RoutingData, caps: list[int] | None = None
) -> None:
    """Flow conservation s_k → t_k for every agent k and node i:
    Σ_j x_jik − Σ_j x_ijk = −1 at i = s_k, +1 at i = t_k, 0 elsewhere (all 0 when s_k = t_k);
    at most U visits: Σ_j x_jik ≤ U y_ik and Σ_j x_ijk ≤ U y_ik, where for s_k ≠ t_k the
    take-off counts as a visit of s_k (Σ_j x_js_kk ≤ U − 1) and the landing as one of t_k
    (Σ_j x_t_kjk ≤ U − 1). ``caps`` gives U per node (:func:`visit_caps`; ``max_visits``
    everywhere by default)."""
    ins = {i: d.in_arcs(i) for i in range(d.n)}
    outs = {i: d.out_arcs(i) for i in range(d.n)}
    caps = caps if caps is not None else [d.max_visits] * d.n

    def balance(m: pyo.ConcreteModel, i: int, k: int) -> object:
        rhs = 0
        if d.path(k):
            rhs = -1 if i == d.start(k) else (1 if i == d.end(k) else 0)
        inflow = sum(m.x[a, b, k] for a, b in ins[i])
        outflow = sum(m.x[a, b, k] for a, b in outs[i])
        return inflow - outflow == rhs

    m.conservation = pyo.Constraint(m.V, m.K, rule=balance)

    def degree_in(m: pyo.ConcreteModel, i: int, k: int) -> object:
        u = caps[i]
        cap = u - 1 if d.path(k) and i == d.start(k) else u
        return sum(m.x[a, b, k] for a, b in ins[i]) <= cap * m.y[i, k]

    def degree_out(m: pyo.ConcreteModel, i: int, k: int) -> object:
        u = caps[i]
        cap = u - 1 if d.path(k) and i == d.end(k) else u
        return sum(m.x[a, b, k] for a, b in outs[i]) <= cap * m.y[i, k]

    m.degree_in = pyo.Constraint(m.V, m.K, rule=degree_in)
    m.degree_out = pyo.Constraint(m.V, m.K, rule=degree_out)


def define_visit_constraints(m: pyo.ConcreteModel, d: RoutingData) -> None:
    """A node is visited only when flown into (or is the agent's launch node): y_ik ≤ Σ_j x_jik
    for i ≠ s_k, and y_s_kk = y_t_kk = 1 when s_k ≠ t_k (every agent takes off and lands);
    y_s_kk ≥ y_ik when s_k = t_k (an agent that flies leaves from its site). y_t_kk = 1 is
    implied for integer points (the landing flies into t_k) but not in the LP, where the
    degree bound alone lets y_t_kk fall to 1/U and weakens every cutset around it."""

    def rule(m: pyo.ConcreteModel, i: int, k: int) -> object:
        s, t = d.start(k), d.end(k)
        if i == s:
            return m.y[i, k] == 1 if s != t else pyo.Constraint.Skip
        if i == t and s != t:
            return m.y[i, k] == 1
        return m.y[i, k] <= sum(m.x[a, b, k] for a, b in d.in_arcs(i))

    m.visit = pyo.Constraint(m.V, m.K, rule=rule)
    define_leave_from_site(m, d)


def define_leave_from_site(m: pyo.ConcreteModel, d: RoutingData) -> None:
    """y_s_kk ≥ y_ik for an agent k whose launch and recovery node are one (s_k = t_k): it
    visits a node only if it leaves its site. Shared by the directed and undirected models."""
    if any(not d.path(k) for k in d.agents):

        def from_site(m: pyo.ConcreteModel, i: int, k: int) -> object:
            if d.path(k):
                return pyo.Constraint.Skip
            return m.y[d.start(k), k] >= m.y[i, k]

        m.visit_source = pyo.Constraint(m.V, m.K, rule=from_site)


def define_reference_constraints(m: pyo.ConcreteModel, d: RoutingData) -> None:
    """Every reference edge {u, v} ∈ p_r is flown by some agent in either direction — per edge,
    not the thesis's aggregate Σ x ≥ n_r: Σ_k (x_uvk + x_vuk) ≥ 1, over the agents whose
    pass counts (those carrying the reference's sensor)."""
    arcs = set(d.arcs)
    m.R = pyo.Set(initialize=list(range(len(d.reference_edges))))
    agents = [k for k in d.agents if d.covers(k)]

    def rule(m: pyo.ConcreteModel, r: int) -> object:
        u, v = d.reference_edges[r]
        terms = [m.x[a, b, k] for k in agents for a, b in ((u, v), (v, u)) if (a, b) in arcs]
        return sum(terms) >= 1

    m.reference = pyo.Constraint(m.R, rule=rule)


def define_area_constraints(m: pyo.ConcreteModel, d: RoutingData) -> None:
    """Every area of interest v is assigned to one agent, which visits it and loiters there:
    Σ_k z_vk = 1 and z_vk ≤ y_vk (z_vk = 0 for an agent without v's sensor:
    :func:`bar_loiters`)."""
    m.area_assigned = pyo.Constraint(m.VA, rule=lambda m, v: sum(m.z[v, k] for k in m.K) == 1)
    m.area_visited = pyo.Constraint(m.VA, m.K, rule=lambda m, v, k: m.z[v, k] <= m.y[v, k])


def airborne_time(m: pyo.ConcreteModel, d: RoutingData, k: int) -> Any:
    """T_k = Σ_(i,j) t_ij^k x_ijk + Σ_v t_v^k z_vk (thesis §2.2), where t_v^k = 0 for an area
    at agent k's launch or recovery node: it loiters there before the take-off or after the
    landing, outside airborne time (docs/formats.md §2, :meth:`RoutingData.airborne`)."""
    loiter = d.airborne(k)
    return sum(d.time[i, j, k] * m.x[i, j, k] for i, j in d.arcs) + sum(
        loiter[v] * m.z[v, k] for v in loiter if loiter[v]
    )


def route_cost(m: pyo.ConcreteModel, d: RoutingData, k: int) -> Any:
    """C_k = Σ_(i,j) c_ij x_ijk with c = a_r·t on p_r, a_d·t on E_d, t elsewhere (Problem 2)."""
    return sum(d.cost[i, j, k] * m.x[i, j, k] for i, j in d.arcs)


def per_agent_value(objective: Objective) -> Any:
    """The quantity the objective takes the max of: :func:`airborne_time` (``time``) or
    :func:`route_cost` (``cost``)."""
    return airborne_time if objective == "time" else route_cost


def define_endurance_constraints(m: pyo.ConcreteModel, d: RoutingData) -> None:
    """Airborne time within endurance: T_k ≤ T_max,k, for each agent whose arcs and loiters
    together could exceed it (a row that cannot bind is left out: it is dense over every arc)."""

    def rule(m: pyo.ConcreteModel, k: int) -> object:
        most = sum(d.time[i, j, k] for i, j in d.arcs) + sum(d.airborne(k).values())
        if most <= d.endurance[k]:
            return pyo.Constraint.Skip
        return airborne_time(m, d, k) <= d.endurance[k]

    m.endurance = pyo.Constraint(m.K, rule=rule)


def define_objective(m: pyo.ConcreteModel, d: RoutingData, objective: Objective) -> None:
    """min–max: minimise w with w ≥ T_k (Problem 1, ``time``) or w ≥ C_k (Problem 2,
    ``cost``) for every agent. One agent's value is the objective itself, with no w: the row
    w ≥ T_k is dense over every arc, and HiGHS does not substitute it out of each LP
    (benchmarks/README.md, Exact methods at scale)."""
    value = per_agent_value(objective)
    if len(d.agents) == 1:
        m.objective = pyo.Objective(expr=value(m, d, d.agents[0]), sense=pyo.minimize)
        return
    m.w = pyo.Var(domain=pyo.Reals)
    m.minmax = pyo.Constraint(m.K, rule=lambda m, k: m.w >= value(m, d, k))
    m.objective = pyo.Objective(expr=m.w, sense=pyo.minimize)


AgentValue = Callable[[pyo.ConcreteModel, int], Any]


def _agent_value(d: RoutingData, objective: Objective, value: AgentValue | None) -> AgentValue:
    """``value`` itself, or this model's :func:`per_agent_value` as a function of (m, k)."""
    if value is not None:
        return value
    of = per_agent_value(objective)
    return lambda m, k: of(m, d, k)


def define_sum_objective(
    m: pyo.ConcreteModel, d: RoutingData, objective: Objective, value: AgentValue | None = None
) -> None:
    """The aggregate problem behind ``sum_bound``: minimise Σ_k T_k (``time``) or Σ_k C_k
    (``cost``) over the same constraints, in place of the min–max objective. Since
    max_k v_k ≥ (1/N) Σ_k v_k for every solution, its optimum S* (or any lower bound of it)
    gives w ≥ S*/N for the min–max problem: the Lagrangian bound of w ≥ v_k with equal
    multipliers 1/N, solved as an integer programme rather than relaxed. Symmetry breaking
    by value order is dropped (the area fixings stay): the aggregate problem over more
    solutions has the same optimum. ``value(m, k)``: agent k's quantity (default this model's;
    the undirected model passes its own). With one agent the model's objective already is
    that sum (:func:`define_objective`), and it is kept."""
    if m.component("minmax") is None:
        return
    value = _agent_value(d, objective, value)
    m.objective.deactivate()
    m.minmax.deactivate()
    if hasattr(m, "symmetry"):
        # the order T_1 ≥ T_2 ≥ … keeps the same optimum here (any permutation of a solution
        # has its sum) but slows HiGHS down on the aggregate problem
        m.symmetry.deactivate()
    m.sum_objective = pyo.Objective(expr=sum(value(m, k) for k in d.agents), sense=pyo.minimize)


def add_sum_bound(
    m: pyo.ConcreteModel,
    d: RoutingData,
    objective: Objective,
    bound: float,
    value: AgentValue | None = None,
) -> None:
    """A lower bound S ≤ S* of the aggregate problem (:func:`define_sum_objective`) as two
    valid inequalities of the min–max model: Σ_k v_k ≥ S (every feasible solution is one of
    the aggregate problem's) and w ≥ S / N (w ≥ v_k for every k; the first alone where one
    agent's model has no w)."""
    value = _agent_value(d, objective, value)
    m.sum_bound = pyo.Constraint(expr=sum(value(m, k) for k in d.agents) >= bound)
    if m.component("w") is not None:
        m.sum_bound_w = pyo.Constraint(expr=m.w >= bound / len(d.agents))


def symmetry_scheme(d: RoutingData) -> tuple[list[tuple[int, int]], list[tuple[int, int]]]:
    """How the MILP tells identical agents apart: the (area, agent) assignments ruled out,
    and the pairs (k, k + 1) ordered by value. (CP-SAT keeps the value order of all agents,
    which served it better: :mod:`feint.planning.exact.models.sat`.)

    Relabel the agents of any solution in the order of the first area of interest (in the
    scenario's order) each loiters at, agents loitering nowhere last and sorted by value.
    Then the j-th area's agent has index ≤ j (j = 0, 1, …): z_vjk = 0 for k > j; and agents
    k ≥ |V_A| loiter nowhere, so v_k ≥ v_(k+1) among them. Every solution has such a copy
    with the same objective, min–max or sum. Unlike the value order alone, the fixings bind
    the LP: it cannot split the first area's loiter between the agents."""
    if not d.identical_agents or len(d.agents) < 2:
        return [], []
    fixed = [(v, k) for j, (v, _) in enumerate(d.areas) for k in d.agents if k > j]
    first_free = min(len(d.areas), len(d.agents))
    ordered = [(k, k + 1) for k in d.agents[first_free:-1]]
    return fixed, ordered


def define_symmetry_constraints(
    m: pyo.ConcreteModel,
    d: RoutingData,
    objective: Objective,
    value: AgentValue | None = None,
) -> None:
    """Identical agents are interchangeable; keep one of the N! copies of each solution
    (:func:`symmetry_scheme`): z_vjk = 0 for k > j for the j-th area of interest, and the
    objective's own quantity ordered among the agents that loiter nowhere,
    T_k ≥ T_(k+1) (or C_k ≥ C_(k+1)) for k ≥ |V_A| — all agents when there is no area.
    ``value(m, k)`` is agent k's quantity (default: this model's :func:`per_agent_value`;
    the undirected model passes its own)."""
    fixed, ordered = symmetry_scheme(d)
    if fixed:
        m.symmetry_areas = pyo.Constraint(
            range(len(fixed)), rule=lambda m, q: m.z[fixed[q][0], fixed[q][1]] == 0
        )
    if ordered:
        value = _agent_value(d, objective, value)
        m.symmetry = pyo.Constraint(
            range(len(ordered)),
            rule=lambda m, q: value(m, ordered[q][0]) >= value(m, ordered[q][1]),
        )


def define_single_commodity_flow(m: pyo.ConcreteModel, d: RoutingData) -> None:
    """Compact subtour elimination (``subtours="flow"``): per agent a commodity f_ijk ≥ 0 leaves
    its launch node and every visited node consumes one unit, so every visited node is reached
    from s_k: f_ijk ≤ (n − 1) x_ijk and Σ_j f_jik − Σ_j f_ijk = y_ik for i ≠ s_k."""
    m.f = pyo.Var(m.A, m.K, domain=pyo.NonNegativeReals, bounds=(0, d.n - 1))
    m.f_cap = pyo.Constraint(
        m.A, m.K, rule=lambda m, i, j, k: m.f[i, j, k] <= (d.n - 1) * m.x[i, j, k]
    )  # each visited node consumes one unit, so n - 1 units suffice on any arc

    def consume(m: pyo.ConcreteModel, i: int, k: int) -> object:
        if i == d.start(k):
            return pyo.Constraint.Skip
        inflow = sum(m.f[a, b, k] for a, b in d.in_arcs(i))
        outflow = sum(m.f[a, b, k] for a, b in d.out_arcs(i))
        return inflow - outflow == m.y[i, k]

    m.f_consume = pyo.Constraint(m.V, m.K, rule=consume)


def add_connectivity_cut(
    m: pyo.ConcreteModel,
    d: RoutingData,
    k: int,
    inside: Iterable[int],
    node: int | tuple[int, int],
) -> None:
    """A lazily separated cutset inequality (``subtours="cuts"``): for S ⊆ V \\ {s_k},
    Σ_{(u, v) ∈ A, u ∉ S, v ∈ S} x_uvk ≥ y_ik for a node i ∈ S (``node`` an int) — agent k
    enters S if it visits any node of S — or ≥ x_abk for an arc (a, b) with a or b in S
    (``node`` a pair): flying that arc visits S. The arc form is the stronger one in the LP,
    where y_ik may sit at 1/U of the flow through i (the degree bound) while an arc at i is
    flown in full."""
    s_set = set(inside)
    crossing = [m.x[u, v, k] for u, v in d.arcs if u not in s_set and v in s_set]
    rhs = m.x[node[0], node[1], k] if isinstance(node, tuple) else m.y[node, k]
    m.cuts.add(sum(crossing) >= rhs)
    m.cut_log.append((k, frozenset(s_set), node))


def build_routing_model(
    d: RoutingData, objective: Objective = "cost", subtours: Subtours = "cuts"
) -> pyo.ConcreteModel:
    """Model 2.2 for Problem 1 (``time``) or Problem 2 (``cost``), per-edge reference coverage,
    loiter assignment, endurance, min–max objective and symmetry breaking. ``subtours``:
    ``cuts`` leaves an empty ``cuts`` list for the solver to fill lazily, ``flow`` adds the
    compact single-commodity flow, ``none`` adds nothing (the thesis's model, whose solutions
    may hold cycles detached from the route, Fig 2-19)."""
    m = pyo.ConcreteModel(name=f"model-2.2-{objective}-{subtours}")
    define_flow_variables(m, d)
    define_conservation_constraints(m, d, visit_caps(d, objective))
    define_visit_constraints(m, d)
    define_reference_constraints(m, d)
    define_area_constraints(m, d)
    define_endurance_constraints(m, d)
    define_objective(m, d, objective)
    define_symmetry_constraints(m, d, objective)
    if subtours == "flow":
        define_single_commodity_flow(m, d)
    m.cuts = pyo.ConstraintList()
    m.cut_log = []  # (agent, S, node or arc) of every cut added, to hand them to another model
    return m


def build_shortest_path_model(d: RoutingData) -> pyo.ConcreteModel:
    """Model 2.1 (thesis §2.4): N agents' shortest paths s_k → t_k, min–max cost, flow
    conservation only. Without coverage constraints its optimum avoids the costly reference
    edges — the baseline that shows why Model 2.2 needs them."""
    m = pyo.ConcreteModel(name="model-2.1")
    define_flow_variables(m, d)
    define_conservation_constraints(m, d)
    define_visit_constraints(m, d)
    define_objective(m, d, "cost")
    m.cuts = pyo.ConstraintList()
    m.cut_log = []
    return m
