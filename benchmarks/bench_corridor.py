"""Benchmark: a plain corridor gets a plan (spacing by timing, :mod:`feint._kernels.delays`).

The scenarios are :func:`feint.core.instances.corridor_instance`: a 20 × 20 street grid (400
nodes) and a 100 × 200 one (20,000 nodes), 100 m apart, E2 within 150 m, the middle row's
first 20 nodes a military street that is the reference, no deception route, agents at 10 m/s,
ΔT 10 s. For N = 2 and 3, each row runs in a fresh process, as a user runs it:

* ``feint plan`` with the default method and a 3-s budget (targets: exit 0, a valid plan; at
  20,000 nodes ≤ 8 s wall and ≤ 1 GB peak RSS), and with ``--spacing reject`` (the rule of
  Algorithm 3.1's step 5: no plan);
* on the 400-node grid, ``feint plan --method milp --objective time``: the proven optimum the
  default plan's longest flight is compared with (target: within 10 %).

Usage: ``python benchmarks/bench_corridor.py [--out FILE]``; writes
``benchmarks/results/corridor.json`` and prints the Markdown table.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import tempfile
from pathlib import Path
from typing import Any

from feint.core.instances import corridor_instance
from feint.core.plan import read_plan
from feint.core.scenario import load_scenario, write_scenario
from feint.evaluation.check import check_plan

OUT = Path(__file__).parent / "results" / "corridor.json"
GRIDS = {"400": (20, 20), "20,000": (100, 200)}


def run(args: list[str], scenario: Path, plan: Path) -> dict[str, Any]:
    """``feint plan`` in a fresh process under ``/usr/bin/time``: exit code, wall, peak RSS
    and, when it wrote a plan, whether it is valid and its longest flight."""
    cmd = ["/usr/bin/time", "-f", "%e %M", "feint", "plan", str(scenario), "-o", str(plan)]
    proc = subprocess.run(cmd + args, capture_output=True, text=True, check=False)
    wall, rss = proc.stderr.strip().splitlines()[-1].split()
    row: dict[str, Any] = {"exit": proc.returncode, "wall_s": float(wall)}
    row["rss_mb"] = int(rss) / 1024
    if proc.returncode == 0:
        sc, p = load_scenario(scenario), read_plan(plan)
        row["valid"] = check_plan(sc, p).valid
        row["longest_s"] = max(ap.airborne for ap in p.agents)
        row["launches_s"] = [ap.waypoints[0].depart for ap in p.agents]
    plan.unlink(missing_ok=True)
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=OUT)
    opts = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for label, (r, c) in GRIDS.items():
            for agents in (2, 3):
                path = Path(tmp) / f"corridor-{r}x{c}-{agents}.yaml"
                write_scenario(corridor_instance(r, c, agents=agents), path)
                plan = Path(tmp) / "plan.json"
                row: dict[str, Any] = {"nodes": label, "agents": agents}
                row["default"] = run(["--time-limit", "3"], path, plan)
                row["reject"] = run(["--time-limit", "3", "--spacing", "reject"], path, plan)
                if label == "400":
                    row["milp"] = run(["--method", "milp", "--objective", "time"], path, plan)
                rows.append(row)
                print(json.dumps(row), flush=True)
    opts.out.write_text(json.dumps(rows, indent=1) + "\n")
    print(
        "\n| nodes | N | default: exit, wall, RSS, longest flight | MILP optimum | ratio | "
        "--spacing reject |"
    )
    print("|---|---|---|---|---|---|")
    for row in rows:
        d, rj = row["default"], row["reject"]
        opt = row.get("milp", {}).get("longest_s")
        ratio = f"{d['longest_s'] / opt:.3f}" if opt and "longest_s" in d else "–"
        print(
            f"| {row['nodes']} | {row['agents']} | {d['exit']}, {d['wall_s']:.2f} s, "
            f"{d['rss_mb']:.0f} MB, {d.get('longest_s', float('nan')):.1f} s | "
            f"{'–' if opt is None else f'{opt:.1f} s'} | {ratio} | exit {rj['exit']} |"
        )


if __name__ == "__main__":
    main()
