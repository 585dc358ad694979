"""The CP-SAT counterpart of Problems 1 and 2 (thesis §2.2), declared in the order of the
OR-Tools samples: data, variables, constraints, objective.

One ``add_circuit`` per agent over U copies of every node (U = ``max_visits``, so an agent may pass
a node up to U times, as in the MILP of :mod:`feint.planning.exact.models.routing`) plus a closing
node D: the circuit runs (s, 0) → … → t → D → (s, 0); when s = t, the final return to s enters D and
(s, 0) → D means "stays on the ground". A copy off the circuit carries a self-loop; copy a + 1 is
used only after copy a. An arc is flown at most once per direction (the sum of its copy literals is
at most 1). Times and costs are integers in units of 1/SCALE s; times are rounded up so that an
integer-feasible route is feasible in floats. Min–max through ``add_max_equality``.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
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
        """Agent k's walk, read along its circuit from (s, 0) to D."""
        u = self.copies
        here = d.source * u
        walk = [d.source]
        while True:
            nxt = next(h for h, lit in self.succ[k].get(here, []) if solver.value(lit))
            if nxt == self.closing:
                if d.source == d.target and len(walk) > 1:
                    walk.append(d.source)
                return walk
            walk.append(nxt // u)
            here = nxt


def build_cpsat_model(d: RoutingData, objective: Objective = "cost") -> CpsatModel:
    """Declare the CP-SAT model of Problem 1 (``time``) or Problem 2 (``cost``)."""
    m = cp_model.CpModel()
    u = d.max_visits
    n = d.n
    D = n * u
    s, t = d.source, d.target
    loops = s == t

    def name(c: int) -> str:
        return "D" if c == D else f"{d.ids[c // u]}#{c % u}"

    # variables: copy-arc literals, self-loops, loiter assignment
    arc: dict[tuple[int, int, int], list[tuple[int, int, cp_model.IntVar]]] = {}
    succ: list[dict[int, list[tuple[int, cp_model.IntVar]]]] = []
    loiter: dict[tuple[int, int], cp_model.IntVar] = {}
    per_agent = []
    for k in d.agents:
        circuit: list[tuple[int, int, cp_model.IntVar]] = []
        nxt: dict[int, list[tuple[int, cp_model.IntVar]]] = {}

        def add(tail: int, head: int, lit: cp_model.IntVar) -> None:
            circuit.append((tail, head, lit))  # noqa: B023 - used within this iteration
            nxt.setdefault(tail, []).append((head, lit))  # noqa: B023

        t_terms: list[Any] = []
        c_terms: list[Any] = []
        for i, j in d.arcs:
            heads = [j * u + b for b in range(u) if not (j == s and b == 0)]
            if loops and j == s:
                heads.append(D)  # the final return to the source
            lits = []
            for a in range(u):
                for h in heads:
                    lit = m.new_bool_var(f"x[{name(i * u + a)},{name(h)},{k}]")
                    add(i * u + a, h, lit)
                    lits.append((i * u + a, h, lit))
            arc[i, j, k] = lits
            x = sum(lit for _, _, lit in lits)
            m.add(x <= 1)
            t_terms.append(math.ceil(d.time[i, j, k] * SCALE - 1e-9) * x)
            c_terms.append(round(d.cost[i, j, k] * SCALE) * x)
        if loops:
            add(s * u, D, m.new_bool_var(f"stay[{k}]"))
        else:
            for a in range(u):
                add(t * u + a, D, m.new_bool_var(f"land[{name(t * u + a)},{k}]"))
        back = m.new_bool_var(f"x[D,{name(s * u)},{k}]")
        m.add(back == 1)
        add(D, s * u, back)
        skip: dict[int, cp_model.IntVar] = {}
        for i in range(n):
            for a in range(u):
                if i == s and a == 0:
                    continue
                lit = m.new_bool_var(f"skip[{name(i * u + a)},{k}]")
                skip[i * u + a] = lit
                add(i * u + a, i * u + a, lit)
            for a in range(u - 1):
                if (i * u + a) in skip:
                    m.add_implication(skip[i * u + a], skip[i * u + a + 1])
        m.add_circuit(circuit)
        for v, _ in d.areas:
            z = m.new_bool_var(f"z[{d.ids[v]},{k}]")
            loiter[v, k] = z
            if v * u in skip:
                m.add_implication(z, skip[v * u].Not())
            t_terms.append(math.ceil(d.airborne_loiter[v] * SCALE - 1e-9) * z)
        time_k = sum(t_terms)
        m.add(time_k <= math.floor(d.endurance[k] * SCALE + 1e-9))
        per_agent.append(time_k if objective == "time" else sum(c_terms))
        succ.append(nxt)

    # constraints: coverage of p_r per edge, areas assigned once
    for a_, b_ in d.reference_edges:
        covering: list[cp_model.IntVar] = [
            lit
            for k in d.agents
            for e in ((a_, b_), (b_, a_))
            for _, _, lit in arc.get((e[0], e[1], k), [])
        ]
        m.add_bool_or(covering)
    for v, _ in d.areas:
        m.add_exactly_one(loiter[v, k] for k in d.agents)

    # objective: min–max, identical agents ordered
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
    return CpsatModel(m, arc, succ, loiter, obj, u, D)
