"""The "curse of dimensionality" of the recursive method (thesis §2.3), measured.

Synthetic staged scenarios: 8 stages of m nodes each (m = 2 … 12) on a 300 m grid, the
reference along the first row, two areas of interest, N = 2 and N = 3 agents; Algorithm 2.2
(band 0). For each, the state count, the wall time and the peak memory of the recursion
(tracemalloc, which sees numpy's buffers). Writes ``benchmarks/results/recursive.json``,
``benchmarks/results/recursive.png`` and prints a Markdown table.

Usage: ``python benchmarks/bench_recursive.py``
"""

from __future__ import annotations

import json
import time
import tracemalloc
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from feint.core.graph import build_graph
from feint.core.scenario import Scenario, scenario_from_dict
from feint.planning.recursive import solve_band

OUT = Path(__file__).parent / "results"
STAGES = 8


def staged(m: int, agents: int) -> Scenario:
    nodes = {f"n{d}_{i}": [d * 300.0, i * 300.0] for d in range(STAGES) for i in range(m)}
    ref = [f"n{d}_0" for d in range(STAGES)]
    return scenario_from_dict(
        {
            "format": "feint-scenario/1",
            "name": f"staged-{m}",
            "nodes": nodes,
            "streets": [{"nodes": ref, "military": True}],
            "reference": ref,
            "areas_of_interest": [
                {"node": f"n{STAGES // 3}_{m - 1}", "loiter": 60},
                {"node": f"n{2 * STAGES // 3}_{m // 2}", "loiter": 60},
            ],
            "agents": {"count": agents, "speed": 13.5, "endurance": 10000},
            "stages": [[f"n{d}_{i}" for i in range(m)] for d in range(STAGES)],
        }
    )


def measure(m: int, agents: int) -> dict[str, Any]:
    sc = staged(m, agents)
    g = build_graph(sc)
    tracemalloc.start()
    t0 = time.perf_counter()
    out = solve_band(sc, graph=g)
    wall = time.perf_counter() - t0
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return {
        "nodes_per_stage": m,
        "agents": agents,
        "states": out.states,
        "wall_s": wall,
        "peak_mb": peak / 2**20,
        "value": out.value,
    }


def main() -> None:
    OUT.mkdir(exist_ok=True)
    rows = []
    for agents in (2, 3):
        for m in (2, 3, 4, 6, 8, 10, 12):
            row = measure(m, agents)
            rows.append(row)
            print(json.dumps(row), flush=True)
    (OUT / "recursive.json").write_text(json.dumps(rows, indent=2) + "\n")
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.6))
    for agents, marker in ((2, "o"), (3, "s")):
        sel = [r for r in rows if r["agents"] == agents]
        ms = [r["nodes_per_stage"] for r in sel]
        ax1.loglog(ms, [r["wall_s"] for r in sel], marker=marker, label=f"N = {agents}")
        ax2.loglog(ms, [r["peak_mb"] for r in sel], marker=marker, label=f"N = {agents}")
    ax1.set(xlabel="nodes per stage", ylabel="wall time (s)", title="Algorithm 2.2: time")
    ax2.set(xlabel="nodes per stage", ylabel="peak memory (MB)", title="Algorithm 2.2: memory")
    for ax in (ax1, ax2):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(OUT / "recursive.png", dpi=110)
    print("\n| N | nodes/stage | states | wall s | peak MB |\n|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['agents']} | {r['nodes_per_stage']} | {r['states']:,} | "
            f"{r['wall_s']:.3f} | {r['peak_mb']:.1f} |"
        )


if __name__ == "__main__":
    main()
