"""Benchmark of the randomized planner (issue: Algorithm 3.1, fast, seeded, on both cores).

Measured in one run, so that ratios compare like with like:

1. kernel throughput, one worker and all workers, on urban-sample (N = 2, p_n = 0.6);
2. the plain-Python oracle's throughput on the same scenario, and the ratio;
3. the §3.4 reproduction: T_c = 10 s, N = 2 — C_N, C_Tmax, C_ΔT, correlation — beside the
   thesis's 665,811 / 13,725 / 6,279 / 0.19;
4. the same run with N = 10 agents;
5. peak memory after a 1 s and a 10 s budget (memory must stay flat).

Usage: ``python benchmarks/bench_randomized.py [--quick]``; writes
``benchmarks/results/randomized.json`` and prints a Markdown table.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
from pathlib import Path

from feint.scenario import load_scenario
from feint.solvers.randomized import solve_randomized
from feint.solvers.randomized_oracle import solve_randomized_oracle

THESIS = {"candidates": 665_811, "met_endurance": 13_725, "met_spacing": 6_279, "correlation": 0.19}


def peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="short budgets (smoke run)")
    args = ap.parse_args()
    t_c = 2.0 if args.quick else 10.0
    cores = os.cpu_count() or 1
    sc = load_scenario("urban-sample")
    out: dict[str, object] = {"cores": cores}

    # 1. kernel throughput (compile happens in the warm-up inside solve_randomized)
    n = 4_000_000 if args.quick else 20_000_000
    one = solve_randomized(sc, seed=1, iterations=n, workers=1)
    allw = solve_randomized(sc, seed=1, iterations=n * 2, workers=cores)
    rate1 = one.counters["candidates"] / one.wall_s
    rate_all = allw.counters["candidates"] / allw.wall_s
    out["kernel_per_core"] = rate1
    out["kernel_all_cores"] = rate_all
    out["kernel_all_cores_per_core"] = rate_all / cores

    # 2. oracle on the same scenario
    n_or = 2_000 if args.quick else 10_000
    oracle = solve_randomized_oracle(sc, seed=1, iterations=n_or)
    rate_or = oracle.counters["candidates"] / oracle.wall_s
    out["oracle_per_core"] = rate_or
    out["speedup_per_core"] = rate1 / rate_or

    # 3. §3.4: T_c = 10 s, N = 2, all cores and one core
    rss0 = peak_rss_mb()
    short = solve_randomized(sc, seed=7, time_limit=1.0, workers=cores)
    rss_1s = peak_rss_mb()
    repro = solve_randomized(sc, seed=7, time_limit=t_c, workers=cores)
    rss_10s = peak_rss_mb()
    repro1 = solve_randomized(sc, seed=7, time_limit=t_c, workers=1)
    out["reproduction_all_cores"] = repro.counters
    out["reproduction_one_core"] = repro1.counters
    out["memory_mb"] = {"before": rss0, "after_1s": rss_1s, "after_tc": rss_10s}
    del short

    # 4. ten agents
    ten = solve_randomized(sc.with_agent_count(10), seed=7, time_limit=t_c, workers=cores)
    out["ten_agents"] = ten.counters

    res_dir = Path(__file__).parent / "results"
    res_dir.mkdir(exist_ok=True)
    (res_dir / "randomized.json").write_text(json.dumps(out, indent=2) + "\n")

    def row(label: str, c: dict[str, object]) -> str:
        return (
            f"| {label} | {c['candidates']:,} | {c['met_endurance']:,} | {c['met_spacing']:,} | "
            f"{c['first_feasible']:,} | {c['improvements']} | {float(c['correlation']):.4f} |"
        )

    print(f"## Randomized planner, urban-sample, {cores} cores\n")
    print("| measure | value |\n|---|---|")
    print(f"| kernel, 1 worker | {rate1:,.0f} candidates/s |")
    print(
        f"| kernel, {cores} workers | {rate_all:,.0f} candidates/s "
        f"({rate_all / cores:,.0f} per core) |"
    )
    print(f"| pure-Python oracle, 1 core | {rate_or:,.0f} candidates/s |")
    print(f"| kernel / oracle, per core | {rate1 / rate_or:,.0f}x |")
    print(
        f"| peak RSS before / after 1 s / after {t_c:g} s | {rss0:.0f} / {rss_1s:.0f} / "
        f"{rss_10s:.0f} MB |"
    )
    print(f"\n### Thesis §3.4 (T_c = {t_c:g} s, N = 2)\n")
    print("| run | C_N | C_Tmax | C_ΔT | C_c | C_s | ρ_ST |\n|---|---|---|---|---|---|---|")
    print(
        f"| thesis | {THESIS['candidates']:,} | {THESIS['met_endurance']:,} | "
        f"{THESIS['met_spacing']:,} | – | – | {THESIS['correlation']} |"
    )
    print(row(f"feint, {cores} workers", repro.counters))
    print(row("feint, 1 worker", repro1.counters))
    print(row(f"feint, N = 10, {cores} workers", ten.counters))
    sys.stdout.flush()


if __name__ == "__main__":
    main()
