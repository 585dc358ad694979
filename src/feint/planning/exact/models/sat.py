"""The CP-SAT counterpart of Problems 1 and 2 (thesis §2.2), declared in the order of the
OR-Tools samples: data, variables, constraints, objective.

One ``add_circuit`` per agent over U copies of every node (U = ``max_visits``, so an agent may pass
a node up to U times, as in the MILP of :mod:`feint.planning.exact.models.routing`) plus a closing
node D: agent k's circuit runs (s_k, 0) → … → t_k → D → (s_k, 0) from its own launch node s_k to its
own recovery node t_k; when s_k = t_k, the final return to s_k enters D and (s_k, 0) → D means
"stays on the ground". A copy off the circuit carries a self-loop; copy a + 1 is used only after
copy a. An arc is flown at most once per direction (the sum of its copy literals is at most 1). An
agent without the sensor an area requires has no loiter literal there (it may still fly over it); a
reference edge is covered by the agents carrying its sensor. Times and costs are integers in units
of 1/SCALE s; times are rounded up so that an integer-feasible route is feasible in floats. Min–max
through ``add_max_equality``.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any

from ortools.sat.python import cp_model

from feint.planning.exact.models.routing import Objective, RoutingData

SCALE = 1000


@dataclass
class CpsatModel:
    model: cp_model.CpModel
    arc: dict[tuple[int, int, int], list[tuple[int, int, cp_model.IntVar]]]  # (i, j, k) -> copies
    succ: list[dict[int, list[tuple[int, cp_model.IntVar]]]]  # per agent: copy -> (next, lit)
    loiter: dict[tuple[int, int], cp_model.IntVar]  # (v, k)
    objective: cp_model.IntVar
    copies: int
    closing: int

    def walk(self, solver: cp_model.CpSolver, d: RoutingData, k: int) -> list[int]:
        """Agent k's walk, read along its circuit from (s_k, 0) to D."""
        u, s = self.copies, d.start(k)
        here = s * u
        walk = [s]
        while True:
            nxt = next(h for h, lit in self.succ[k].get(here, []) if solver.value(lit))
            if nxt == self.closing:
                if not d.path(k) and len(walk) > 1:
                    walk.append(s)
                return walk
            walk.append(nxt // u)
            here = nxt


@dataclass
class _Circuit:
    """One agent's circuit while it is declared: its arcs (tail copy, head copy, literal),
    the successors of each copy, the skip literal of each copy off the circuit, and its time
    and cost terms."""

    arcs: list[tuple[int, int, cp_model.IntVar]] = field(default_factory=list)
    succ: dict[int, list[tuple[int, cp_model.IntVar]]] = field(default_factory=dict)
    skip: dict[int, cp_model.IntVar] = field(default_factory=dict)
    time_terms: list[Any] = field(default_factory=list)
    cost_terms: list[Any] = field(default_factory=list)

    def add(self, tail: int, head: int, lit: cp_model.IntVar) -> None:
        self.arcs.append((tail, head, lit))
        self.succ.setdefault(tail, []).append((head, lit))


@dataclass(frozen=True)
class _Copies:
    """The node copies of the model: U copies of every node (copy c is node c // U, visit
    c % U) and the closing node D = n·U."""

    d: RoutingData

    @property
    def u(self) -> int:
        return self.d.max_visits

    @property
    def closing(self) -> int:
        return self.d.n * self.u

    def name(self, c: int) -> str:
        return "D" if c == self.closing else f"{self.d.ids[c // self.u]}#{c % self.u}"


def build_cpsat_model(d: RoutingData, objective: Objective = "cost") -> CpsatModel:
    """Declare the CP-SAT model of Problem 1 (``time``) or Problem 2 (``cost``): per agent its
    arcs, circuit, loiters and endurance, then the mission's coverage and areas, then the
    min–max objective (thesis §2.2)."""
    m = cp_model.CpModel()
    cc = _Copies(d)
    arc: dict[tuple[int, int, int], list[tuple[int, int, cp_model.IntVar]]] = {}
    succ: list[dict[int, list[tuple[int, cp_model.IntVar]]]] = []
    loiter: dict[tuple[int, int], cp_model.IntVar] = {}
    per_agent = []
    for k in d.agents:
        circuit = _Circuit()
        define_arc_variables(m, d, cc, k, circuit, arc)
        define_circuit_constraints(m, d, cc, k, circuit)
        define_loiter_variables(m, d, cc, k, circuit, loiter)
        time_k = sum(circuit.time_terms)
        define_endurance_constraint(m, d, k, time_k)
        per_agent.append(time_k if objective == "time" else sum(circuit.cost_terms))
        succ.append(circuit.succ)
    define_coverage_constraints(m, d, arc)
    define_area_constraints(m, d, loiter)
    obj = define_objective(m, d, per_agent)
    return CpsatModel(m, arc, succ, loiter, obj, cc.u, cc.closing)


def define_arc_variables(
    m: cp_model.CpModel,
    d: RoutingData,
    cc: _Copies,
    k: int,
    circuit: _Circuit,
    arc: dict[tuple[int, int, int], list[tuple[int, int, cp_model.IntVar]]],
) -> None:
    """Agent k's copy-arc literals x[(i, a), (j, b), k] for every arc (i, j) of the model, with
    Σ_{a, b} x ≤ 1 (an arc is flown at most once per direction); the arc's rounded-up time and
    rounded cost per literal go to the agent's terms. The final return to the launch node
    enters D when s_k = t_k."""
    u, s = cc.u, d.start(k)
    for i, j in d.arcs:
        heads = [j * u + b for b in range(u) if not (j == s and b == 0)]
        if not d.path(k) and j == s:
            heads.append(cc.closing)  # the final return to the source
        lits = []
        for a in range(u):
            for h in heads:
                lit = m.new_bool_var(f"x[{cc.name(i * u + a)},{cc.name(h)},{k}]")
                circuit.add(i * u + a, h, lit)
                lits.append((i * u + a, h, lit))
        arc[i, j, k] = lits
        x = sum(lit for _, _, lit in lits)
        m.add(x <= 1)
        circuit.time_terms.append(math.ceil(d.time[i, j, k] * SCALE - 1e-9) * x)
        circuit.cost_terms.append(round(d.cost[i, j, k] * SCALE) * x)


def define_circuit_constraints(
    m: cp_model.CpModel, d: RoutingData, cc: _Copies, k: int, circuit: _Circuit
) -> None:
    """Agent k's circuit (s_k, 0) → … → t_k → D → (s_k, 0): the landing arcs into D (or, when
    s_k = t_k, (s_k, 0) → D for staying on the ground), D → (s_k, 0) fixed, a self-loop
    skip[c] on every copy off the circuit with copy a + 1 used only after copy a, and
    ``add_circuit``."""
    u, s, t = cc.u, d.start(k), d.end(k)
    if s == t:
        circuit.add(s * u, cc.closing, m.new_bool_var(f"stay[{k}]"))
    else:
        for a in range(u):
            circuit.add(t * u + a, cc.closing, m.new_bool_var(f"land[{cc.name(t * u + a)},{k}]"))
    back = m.new_bool_var(f"x[D,{cc.name(s * u)},{k}]")
    m.add(back == 1)
    circuit.add(cc.closing, s * u, back)
    for i in range(d.n):
        for a in range(u):
            if i == s and a == 0:
                continue
            lit = m.new_bool_var(f"skip[{cc.name(i * u + a)},{k}]")
            circuit.skip[i * u + a] = lit
            circuit.add(i * u + a, i * u + a, lit)
        for a in range(u - 1):
            if (i * u + a) in circuit.skip:
                m.add_implication(circuit.skip[i * u + a], circuit.skip[i * u + a + 1])
    m.add_circuit(circuit.arcs)


def define_loiter_variables(
    m: cp_model.CpModel,
    d: RoutingData,
    cc: _Copies,
    k: int,
    circuit: _Circuit,
    loiter: dict[tuple[int, int], cp_model.IntVar],
) -> None:
    """z[v, k] = 1 when agent k loiters at area v, which needs its first copy on the circuit
    (z[v, k] ⇒ ¬skip[(v, 0)]); its airborne loiter, rounded up, goes to the agent's time. No
    z[v, k] where agent k lacks the sensor v requires."""
    airborne = d.airborne(k)
    for v, _ in d.areas:
        if not d.may_loiter(v, k):
            continue
        z = m.new_bool_var(f"z[{d.ids[v]},{k}]")
        loiter[v, k] = z
        if v * cc.u in circuit.skip:
            m.add_implication(z, circuit.skip[v * cc.u].Not())
        circuit.time_terms.append(math.ceil(airborne[v] * SCALE - 1e-9) * z)


def define_endurance_constraint(m: cp_model.CpModel, d: RoutingData, k: int, time_k: Any) -> None:
    """Agent k's airborne time within its endurance, in the model's units."""
    m.add(time_k <= math.floor(d.endurance[k] * SCALE + 1e-9))


def define_coverage_constraints(
    m: cp_model.CpModel,
    d: RoutingData,
    arc: dict[tuple[int, int, int], list[tuple[int, int, cp_model.IntVar]]],
) -> None:
    """Every reference edge of p_r is flown, in either direction, by some agent whose pass
    counts (one carrying the reference's sensor)."""
    for a_, b_ in d.reference_edges:
        covering: list[cp_model.IntVar] = [
            lit
            for k in d.agents
            if d.covers(k)
            for e in ((a_, b_), (b_, a_))
            for _, _, lit in arc.get((e[0], e[1], k), [])
        ]
        m.add_bool_or(covering)


def define_area_constraints(
    m: cp_model.CpModel, d: RoutingData, loiter: dict[tuple[int, int], cp_model.IntVar]
) -> None:
    """Every area of interest is loitered at by exactly one agent (of those carrying its
    sensor)."""
    for v, _ in d.areas:
        m.add_exactly_one(loiter[v, k] for k in d.agents if (v, k) in loiter)


def define_objective(m: cp_model.CpModel, d: RoutingData, per_agent: list[Any]) -> cp_model.IntVar:
    """min w, w = max_k value[k] (``add_max_equality``); identical agents ordered by value,
    largest first."""
    bound = (
        sum(abs(round(c * SCALE)) for c in d.cost.values())
        + sum(math.ceil(x * SCALE) for x in d.time.values())
        + sum(math.ceil(t_v * SCALE) for _, t_v in d.areas)
        + 1
    )
    values: list[cp_model.IntVar] = []
    for k in d.agents:
        value_k = m.new_int_var(-bound, bound, f"value[{k}]")
        m.add(value_k == per_agent[k])
        values.append(value_k)
    if d.identical_agents:
        # the value order, not the MILP's area fixings (symmetry_scheme): CP-SAT proves the
        # routing optima faster with it
        for before, after in itertools.pairwise(values):
            m.add(before >= after)
    obj = m.new_int_var(-bound, bound, "objective")
    m.add_max_equality(obj, values)
    m.minimize(obj)
    return obj


__all__ = [
    "SCALE",
    "CpsatModel",
    "build_cpsat_model",
    "define_arc_variables",
    "define_area_constraints",
    "define_circuit_constraints",
    "define_coverage_constraints",
    "define_endurance_constraint",
    "define_loiter_variables",
    "define_objective",
]
