"""Benchmark of the exact methods at the sizes users bring (issue: exact methods that scale).

One process, one machine, the rows in this order (each written to the output as it finishes;
``--resume`` skips the rows already there):

1. ``tsp``: one agent, random uniform Euclidean instances posed as Problem 1
   (:func:`feint.core.instances.euclidean_instance`) with 50, 100 and 150 points: the textbook DFJ
   loop on highspy (``dfj.py``) beside ``feint plan --method milp`` with each formulation,
   :data:`TSP_LIMIT` s (target: proven, wall ≤ 2× DFJ);
2. ``minmax``: 50 points, N = 2, 3, 5, 7, min–max time, 20 s: OR-Tools routing alone (global
   span, guided local search, 20 s) beside ``milp`` and ``cpsat`` (targets: within 1 % of
   OR-Tools, and proven when the farthest-element bound is tight — the ``far`` rows, one
   point far out);
3. ``scenarios``: charles-river N = 2 ``time`` and ``cost`` (target: proven in ≤ 10 s; 60 s
   limit), urban-sample N = 2 ``cost`` (120 s), and both scenarios at N = 3, 5, 10 ``cost``
   (60 s): ``milp`` and ``cpsat`` (:data:`CPSAT_LIMIT` s).

Usage: ``python benchmarks/bench_scale.py [--parts tsp,minmax,scenarios] [--resume]
[--out FILE]``; ``--table`` prints the output's rows as Markdown.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

from dfj import dfj_tour

from feint.core.graph import build_graph
from feint.core.instances import euclidean_instance
from feint.core.scenario import Scenario, load_scenario
from feint.evaluation.check import check_plan
from feint.planning.exact import incumbent
from feint.planning.exact.cpsat import solve_cpsat
from feint.planning.exact.milp import solve_milp
from feint.planning.exact.models.routing import routing_data
from feint.planning.exact.walks import Routes, routes_to_plan
from feint.planning.finish import plan_value

OUT = Path(__file__).parent / "results" / "scale.json"
#: Seconds for feint on a ``tsp`` row (the DFJ loop runs to the end).
TSP_LIMIT = 240.0
#: Seconds for CP-SAT on a ``scenarios`` row.
CPSAT_LIMIT = 30.0


def feint_row(method: str, sc: Scenario, objective: str, limit: float | None, **kw: Any) -> dict:
    t0 = time.perf_counter()
    solve = solve_cpsat if method == "cpsat" else solve_milp
    res = solve(sc, objective=objective, time_limit=limit, **kw)  # type: ignore[arg-type]
    wall = time.perf_counter() - t0
    s = res.solver
    return {
        "status": str(res.status),
        "value": s.get("objective"),
        "bound": s.get("bound"),
        "gap": s.get("gap"),
        "wall_s": wall,
        "floor": s.get("floor"),
        "start_s": s.get("start_s"),
        "incumbent": s.get("incumbent"),
        "warm_start": s.get("warm_start"),
        "valid": bool(res.plan is not None and check_plan(sc, res.plan).valid),
    }


def ortools_row(sc: Scenario, limit: float) -> dict:
    """OR-Tools routing alone: the model of :mod:`feint.planning.exact.incumbent`, guided local
    search for the whole limit (no floor, no stall rule)."""
    t0 = time.perf_counter()
    g = build_graph(sc)
    d = routing_data(sc, g)
    sp = incumbent.ShortestPaths.of(d, g)
    seqs = incumbent.route_elements(sc, d, sp, "time", limit, stall=math.inf)
    wall = time.perf_counter() - t0
    if seqs is None:
        return {"status": "not_found", "wall_s": wall}
    walks = [incumbent.walk_of(d, sp, s, k) for k, s in enumerate(seqs)]
    loiters = [{e.area for e in s if e.area is not None} for s in seqs]
    plan = routes_to_plan(sc, g, Routes.connected(walks, loiters), "ortools")
    return {"status": "feasible", "value": plan_value(sc, plan, g, "time"), "wall_s": wall}


def rows() -> list[tuple[str, dict, Any]]:
    """(part, key, thunk) of every row, in order."""
    out: list[tuple[str, dict, Any]] = []
    for n in (50, 100, 150):
        sc = euclidean_instance(n, seed=1)
        xy = np.array([sc.nodes[f"c{i}"] for i in range(n)])
        out.append(("tsp", {"n": n, "method": "dfj"}, lambda xy=xy: _dfj(xy)))
        for form in ("directed", "undirected"):
            out.append(
                (
                    "tsp",
                    {"n": n, "method": f"milp-{form}"},
                    lambda sc=sc, form=form: feint_row(
                        "milp", sc, "time", TSP_LIMIT, formulation=form
                    ),
                )
            )
    for far in (False, True):
        for agents in (2, 3, 5, 7):
            sc = euclidean_instance(50, agents=agents, seed=1, far=far)
            key = {"n": 50, "agents": agents, "far": far}
            out.append(("minmax", {**key, "method": "ortools"}, lambda sc=sc: ortools_row(sc, 20)))
            for method in ("milp", "cpsat"):
                out.append(
                    (
                        "minmax",
                        {**key, "method": method},
                        lambda sc=sc, method=method: feint_row(method, sc, "time", 20),
                    )
                )
    cases = [("charles-river", 2, "time", 60), ("charles-river", 2, "cost", 60)]
    cases += [("urban-sample", 2, "cost", 120)]
    cases += [
        (name, n, "cost", 60) for n in (3, 5, 10) for name in ("charles-river", "urban-sample")
    ]
    for name, agents, objective, limit in cases:
        sc = load_scenario(name).with_agent_count(agents)
        key = {"scenario": name, "agents": agents, "objective": objective, "limit": limit}
        for method in ("milp", "cpsat"):
            out.append(
                (
                    "scenarios",
                    {**key, "method": method},
                    lambda sc=sc, o=objective, lim=limit, m=method: feint_row(
                        m, sc, o, CPSAT_LIMIT if m == "cpsat" else lim
                    ),
                )
            )
    return out


def _dfj(xy: np.ndarray) -> dict:
    t0 = time.perf_counter()
    value, solves = dfj_tour(xy)
    return {
        "status": "optimal",
        "value": value,
        "wall_s": time.perf_counter() - t0,
        "solves": solves,
    }


def fmt(x: Any, spec: str = ".2f") -> str:
    return "–" if x is None else format(x, spec)


def table(done: list[dict]) -> str:
    """The rows as Markdown, one table per part."""
    out = []
    tsp = [r for r in done if r["part"] == "tsp"]
    if tsp:
        out += ["| points | method | status | tour | wall s | × DFJ |", "|---|---|---|---|---|---|"]
        base = {r["n"]: r["wall_s"] for r in tsp if r["method"] == "dfj"}
        for r in tsp:
            ratio = r["wall_s"] / base[r["n"]] if r["n"] in base else None
            out.append(
                f"| {r['n']} | {r['method']} | {r['status']} | {fmt(r.get('value'))} "
                f"| {fmt(r['wall_s'], '.1f')} | {fmt(ratio, '.1f')} |"
            )
        out.append("")
    order = {"ortools": 0, "milp": 1, "cpsat": 2}
    mm = sorted(
        (r for r in done if r["part"] == "minmax"),
        key=lambda r: (r["far"], r["agents"], order[r["method"]]),
    )
    if mm:
        out += [
            "| N | far | method | status | value | bound | floor | vs OR-Tools | wall s |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        best = {(r["agents"], r["far"]): r.get("value") for r in mm if r["method"] == "ortools"}
        for r in mm:
            ref = best.get((r["agents"], r["far"]))
            rel = r["value"] / ref - 1 if ref and r.get("value") is not None else None
            out.append(
                f"| {r['agents']} | {'yes' if r['far'] else 'no'} | {r['method']} | {r['status']} "
                f"| {fmt(r.get('value'))} | {fmt(r.get('bound'))} | {fmt(r.get('floor'))} "
                f"| {fmt(None if rel is None else 100 * rel, '+.2f')} % "
                f"| {fmt(r['wall_s'], '.1f')} |"
            )
        out.append("")
    sc = [r for r in done if r["part"] == "scenarios"]
    if sc:
        out += [
            "| scenario | N | objective | method | status | value | bound | gap | wall s "
            "| plan from |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        for r in sc:
            out.append(
                f"| {r['scenario']} | {r['agents']} | {r['objective']} | {r['method']} "
                f"| {r['status']} | {fmt(r.get('value'))} | {fmt(r.get('bound'))} "
                f"| {fmt(r.get('gap'), '.2e')} | {fmt(r['wall_s'], '.1f')} "
                f"| {r.get('incumbent') or '–'} |"
            )
    return "\n".join(out)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--parts", default="tsp,minmax,scenarios")
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--table", action="store_true", help="print the output's tables and stop")
    ap.add_argument("--out", type=Path, default=OUT)
    a = ap.parse_args()
    if a.table:
        print(table(json.loads(a.out.read_text())))
        return
    parts = set(a.parts.split(","))
    done: list[dict] = json.loads(a.out.read_text()) if a.resume and a.out.exists() else []
    seen = [{k: v for k, v in r.items() if k in r["key_fields"]} for r in done]
    for part, key, thunk in rows():
        if part not in parts or {"part": part, **key} in seen:
            continue
        row = {"part": part, **key, **thunk(), "key_fields": ["part", *key]}
        done.append(row)
        a.out.parent.mkdir(parents=True, exist_ok=True)
        tmp = a.out.with_suffix(".tmp")
        tmp.write_text(json.dumps(done, indent=1))
        tmp.replace(a.out)
        print(json.dumps({k: v for k, v in row.items() if k != "key_fields"}), flush=True)


if __name__ == "__main__":
    main()
