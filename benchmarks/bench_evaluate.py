"""Benchmark of deception: ``feint evaluate`` against the default planner, K = 100 × 10 s.

For urban-sample and charles-river as bundled (two agents): K = 100 test plans and T = 30
training plans per hypothesis (|R| = 7 hypotheses), 10 s each, on all cores, every adversary
(the learned one included). Reports per adversary the ambush success with its 95 % interval
against chance 1/|R|, and the evaluation's own cost; also the plans' eq. 3.1 correlation and
the largest |ρ_r| on any route, with every route flown or not.

The finished plans are kept in ``--work`` (default ``benchmarks/work/``, not committed), so an
interrupted run resumes where it stopped.

Usage: ``python benchmarks/bench_evaluate.py [--plans 100] [--train 30] [--seconds 10]
[--workers 2] [--scenarios urban-sample charles-river] [--scheduler tcp://HOST:PORT]``;
writes ``benchmarks/results/evaluate-<scenario>.json`` and prints Markdown.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

from feint.core.plan import plan_from_dict
from feint.core.scenario import load_scenario
from feint.planning.randomized.anneal import unflown_routes
from feint.study.ambush import evaluate

HERE = Path(__file__).resolve().parent


def plan_figures(work: Path) -> dict[str, float]:
    """eq. 3.1, the worst |ρ_r| and the share flying every route over the stored test plans."""
    import pandas as pd

    df = pd.concat([pd.read_parquet(p) for p in sorted(work.glob("part-*.parquet"))])
    tests = df[(df["kind"] == 0) & df["found"]]
    corr, worst, every = [], [], []
    for text in tests["plan"]:
        p = plan_from_dict(json.loads(text))
        corr.append(p.metrics["correlation"])
        worst.append(max(abs(v) for v in p.metrics["route_correlation"].values()))
        every.append(not unflown_routes(p))
    return {
        "correlation_mean": statistics.fmean(corr),
        "correlation_max": max(corr),
        "worst_rho_mean": statistics.fmean(worst),
        "worst_rho_max": max(worst),
        "every_route_share": sum(every) / len(every),
    }


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--plans", type=int, default=100)
    ap.add_argument("--train", type=int, default=30)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--scheduler", default=None)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--scenarios", nargs="+", default=["urban-sample", "charles-river"])
    ap.add_argument("--work", type=Path, default=HERE / "work")
    args = ap.parse_args()
    for name in args.scenarios:
        work = args.work / f"evaluate-{name}"
        t0 = time.perf_counter()
        report = evaluate(
            load_scenario(name),
            "randomized",
            plans=args.plans,
            train=args.train,
            time_limit=args.seconds,
            seed=args.seed,
            workers=None if args.scheduler else args.workers,
            scheduler=args.scheduler,
            work=work,
            resume=work.exists(),
            progress=lambda done, total: print(f"  {done}/{total}", end="\r", flush=True),
        )
        figures = plan_figures(work)
        data = {
            **report.to_dict(),
            "plans_figures": figures,
            "bench_wall_s": time.perf_counter() - t0,
        }
        out = HERE / "results" / f"evaluate-{name}.json"
        out.write_text(json.dumps(data, indent=1))
        print(report.to_markdown())
        print(figures, flush=True)


if __name__ == "__main__":
    main()
