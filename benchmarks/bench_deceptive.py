"""Benchmark of the generators side by side: which one reaches plans that fly every route with
uninformative order and timing, in the same budget.

For urban-sample and charles-river, ``--seeds`` seeds, ``--seconds`` of search on all cores:

* ``thesis``: Algorithm 3.1 scored by eq. 3.1 as the thesis wrote it (p_n = 0.6);
* ``thesis p_n=1``: the same with every deception route selected;
* ``anneal``: the deceptive planner (the default), at 5,000 / 20,000 / 80,000 moves per run,
  and without its worst-route term (W_MAX = 0).

Per option: share of runs with a plan, share whose plan flies every route, eq. 3.1 over the
flown routes (mean), the worst route's |ρ_r| (mean), and the coverage observer's ambush
success (1 / routes fully flown when the reference is among them).

Usage: ``python benchmarks/bench_deceptive.py [--seconds 10] [--seeds 3]``; writes
``benchmarks/results/deceptive.json`` and prints a Markdown table.
"""

from __future__ import annotations

import argparse
import json
import statistics
from dataclasses import replace
from pathlib import Path
from typing import Any

import feint.planning.randomized.anneal as deceptive
from feint.core.graph import build_graph
from feint.core.scenario import Scenario, load_scenario
from feint.evaluation.check import check_plan
from feint.planning.methods import plan

OUT = Path(__file__).resolve().parent / "results" / "deceptive.json"


def _with_pn(sc: Scenario, p_n: float) -> Scenario:
    return replace(sc, randomized=replace(sc.randomized, deception_probability=p_n))


def measure(sc: Scenario, score: str, seconds: float, seed: int, moves: int) -> dict[str, Any]:
    graph = build_graph(sc)
    if score == "thesis":
        res = plan(sc, "randomized", graph=graph, score=score, time_limit=seconds, seed=seed)
    else:
        res = deceptive.solve_deceptive(sc, graph=graph, time_limit=seconds, seed=seed, moves=moves)
    row: dict[str, Any] = {"found": res.plan is not None}
    if res.plan is None:
        return row
    assert check_plan(sc, res.plan, graph).valid
    unflown = deceptive.unflown_routes(res.plan)
    rho = res.plan.metrics["route_correlation"]
    flown = len(sc.routes()) - len(unflown)
    row.update(
        every_route=not unflown,
        correlation=res.plan.metrics["correlation"],
        worst_rho=max((abs(v) for v in rho.values()), default=1.0),
        coverage_success=0.0 if "reference" in unflown else 1.0 / flown,
    )
    return row


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--seeds", type=int, default=3)
    args = ap.parse_args()
    options: list[tuple[str, str, float | None, int, float]] = [
        ("thesis (p_n = 0.6)", "thesis", None, deceptive.MOVES, deceptive.W_MAX),
        ("thesis, p_n = 1", "thesis", 1.0, deceptive.MOVES, deceptive.W_MAX),
        ("anneal, 5,000 moves", "disclosure", None, 5_000, deceptive.W_MAX),
        ("anneal, 20,000 moves (default)", "disclosure", None, 20_000, deceptive.W_MAX),
        ("anneal, 80,000 moves", "disclosure", None, 80_000, deceptive.W_MAX),
        ("anneal, no worst-route term", "disclosure", None, 20_000, 0.0),
    ]
    default_wmax = deceptive.W_MAX
    table = []
    for name in ("urban-sample", "charles-river"):
        base = load_scenario(name)
        for label, score, p_n, moves, w_max in options:
            sc = base if p_n is None else _with_pn(base, p_n)
            deceptive.W_MAX = w_max  # read by each run
            rows = [
                measure(sc, score, args.seconds, seed, moves) for seed in range(1, args.seeds + 1)
            ]
            found = [r for r in rows if r["found"]]

            def mean(key: str, rows: list[dict[str, Any]] = found) -> float | None:
                return statistics.fmean(r[key] for r in rows) if rows else None

            table.append(
                {
                    "scenario": name,
                    "option": label,
                    "plans": len(rows),
                    "found": len(found) / len(rows),
                    "every_route": sum(r.get("every_route", False) for r in rows) / len(rows),
                    "correlation": mean("correlation"),
                    "worst_rho": mean("worst_rho"),
                    "coverage_success": mean("coverage_success"),
                    "chance": 1 / len(sc.routes()),
                }
            )
            print(table[-1], flush=True)
    deceptive.W_MAX = default_wmax
    OUT.parent.mkdir(exist_ok=True)
    OUT.write_text(json.dumps({"seconds": args.seconds, "rows": table}, indent=1))
    cols = ["scenario", "option", "found", "every_route", "correlation", "worst_rho",
            "coverage_success", "chance"]  # fmt: skip
    print("| " + " | ".join(cols) + " |\n|" + "---|" * len(cols))
    for r in table:
        cells = [f"{r[c]:.3g}" if isinstance(r[c], float) else str(r[c]) for c in cols]
        print("| " + " | ".join("–" if v == "None" else v for v in cells) + " |")


if __name__ == "__main__":
    main()
