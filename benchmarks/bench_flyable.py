"""Flyable plans (issue 29, "Times that the vehicle can fly"): the default planner's plans
flown by each agent's own vehicle (``feint fly``).

For each scenario (flight-field, helsinki and urban-sample, each with its vehicle block) and each
seed 1..N, ``feint plan SCENARIO --seed S`` with a 3-s budget; the plan is flown
(:func:`feint.evaluation.fly.fly_plan`) and counted as passing when the endurance and ΔT hold on
the flown timing and tracks. Reported per scenario: the share passing (target ≥ 99 %) and the
worst |stated − flown| arrival at any waypoint of any plan (target ≤ 1 s), with the machine's
load (``os.getloadavg``) at the start and the end.

Usage: ``python benchmarks/bench_flyable.py [--seeds N] [--time-limit S] [--iterations N]
[--scenario NAME ...] [--out FILE]``; prints a Markdown table and writes
``benchmarks/results/flyable.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path
from typing import Any

from feint.core.scenario import load_scenario
from feint.evaluation.fly import fly_plan
from feint.planning.methods import plan

OUT = Path(__file__).parent / "results" / "flyable.json"
SCENARIOS = ("flight-field", "helsinki", "urban-sample")


def _one(name: str, seed: int, budget: dict[str, Any]) -> dict[str, Any]:
    sc = load_scenario(name)
    t0 = time.perf_counter()
    res = plan(sc, "randomized", seed=seed, **budget)
    row: dict[str, Any] = {
        "scenario": name,
        "seed": seed,
        "plan_s": time.perf_counter() - t0,
        "status": str(res.status),
    }
    if res.plan is None:
        return row | {"planned": False, "holds": False}
    rep = fly_plan(sc, res.plan)
    slips = [abs(s) for a in rep.agents for s in a.slips]
    return row | {
        "planned": True,
        "holds": rep.holds,
        "violations": list(rep.violations),
        "worst_slip_s": max(slips, default=0.0),
        "reached": all(a.reached for a in rep.agents),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--time-limit", type=float, default=3.0)
    ap.add_argument("--iterations", type=int, default=None, help="instead of the time limit")
    ap.add_argument("--scenario", action="append", default=None)
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args()
    budget: dict[str, Any] = (
        {"iterations": args.iterations}
        if args.iterations is not None
        else {"time_limit": args.time_limit}
    )
    load = {"start": os.getloadavg()}
    rows = []
    for name in args.scenario or SCENARIOS:
        for seed in range(1, args.seeds + 1):
            rows.append(_one(name, seed, budget))
            print(json.dumps(rows[-1]), flush=True)
    load["end"] = os.getloadavg()
    summary = []
    for name in args.scenario or SCENARIOS:
        mine = [r for r in rows if r["scenario"] == name]
        slips = [r["worst_slip_s"] for r in mine if r["planned"]]
        summary.append(
            {
                "scenario": name,
                "plans": len(mine),
                "planned": sum(r["planned"] for r in mine),
                "pass_share": sum(r["holds"] for r in mine) / max(len(mine), 1),
                "worst_slip_s": max(slips, default=None),
            }
        )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(
        json.dumps({"budget": budget, "load": load, "summary": summary, "rows": rows}, indent=1)
    )
    print(f"\nload average {load['start']} -> {load['end']}; budget {budget}\n")
    print("| scenario | plans | planned | pass feint fly | worst abs(stated - flown) arrival s |")
    print("|---|---|---|---|---|")
    for s in summary:
        slip = "–" if s["worst_slip_s"] is None else f"{s['worst_slip_s']:.2f}"
        print(
            f"| {s['scenario']} | {s['plans']} | {s['planned']} | {100 * s['pass_share']:.0f} % "
            f"| {slip} |"
        )


if __name__ == "__main__":
    main()
