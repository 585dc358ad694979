"""Benchmark of the randomized planner (issue: Algorithm 3.1, fast, seeded, on both cores).

Measured in one run, so that ratios compare like with like:

1. kernel throughput, one worker and all workers, on urban-sample (N = 2, p_n = 0.6);
2. the plain-Python oracle's throughput on the same scenario, and the ratio;
3. the §3.4 reproduction: T_c = 10 s, N = 2 — C_N, C_Tmax, C_ΔT, correlation — beside the
   thesis's 665,811 / 13,725 / 6,279 / 0.19;
4. the same run with N = 10 agents;
5. peak memory after a 1 s and a 10 s budget (memory must stay flat);
6. kernel A/B: the kernel against the one at ``OLD_KERNEL`` (the 36-argument ``run_chunk``,
   fed its arrays as it was), one worker, the two interleaved round by round so that the
   machine's drift affects both alike; the median ratio of their rates per case.

Usage: ``python benchmarks/bench_randomized.py [--quick] [--ab-only] [--ab-rounds R]``; writes
``benchmarks/results/randomized.json`` (1-5) and ``benchmarks/results/kernel-ab.json`` (6) and
prints Markdown tables.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from feint.core.graph import build_graph
from feint.core.scenario import Scenario, load_scenario
from feint.planning.randomized.common import _cdf, randomized_problem
from feint.planning.randomized.oracle import solve_randomized_oracle
from feint.planning.randomized.paths import (
    CHUNK_SIZE,
    _Best,
    _run_one,
    chunk_seed,
    solve_randomized,
)

THESIS = {"candidates": 665_811, "met_endurance": 13_725, "met_spacing": 6_279, "correlation": 0.19}
#: The kernel the A/B compares against: the last one before the kernel was split into steps.
OLD_KERNEL = "428ad72"
REPO = Path(__file__).resolve().parents[1]


def peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def load_old_kernel(commit: str = OLD_KERNEL) -> ModuleType:
    """``src/feint/_kernels/kernels.py`` at ``commit``, imported as a module of its own (from a
    temporary directory, where numba caches its compiled code between runs)."""
    src = subprocess.run(
        ["git", "show", f"{commit}:src/feint/_kernels/kernels.py"],
        cwd=REPO,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    folder = Path(tempfile.gettempdir()) / f"feint-kernel-{commit}"
    folder.mkdir(exist_ok=True)
    path = folder / f"kernels_{commit}.py"
    if not path.exists() or path.read_text() != src:  # its mtime keys numba's cache
        path.write_text(src)
    name = f"feint_kernels_{commit}"
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def old_kernel_arrays(sc: Scenario) -> list[Any]:
    """The old ``run_chunk``'s problem arguments, laid out as its ``randomized_problem`` did:
    over every node of the graph (the dense n × n distances, by build_graph's formula)."""
    g = build_graph(sc)
    xy = np.ascontiguousarray(g.xy)
    dist = np.sqrt(((xy[:, None, :] - xy[None, :, :]) ** 2).sum(axis=2))
    routes = [r for _, r in sc.routes()]
    nodes: list[int] = []
    cum: list[float] = []
    off = [0]
    for route in routes:
        acc = 0.0
        for p, nid in enumerate(route):
            if p:
                acc += float(dist[g.index[route[p - 1]], g.index[nid]])
            nodes.append(g.index[nid])
            cum.append(acc)
        off.append(len(nodes))
    pos = np.full((len(routes), g.n), -1, dtype=np.int64)
    s = np.zeros((len(routes), max((len(r) for r in routes), default=1)))
    length = np.zeros(len(routes))
    for k, route in enumerate(routes):
        for p, nid in enumerate(route):
            pos[k, g.index[nid]] = p
            s[k, p] = cum[off[k] + p]
        length[k] = cum[off[k + 1] - 1]
    rz = sc.randomized
    ref_vals, ref_cdf = _cdf(rz.reference_fragment_edges)
    dec_vals, dec_cdf = _cdf(rz.deception_fragment_edges)
    return [
        dist,
        xy,
        np.array(nodes, np.int64),
        np.array(off, np.int64),
        np.array(cum),
        ref_vals,
        ref_cdf,
        dec_vals,
        dec_cdf,
        rz.deception_probability,
        np.array([i for i, _ in g.areas], np.int64),
        np.array([t for _, t in g.areas]),
        np.array([a.speed for a in sc.agents]),
        np.array([a.endurance for a in sc.agents]),
        g.source,
        g.target,
        sc.spacing,
        g.exempt_points(),
        pos,
        s,
        length,
        bool(sc.reference_route),
    ]


def search_old(old: ModuleType, args: list[Any], n_agents: int, seed: int, n: int) -> tuple:
    """A one-worker search of ``n`` candidates with the old kernel, chunk by chunk as
    ``solve_randomized`` runs them: (C_Tmax, C_ΔT, best score)."""
    n_rn, n_routes, n_aoi = args[2].shape[0], args[3].shape[0] - 1, args[10].shape[0]
    cap = (n_rn + 2 * (n_rn - n_routes + n_aoi + 1) + 2 * n_agents + 2) * n_agents
    best, met_end, met_spc = np.inf, 0, 0
    for c in range(-(-n // CHUNK_SIZE)):
        node, arrive, depart = np.zeros(cap, np.int64), np.zeros(cap), np.zeros(cap)
        start, records = np.zeros(n_agents + 1, np.int64), np.zeros(1024)
        _, e, sp, _, _, score, m = old.run_chunk(
            chunk_seed(seed, c),
            min(CHUNK_SIZE, n - c * CHUNK_SIZE),
            *args,
            best,
            met_end,
            met_spc,
            node,
            arrive,
            depart,
            start,
            records,
        )
        met_end, met_spc = met_end + e, met_spc + sp
        if m > 0 and score < best:
            best = score
    return met_end, met_spc, best


def search_new(prob: Any, seed: int, n: int) -> tuple:
    """The same search with the current kernel, through ``solve_randomized``'s chunk runner."""
    best = _Best()
    for c in range(-(-n // CHUNK_SIZE)):
        _run_one(prob, seed, c, min(CHUNK_SIZE, n - c * CHUNK_SIZE), best)
    return best.met_endurance, best.met_spacing, best.score


def kernel_ab(cases: list[tuple[str, Scenario, int]], rounds: int) -> list[dict[str, Any]]:
    """Old and new kernel interleaved: per case, ``rounds`` rounds of one search each (seed =
    the round, the order alternating), rates in candidates per second of the thread's CPU
    time; both must draw the same candidates."""
    old = load_old_kernel()
    rows = []
    for label, sc, n in cases:
        args = old_kernel_arrays(sc)
        prob = randomized_problem(sc)
        n_agents = len(sc.agents)
        # compile (or load from numba's cache) and warm up both
        assert search_old(old, args, n_agents, 99, 20_000) == search_new(prob, 99, 20_000)
        rates: dict[str, list[float]] = {"old": [], "new": []}
        for r in range(rounds):
            got = {}
            for side in ("old", "new") if r % 2 == 0 else ("new", "old"):
                t0 = time.thread_time()
                if side == "old":
                    got[side] = search_old(old, args, n_agents, r, n)
                else:
                    got[side] = search_new(prob, r, n)
                rates[side].append(n / (time.thread_time() - t0))
            assert got["old"] == got["new"], (label, r, got)
        ratios = [b / a for a, b in zip(rates["old"], rates["new"])]
        rows.append(
            {
                "case": label,
                "candidates_per_round": n,
                "old_per_s": statistics.median(rates["old"]),
                "new_per_s": statistics.median(rates["new"]),
                "median_ratio": statistics.median(ratios),
                "ratios": ratios,
            }
        )
    return rows


def run_kernel_ab(rounds: int, quick: bool) -> list[dict[str, Any]]:
    """Section 6: write ``results/kernel-ab.json`` and print its table."""
    us = load_scenario("urban-sample")
    long_flights = replace(us, agents=tuple(replace(a, endurance=6000.0) for a in us.agents))
    scale = 0.25 if quick else 1.0
    cases = [
        ("urban-sample, N = 2", us, int(500_000 * scale)),
        ("urban-sample, N = 3", us.with_agent_count(3), int(120_000 * scale)),
        ("urban-sample, N = 2, T_max 6000 s", long_flights, int(120_000 * scale)),
    ]
    rows = kernel_ab(cases, rounds)
    out = {"old_kernel": OLD_KERNEL, "rounds": rounds, "workers": 1, "cases": rows}
    res_dir = Path(__file__).parent / "results"
    res_dir.mkdir(exist_ok=True)
    (res_dir / "kernel-ab.json").write_text(json.dumps(out, indent=2) + "\n")
    print(f"\n### Kernel A/B against {OLD_KERNEL}, one worker, {rounds} interleaved rounds\n")
    print("| case | candidates per round | old /s | new /s | new / old, median | range |")
    print("|---|---|---|---|---|---|")
    for row in rows:
        print(
            f"| {row['case']} | {row['candidates_per_round']:,} | {row['old_per_s']:,.0f} | "
            f"{row['new_per_s']:,.0f} | {row['median_ratio']:.3f} | "
            f"{min(row['ratios']):.2f}–{max(row['ratios']):.2f} |"
        )
    sys.stdout.flush()
    return rows


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="short budgets (smoke run)")
    ap.add_argument("--ab-only", action="store_true", help="only the kernel A/B (section 6)")
    ap.add_argument("--ab-rounds", type=int, default=31, help="interleaved A/B rounds per case")
    args = ap.parse_args()
    if args.ab_only:
        run_kernel_ab(args.ab_rounds, args.quick)
        return
    t_c = 2.0 if args.quick else 10.0
    cores = os.cpu_count() or 1
    sc = load_scenario("urban-sample")
    out: dict[str, object] = {"cores": cores}

    # 1. kernel throughput (compile happens in the warm-up inside solve_randomized)
    n = 4_000_000 if args.quick else 20_000_000
    one = solve_randomized(sc, seed=1, iterations=n, workers=1)
    allw = solve_randomized(sc, seed=1, iterations=n * 2, workers=cores)
    rate1 = one.stats.counters["candidates"] / one.wall_s
    rate_all = allw.stats.counters["candidates"] / allw.wall_s
    out["kernel_per_core"] = rate1
    out["kernel_all_cores"] = rate_all
    out["kernel_all_cores_per_core"] = rate_all / cores

    # 2. oracle on the same scenario
    n_or = 2_000 if args.quick else 10_000
    oracle = solve_randomized_oracle(sc, seed=1, iterations=n_or)
    rate_or = oracle.stats.counters["candidates"] / oracle.wall_s
    out["oracle_per_core"] = rate_or
    out["speedup_per_core"] = rate1 / rate_or

    # 3. §3.4: T_c = 10 s, N = 2, all cores and one core
    rss0 = peak_rss_mb()
    short = solve_randomized(sc, seed=7, time_limit=1.0, workers=cores)
    rss_1s = peak_rss_mb()
    repro = solve_randomized(sc, seed=7, time_limit=t_c, workers=cores)
    rss_10s = peak_rss_mb()
    repro1 = solve_randomized(sc, seed=7, time_limit=t_c, workers=1)
    out["reproduction_all_cores"] = repro.stats.counters
    out["reproduction_one_core"] = repro1.stats.counters
    out["memory_mb"] = {"before": rss0, "after_1s": rss_1s, "after_tc": rss_10s}
    del short

    # 4. ten agents
    ten = solve_randomized(sc.with_agent_count(10), seed=7, time_limit=t_c, workers=cores)
    out["ten_agents"] = ten.stats.counters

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
    print(row(f"feint, {cores} workers", repro.stats.counters))
    print(row("feint, 1 worker", repro1.stats.counters))
    print(row(f"feint, N = 10, {cores} workers", ten.stats.counters))
    sys.stdout.flush()

    # 6. kernel A/B
    run_kernel_ab(args.ab_rounds, args.quick)


if __name__ == "__main__":
    main()
