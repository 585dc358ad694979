"""The flight check of thesis §4.2 (``feint fly``): its time per plan on every bundled scenario
(target: ≤ 5 s), and on flight-field (§4.2's 9-m grid at 3.5 m/s) the turn rates its plans
tolerate — the smallest limit at which the flown timing still holds, for several seeds.

Usage: ``python benchmarks/bench_fly.py [--out FILE]``; prints Markdown tables.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

from feint.core.scenario import bundled_scenarios, load_scenario
from feint.evaluation.fly import Vehicle, fly_plan, vehicle_for
from feint.planning.methods import plan

OUT = Path(__file__).parent / "results" / "fly.json"
RATES = (120, 90, 60, 45, 40, 35, 30, 25, 20)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args()
    rows: list[dict] = []
    for name in sorted(bundled_scenarios()):
        sc = load_scenario(name)
        res = plan(sc, "randomized", iterations=200_000, seed=1)
        if res.plan is None:
            rows.append({"part": "time", "scenario": name, "plan": False})
            continue
        legs = [
            math.hypot(b.x - a.x, b.y - a.y)
            for ag in res.plan.agents
            for a, b in zip(ag.waypoints, ag.waypoints[1:], strict=False)
            if (a.x, a.y) != (b.x, b.y)
        ]
        accept = min(1.0, min(legs) / 4)  # under half the shortest leg (toy edges are 1 m)
        for model in ("point-mass", "dubins"):
            # the scenario's own vehicle where it has one, else 90°/s
            vehicle = (
                vehicle_for(sc, model) if sc.airframe is not None else Vehicle(model, accept=accept)
            )
            accept = vehicle.accept
            t0 = time.perf_counter()
            rep = fly_plan(sc, res.plan, vehicle)
            rows.append(
                {
                    "part": "time",
                    "scenario": name,
                    "plan": True,
                    "model": model,
                    "accept_m": accept,
                    "wall_s": time.perf_counter() - t0,
                    "holds": rep.holds,
                    "max_cross_track_m": max(a.max_cross_track for a in rep.agents),
                    "max_slip_s": max(a.max_slip for a in rep.agents),
                    "mission_s": max(w.arrive for a in res.plan.agents for w in a.waypoints),
                }
            )
            print(json.dumps(rows[-1]), flush=True)
    sc = load_scenario("flight-field")
    for seed in range(1, 6):
        p = plan(sc, "randomized", iterations=200_000, seed=seed).plan
        assert p is not None
        for accept in (1.0, 2.0):
            held = [
                r
                for r in RATES
                if fly_plan(sc, p, Vehicle(turn_rate=math.radians(r), accept=accept)).holds
            ]
            rows.append(
                {
                    "part": "turn",
                    "seed": seed,
                    "accept": accept,
                    "smallest_rate": min(held, default=None),
                    "held": held,
                }
            )
            print(json.dumps(rows[-1]), flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(rows, indent=1))
    print(
        "| scenario | model | accept m | mission s | fly wall s | holds | max cross-track m "
        "| max slip s |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        if r["part"] == "time" and r["plan"]:
            print(
                f"| {r['scenario']} | {r['model']} | {r['accept_m']:.3g} | {r['mission_s']:.0f} "
                f"| {r['wall_s']:.2f} "
                f"| {r['holds']} | {r['max_cross_track_m']:.2f} | {r['max_slip_s']:.2f} |"
            )
    print()
    print("| flight-field seed | accept m | smallest turn rate that holds, deg/s | held at |")
    print("|---|---|---|---|")
    for r in rows:
        if r["part"] == "turn":
            print(f"| {r['seed']} | {r['accept']:g} | {r['smallest_rate']} | {r['held']} |")


if __name__ == "__main__":
    main()
