"""The CP-SAT counterpart of Problems 1 and 2 (thesis §2.2), declared in the order of the
OR-Tools samples: data, variables, constraints, objective.

One ``add_circuit`` per agent over the nodes plus a closing node D: the circuit runs
s → … → t → D → s (when s = t, arcs into s are redirected to D and s → D means "stays on the
ground"). A node off the circuit carries a self-loop, so each agent visits a node at most once —
the same routes as the MILP (:mod:`feint.models.routing`). Times and costs are integers in units
of 1/SCALE s; times are rounded up so that an integer-feasible route is feasible in floats.
Min–max through ``add_max_equality``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ortools.sat.python import cp_model

from feint.models.routing import Objective, RoutingData

SCALE = 1000


@dataclass
class CpsatModel:
    model: cp_model.CpModel
    arc: dict[tuple[int, int, int], cp_model.IntVar]  # (i, j, k) -> literal; j == n is D
    loiter: dict[tuple[int, int], cp_model.IntVar]  # (v, k)
    time: list[cp_model.LinearExpr]
    cost: list[cp_model.LinearExpr]
    objective: cp_model.IntVar
    closing: int


def build_cpsat_model(d: RoutingData, objective: Objective = "cost") -> CpsatModel:
    """Declare the CP-SAT model of Problem 1 (``time``) or Problem 2 (``cost``)."""
    m = cp_model.CpModel()
    n = d.n
    D = n
    s, t = d.source, d.target
    loops = s == t

    # variables: arc literals per agent, self-loops, loiter assignment
    arc: dict[tuple[int, int, int], cp_model.IntVar] = {}
    loiter: dict[tuple[int, int], cp_model.IntVar] = {}
    times: list[cp_model.LinearExpr] = []
    costs: list[cp_model.LinearExpr] = []
    for k in d.agents:
        circuit: list[tuple[int, int, cp_model.IntVar]] = []
        t_terms: list[cp_model.LinearExpr] = []
        c_terms: list[cp_model.LinearExpr] = []
        for i, j in d.arcs:
            if not loops and (j == s or i == t):
                continue  # nothing flies into the source or out of the target
            head = D if (loops and j == s) else j
            lit = m.new_bool_var(f"x[{d.ids[i]},{'D' if head == D else d.ids[j]},{k}]")
            arc[i, head, k] = lit
            circuit.append((i, head, lit))
            t_terms.append(math.ceil(d.time[i, j, k] * SCALE - 1e-9) * lit)
            c_terms.append(round(d.cost[i, j, k] * SCALE) * lit)
        if loops:
            stay = m.new_bool_var(f"x[{d.ids[s]},D,{k}]")
            arc[s, D, k] = stay
            circuit.append((s, D, stay))
        else:
            close_t = m.new_bool_var(f"x[{d.ids[t]},D,{k}]")
            m.add(close_t == 1)
            arc[t, D, k] = close_t
            circuit.append((t, D, close_t))
        back = m.new_bool_var(f"x[D,{d.ids[s]},{k}]")
        m.add(back == 1)
        circuit.append((D, s, back))
        for i in range(n):
            if i in (s, t):
                continue
            skip = m.new_bool_var(f"skip[{d.ids[i]},{k}]")
            arc[i, i, k] = skip
            circuit.append((i, i, skip))
        m.add_circuit(circuit)
        for v, t_v in d.areas:
            z = m.new_bool_var(f"z[{d.ids[v]},{k}]")
            loiter[v, k] = z
            if (v, v, k) in arc:
                m.add_implication(z, arc[v, v, k].Not())
            t_terms.append(math.ceil(t_v * SCALE - 1e-9) * z)
        times.append(sum(t_terms))
        costs.append(sum(c_terms))

    # constraints: coverage of p_r per edge, areas assigned once, endurance
    for u, v in d.reference_edges:
        lits = []
        for k in d.agents:
            for a, b in ((u, v), (v, u)):
                head = D if (loops and b == s) else b
                if (a, head, k) in arc and head != a:
                    lits.append(arc[a, head, k])
        m.add_bool_or(lits)
    for v, _ in d.areas:
        m.add_exactly_one(loiter[v, k] for k in d.agents)
    for k in d.agents:
        m.add(times[k] <= math.floor(d.endurance[k] * SCALE + 1e-9))

    # objective: min–max, identical agents ordered
    value = times if objective == "time" else costs
    lo = -sum(abs(round(c * SCALE)) for c in d.cost.values()) - 1
    hi = sum(math.ceil(abs(x) * SCALE) for x in d.time.values()) + sum(
        math.ceil(t_v * SCALE) for _, t_v in d.areas
    ) + sum(abs(round(c * SCALE)) for c in d.cost.values()) + 1
    per_agent = []
    for k in d.agents:
        e = m.new_int_var(lo, hi, f"value[{k}]")
        m.add(e == value[k])
        per_agent.append(e)
    if d.identical_agents:
        for a, b in zip(per_agent, per_agent[1:]):
            m.add(a >= b)
    obj = m.new_int_var(lo, hi, "objective")
    m.add_max_equality(obj, per_agent)
    m.minimize(obj)
    return CpsatModel(m, arc, loiter, times, costs, obj, D)
