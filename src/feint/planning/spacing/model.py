"""Model 2.3, generalised (thesis §2.4): launch delays that restore temporal spacing.

Data: N agents; conflicts c = (a, b, dmin_c, dmax_c), one per pair of path pieces that share a
point, where [dmin_c, dmax_c] is the range of t_a − t_b over the shared set at zero delay
(:func:`feint._kernels.spacing.shared_offsets`: crossings, overlaps and waits, not only common
nodes). Variables: delay d_k ≥ 0 of agent k's launch, an ordering binary m_c per conflict and
the largest delay D. Delaying shifts the whole range by d_a − d_b, so ΔT holds when

    d_a − d_b + dmin_c ≥  ΔT − M (1 − m_c)      (a passes after b)
    d_a − d_b + dmax_c ≤ −ΔT + M m_c            (a passes before b)

with M = H + ΔT + max_c max(|dmin_c|, |dmax_c|), H = Σ_k airborne_k + N ΔT a delay bound that
is always enough (launch each agent ΔT after the previous one lands), instead of the thesis's
M = 10,000. Objective: min D + ε Σ_k d_k (the small second term keeps the other delays minimal).
"""

from __future__ import annotations

from collections.abc import Sequence

import pyomo.environ as pyo

Conflict = tuple[int, int, float, float]


def spacing_horizon(airborne: Sequence[float], spacing: float) -> float:
    """H: launching every agent ``spacing`` after the previous one landed separates them all."""
    return float(sum(airborne) + len(airborne) * spacing)


def build_spacing_model(
    n_agents: int, spacing: float, horizon: float, big_m: float
) -> pyo.ConcreteModel:
    """The delay variables and objective; conflicts are added with :func:`add_conflict`."""
    m = pyo.ConcreteModel(name="model-2.3")
    m.K = pyo.RangeSet(0, n_agents - 1)
    m.d = pyo.Var(m.K, domain=pyo.NonNegativeReals, bounds=(0.0, horizon))
    m.D = pyo.Var(domain=pyo.NonNegativeReals)
    m.max_delay = pyo.Constraint(m.K, rule=lambda m, k: m.d[k] <= m.D)
    eps = 1e-3 / max(1, n_agents)
    m.objective = pyo.Objective(expr=m.D + eps * sum(m.d[k] for k in m.K), sense=pyo.minimize)
    m.order = pyo.VarList(domain=pyo.Binary)
    m.conflicts = pyo.ConstraintList()
    m.spacing = spacing
    m.big_m = big_m
    return m


def add_conflict(m: pyo.ConcreteModel, conflict: Conflict) -> None:
    """The disjunction of one conflict, with its ordering binary."""
    a, b, dmin, dmax = conflict
    order = m.order.add()
    delta = m.d[a] - m.d[b]
    m.conflicts.add(delta + dmin >= m.spacing - m.big_m * (1 - order))
    m.conflicts.add(delta + dmax <= -m.spacing + m.big_m * order)
