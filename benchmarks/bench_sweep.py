"""Benchmark of the factor study (issue: Chapter 4 factor study, target <= 60 min on 2 cores).

The full study is 67,500 executions; this runs a uniform random sample of them on one core,
in one process, and extrapolates the study's wall time on ``--workers`` cores from the
sample's mean time per execution (executions are independent and of the same mix, so the
estimate is unbiased; its error is that of a mean over the sample). It also reports the time
per execution and the candidate rate for each T_max, which is where the time goes.

It also fits a cost model, wall time ≈ o + a·C_N + b·C_Tmax + c·C_ΔT (least squares over
the executions): o is the fixed cost of an execution, a what every candidate costs (drawing
it and the endurance test), b what a candidate meeting T_max adds (layout and spacing test),
c what one meeting ΔT adds (the score); their shares of the time say which stage to speed up.
``--results DIR`` fits the same model on the rows of a finished study instead of running.

Usage: ``python benchmarks/bench_sweep.py [--sample 300] [--seed 0] [--workers 2]`` or
``python benchmarks/bench_sweep.py --results experiments/results/factor-study``; the first
writes ``benchmarks/results/sweep.json``; both print Markdown. Measure the real thing with
``feint sweep experiments/factor-study.yaml -o RESULTS`` (it prints its wall time).
"""

from __future__ import annotations

import argparse
import json
import random
import time
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from feint.study.sweep import executions, load_sweep, run_batch

SPEC = Path(__file__).parent.parent / "experiments" / "factor-study.yaml"


STAGES = ("execution", "candidates", "met_endurance", "met_spacing")


def cost_model(rows: Sequence[dict[str, Any]]) -> dict[str, dict[str, float]]:
    """Least-squares µs per execution, per candidate, per candidate meeting T_max and per
    candidate meeting ΔT, and each term's share of the summed wall time."""
    x = np.array([[1.0] + [r[k] for k in STAGES[1:]] for r in rows], float)
    wall = np.array([r["wall_s"] for r in rows], float)
    coef, *_ = np.linalg.lstsq(x, wall, rcond=None)
    share = (x * coef).sum(axis=0) / wall.sum()
    return {
        k: {"us_each": float(c * 1e6), "share": float(sh), "count": float(x[:, i].sum())}
        for i, (k, c, sh) in enumerate(zip(STAGES, coef, share, strict=True))
    }


def print_cost_model(model: dict[str, dict[str, float]]) -> None:
    print("\n| stage | count | µs each | share of the time |")
    print("|---|---|---|---|")
    for k, v in model.items():
        print(f"| {k} | {v['count']:,.0f} | {v['us_each']:.3f} | {v['share']:.1%} |")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sample", type=int, default=300)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--results", type=Path, help="fit the cost model on a finished study")
    args = ap.parse_args()
    if args.results is not None:
        import pandas as pd

        df = pd.read_parquet(args.results)
        print(f"{len(df):,} executions, {df['wall_s'].sum():,.1f} worker-s")
        print_cost_model(cost_model(df.to_dict("records")))
        return
    spec = load_sweep(SPEC)
    every = list(executions(spec))
    sample = random.Random(args.seed).sample(every, args.sample)
    run_batch(spec, sample[:2])  # compile / load numba's cache outside the measurement
    t0 = time.perf_counter()
    rows = run_batch(spec, sample)
    wall = time.perf_counter() - t0
    per_exec = wall / len(rows)
    by_t: dict[float, list[float]] = defaultdict(lambda: [0.0, 0.0, 0.0])
    for r in rows:
        acc = by_t[r["endurance"]]
        acc[0] += 1
        acc[1] += r["wall_s"]
        acc[2] += r["candidates"]
    by = {
        str(t): {"executions": int(n), "s_per_execution": w / n, "candidates_per_s": c / w}
        for t, (n, w, c) in sorted(by_t.items())
    }
    out = {
        "sample": len(rows),
        "executions": len(every),
        "sample_wall_s": wall,
        "per_execution_s": per_exec,
        "workers": args.workers,
        "estimated_study_min": per_exec * len(every) / args.workers / 60.0,
        "candidates_per_s": sum(r["candidates"] for r in rows) / wall,
        "by_T_max": by,
        "cost_model": cost_model(rows),
    }
    res = Path(__file__).parent / "results"
    res.mkdir(exist_ok=True)
    (res / "sweep.json").write_text(json.dumps(out, indent=2) + "\n")
    print(
        f"{len(rows)} of {len(every):,} executions in {wall:.1f} s on one core: "
        f"{per_exec * 1e3:.1f} ms each; the study on {args.workers} cores ≈ "
        f"{out['estimated_study_min']:.1f} min\n"
    )
    print("| T_max (s) | executions | s / execution | candidates / s |")
    print("|---|---|---|---|")
    for t, v in by.items():
        print(
            f"| {float(t):.0f} | {v['executions']} | {v['s_per_execution']:.3f} | "
            f"{v['candidates_per_s']:,.0f} |"
        )
    print_cost_model(out["cost_model"])


if __name__ == "__main__":
    main()
