"""Probe of a column formulation for Problem 2 (issue: exact methods that scale, design 2).

Dantzig–Wolfe over agent routes for identical agents. By symmetry the master LP may give
every agent the same mixture λ of routes, so it reads min Σ_r c_r λ_r subject to Σ_r λ_r = 1
and, for each reference edge and area of interest e, Σ_r a_er λ_r ≥ 1/N. It is a relaxation
of the min–max problem: average any plan's agents and the result is feasible, with a value of
at most w. Its pricing problem is one agent's route, Model 2.2 undirected with no coverage,
and a prize u_e ≤ x_e per element at the dual π_e. It runs with lazy connectivity cuts, the
MILP driver's own. At each round, z_LP + (the pricing's proven bound − α) is a Lagrangian lower
bound on the min–max optimum.

The columns start from the routing start's walks. The probe measures how long one pricing
solve takes against the time targets (10 s for charles-river N = 2 `cost`); it is not a
solver of feint's.

Usage: ``python benchmarks/probe_columns.py [SCENARIO] [N] [LIMIT_S]`` (default
charles-river 2 120); writes ``results/columns.json``.
"""

from __future__ import annotations

import itertools
import json
import math
import sys
import time
from dataclasses import replace
from pathlib import Path

import highspy
import numpy as np
import pyomo.environ as pyo
from pyomo.contrib.solver.common.results import SolutionStatus

from feint.core.graph import build_graph
from feint.core.scenario import load_scenario
from feint.planning.exact import incumbent, separation
from feint.planning.exact.cut_loops import make_solver
from feint.planning.exact.formulations import Undirected
from feint.planning.exact.models import undirected as und
from feint.planning.exact.models.routing import routing_data

OUT = Path(__file__).parent / "results" / "columns.json"


def main() -> None:
    name = sys.argv[1] if len(sys.argv) > 1 else "charles-river"
    agents = int(sys.argv[2]) if len(sys.argv) > 2 else 2
    limit = float(sys.argv[3]) if len(sys.argv) > 3 else 120.0
    t0 = time.perf_counter()
    sc = load_scenario(name).with_agent_count(agents)
    g = build_graph(sc)
    d = routing_data(sc, g)
    assert d.identical_agents, "the probe's master assumes identical agents"
    start = incumbent.routing_start(sc, g, d, "cost", 10.0)
    assert start is not None
    ref = [(min(a, b), max(a, b)) for a, b in d.reference_edges]
    areas = [v for v, _ in d.areas]

    def column(walk: list[int], held: set[int]) -> tuple[float, list[float], list[float]]:
        hops = [(a, b) for a, b in itertools.pairwise(walk) if a != b]
        flown = {(min(a, b), max(a, b)) for a, b in hops}
        cost = sum(d.cost[a, b, 0] for a, b in hops)
        return cost, [float(e in flown) for e in ref], [float(v in held) for v in areas]

    columns = [column(w, h) for w, h in zip(*start, strict=True)]

    # pricing: one agent, no coverage rows, a prize per element, its own endurance row
    d1 = replace(
        d,
        agents=(0,),
        endurance=(d.endurance[0],),
        reference_edges=(),
        areas=(),
    )
    e1 = und.EdgeData.of(d1)
    pm = und.build_undirected_model(e1, "cost")
    pm.objective.deactivate()
    if len(pm.endurance):
        pm.endurance.deactivate()
    pm.REF = pyo.RangeSet(0, len(ref) - 1)
    pm.AREA = pyo.RangeSet(0, len(areas) - 1)
    pm.u = pyo.Var(pm.REF, domain=pyo.Binary)
    pm.held = pyo.Var(pm.AREA, domain=pyo.Binary)
    xs = und.x_vars(pm, e1, 0)
    at = {a: q for q, a in enumerate(e1.edges)}
    pm.flies = pyo.Constraint(pm.REF, rule=lambda m, r: m.u[r] <= xs[at[ref[r]]])
    pm.there = pyo.Constraint(pm.AREA, rule=lambda m, q: m.held[q] <= m.y[areas[q], 0])
    loiter = sum(d.airborne(0).get(v, 0.0) * pm.held[q] for q, v in enumerate(areas))
    pm.airborne = pyo.Constraint(expr=und.airborne_time(pm, e1, 0) + loiter <= d.endurance[0])
    pm.pi = pyo.Param(pm.REF, mutable=True, initialize=0.0)
    pm.sigma = pyo.Param(pm.AREA, mutable=True, initialize=0.0)
    pm.price = pyo.Objective(
        expr=und.route_cost(pm, e1, 0)
        - sum(pm.pi[r] * pm.u[r] for r in pm.REF)
        - sum(pm.sigma[q] * pm.held[q] for q in pm.AREA)
    )
    form = Undirected(d1)
    solver = make_solver()
    solver.config.auto_updates.update_objective = True
    solver.config.auto_updates.update_parameters = True

    def price(deadline: float) -> tuple[float | None, float, tuple | None, int]:
        """(value, proven bound or -inf, (walk, areas held), MIP solves)."""
        solves = 0
        while True:
            res = solver.solve(
                pm,
                time_limit=max(0.1, deadline - time.perf_counter()),
                load_solutions=False,
                raise_exception_on_nonoptimal_result=False,
            )
            solves += 1
            bound = res.objective_bound
            if res.solution_status not in (SolutionStatus.feasible, SolutionStatus.optimal):
                return None, -math.inf, None, solves
            res.solution_loader.load_vars()
            routes = form.routes(pm)
            cuts = separation.separate_integer_undirected(pm, e1, routes)
            if not cuts or time.perf_counter() > deadline:
                held = {areas[q] for q in pm.AREA if (pm.held[q].value or 0) > 0.5}
                proven = bound if not cuts and bound is not None else -math.inf
                return float(res.incumbent_objective), proven, (list(routes.walks[0]), held), solves

    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    inf = highspy.kHighsInf
    none = np.array([], dtype=np.int32)
    h.addRow(1.0, 1.0, 0, none, np.array([]))
    for _ in ref + areas:
        h.addRow(1.0 / agents, inf, 0, none, np.array([]))

    def add(col: tuple[float, list[float], list[float]]) -> None:
        coef = np.array([1.0, *col[1], *col[2]])
        idx = np.flatnonzero(coef).astype(np.int32)
        h.addCol(col[0], 0.0, inf, len(idx), idx, coef[idx])

    for col in columns:
        add(col)
    rows: list[dict] = []
    best = -math.inf
    while time.perf_counter() - t0 < limit:
        h.run()
        z = h.getInfo().objective_function_value
        dual = h.getSolution().row_dual
        alpha = dual[0]
        for r in pm.REF:
            pm.pi[r] = max(0.0, dual[1 + r])
        for q in pm.AREA:
            pm.sigma[q] = max(0.0, dual[1 + len(ref) + q])
        tp = time.perf_counter()
        value, bound, found, solves = price(t0 + limit)
        if math.isfinite(bound):
            best = max(best, z + bound - alpha)
        row = {
            "round": len(rows) + 1,
            "master_lp": z,
            "pricing_value": value,
            "pricing_bound": bound if math.isfinite(bound) else None,
            "pricing_s": time.perf_counter() - tp,
            "pricing_solves": solves,
            "lower_bound": best if math.isfinite(best) else None,
            "wall_s": time.perf_counter() - t0,
        }
        rows.append(row)
        print(json.dumps(row), flush=True)
        if found is None or value is None or value - alpha > -1e-6:
            break
        add(column(*found))
    OUT.parent.mkdir(exist_ok=True)
    out = {
        "scenario": name,
        "agents": agents,
        "limit_s": limit,
        "start_costs": [c for c, _, _ in columns],
        "rounds": rows,
    }
    OUT.write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
