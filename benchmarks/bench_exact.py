"""Benchmark of the exact methods (issue: Problems 1 and 2, lazy cuts, Model 2.3, Fig 2-18).

One run, the same machine and instances for every backend:

1. charles-river, N = 2, objectives ``time`` and ``cost``: HiGHS ``cuts``, HiGHS ``flow``,
   CP-SAT — status, objective, bound, gap, wall time (target: proven optimal in <= 10 s);
2. charles-river and urban-sample, N = 3, 5, 10, a 60 s limit each: the same columns.

Usage: ``python benchmarks/bench_exact.py [--limit SEC] [--objectives time,cost]
[--scale 3,5,10] [--scale-objectives cost] [--backends cuts,flow,cpsat] [--out FILE]``;
a backend ``cuts+sum`` or ``flow+sum`` runs HiGHS with ``--sum-bound``, and ``+warm``
(``cuts+warm``, ``cpsat+warm``) adds ``--warm-start``. Writes
``benchmarks/results/exact.json`` as it goes (a finished run is never lost) and prints a
Markdown table.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

from feint.core.result import SolveResult
from feint.core.scenario import load_scenario
from feint.planning.exact.cpsat import solve_cpsat
from feint.planning.exact.milp import solve_milp

OUT = Path(__file__).parent / "results" / "exact.json"


def run(backend: str, scenario: str, n: int, objective: str, limit: float) -> dict[str, Any]:
    sc = load_scenario(scenario).with_agent_count(n)
    t0 = time.perf_counter()
    res: SolveResult
    base, *extras = backend.split("+")
    warm = "warm" in extras
    if base == "cpsat":
        res = solve_cpsat(
            sc, objective=objective, time_limit=limit, warm_start="randomized" if warm else "none"
        )  # type: ignore[arg-type]
    else:
        res = solve_milp(
            sc,
            objective=objective,  # type: ignore[arg-type]
            subtours=base,  # type: ignore[arg-type]
            time_limit=limit,
            sum_bound="sum" in extras,
            warm_start="randomized" if warm else "none",
        )
    wall = time.perf_counter() - t0
    s = res.solver
    return {
        "scenario": scenario,
        "agents": n,
        "objective": objective,
        "backend": backend,
        "status": str(res.status),
        "value": s.get("objective"),
        "bound": s.get("bound"),
        "gap": s.get("gap"),
        "wall_s": wall,
        "cut_rounds": s.get("cut_rounds"),
        "cuts_added": s.get("cuts_added"),
        "sum_bound": s.get("sum_bound"),
        "sum_wall_s": (s.get("sum_phase") or {}).get("wall_s"),
        "warm_start": s.get("warm_start"),
        "incumbent": s.get("incumbent"),
        "valid": bool(res.plan is not None and res.plan.feasible),
    }


def fmt(x: Any, spec: str = ".2f") -> str:
    return "–" if x is None else format(x, spec)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--limit", type=float, default=60.0)
    ap.add_argument("--objectives", default="time,cost", help="of part 1 ('' to skip)")
    ap.add_argument("--scale", default="3,5,10", help="agent counts of part 2 ('' to skip)")
    ap.add_argument("--scale-objectives", default="cost", help="objectives of part 2")
    ap.add_argument(
        "--backends", default="cuts,flow,cpsat", help="also cuts+sum, cuts+warm, cpsat+warm"
    )
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args()
    objectives = [o for o in args.objectives.split(",") if o]  # "" skips part 1
    rows: list[dict[str, Any]] = []
    args.out.parent.mkdir(exist_ok=True)
    plan = [("charles-river", 2, o) for o in objectives]
    for n in [int(x) for x in args.scale.split(",") if x]:
        plan += [
            (s, n, o)
            for s in ("charles-river", "urban-sample")
            for o in args.scale_objectives.split(",")
        ]
    for scenario, n, objective in plan:
        for backend in args.backends.split(","):
            row = run(backend, scenario, n, objective, args.limit)
            rows.append(row)
            args.out.write_text(json.dumps(rows, indent=2) + "\n")
            print(json.dumps(row), flush=True)
    print("\n| scenario | N | objective | backend | status | objective | bound | gap | wall s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['scenario']} | {r['agents']} | {r['objective']} | {r['backend']} | "
            f"{r['status']} | {fmt(r['value'])} | {fmt(r['bound'])} | {fmt(r['gap'], '.2e')} | "
            f"{r['wall_s']:.1f} |"
        )


if __name__ == "__main__":
    main()
