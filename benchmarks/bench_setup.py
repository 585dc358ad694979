"""Set-up on a large scenario: what ``feint plan`` costs before the method runs.

A city imported at street resolution has tens of thousands of nodes. This benchmark writes
such a scenario — a grid of ROWS × COLS nodes 25 m apart, every row and column a street
(every tenth one military), the reference along the middle row (COLS nodes), two deception
routes on military rows either side, two agents — and measures, each in a fresh process:

1. ``load_scenario`` (YAML parse and validation);
2. ``build_graph`` on top of it;
3. the randomized method's problem on the kernel's arrays on top of that (the set-up before
   its search starts);
4. ``feint plan FILE --time-limit 3`` end to end (the method gets its 3 s).

Stages 1-3 are timed after feint's imports (reported apart: a fixed cost of any command,
whatever the scenario). It reports wall time and peak resident memory (``ru_maxrss``) per
stage; targets: set-up (stage 3) under 2 s and 500 MB.

Usage: ``python benchmarks/bench_setup.py [--rows 100 --cols 200]``; writes
``benchmarks/results/setup.json`` and prints a Markdown table.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

SPACING_M = 25.0


def write_city(path: Path, rows: int, cols: int) -> None:
    """The grid city as a scenario file (YAML written directly: this is the input under test)."""
    mid = rows // 2
    lines = [
        "format: feint-scenario/1",
        "name: grid-city",
        "description: benchmark city, a street grid",
        "nodes:",
    ]
    lines += [
        f"  n{r}_{c}: [{c * SPACING_M:g}, {r * SPACING_M:g}]"
        for r in range(rows)
        for c in range(cols)
    ]
    lines.append("streets:")
    for r in range(rows):
        mil = "true" if r % 10 == 0 or r == mid else "false"
        nodes = ", ".join(f"n{r}_{c}" for c in range(cols))
        lines.append(f"  - {{nodes: [{nodes}], military: {mil}}}")
    for c in range(cols):
        mil = "true" if c % 10 == 0 else "false"
        nodes = ", ".join(f"n{r}_{c}" for r in range(rows))
        lines.append(f"  - {{nodes: [{nodes}], military: {mil}}}")
    ref = ", ".join(f"n{mid}_{c}" for c in range(cols))
    lines.append(f"reference: [{ref}]")
    lines.append("deception_routes:")
    for r in (mid - 10, mid + 10):
        lines.append("  - [" + ", ".join(f"n{r}_{c}" for c in range(cols)) + "]")
    length = (cols - 1) * SPACING_M
    lines += [
        f"areas_of_interest: [{{node: n{mid - 5}_{cols // 2}, loiter: 60}}]",
        f"agents: {{count: 2, speed: 13.5, endurance: {round(6 * length / 13.5)}}}",
        "spacing: 60",
        "adjacency_radius: 100",
    ]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


STAGE = textwrap.dedent(
    """
    import json, resource, sys, time
    t0 = time.perf_counter()
    from feint.core.graph import build_graph
    from feint.core.scenario import load_scenario
    from feint.planning.randomized.common import randomized_problem
    t1 = time.perf_counter()
    sc = load_scenario(sys.argv[1])
    out = {"nodes": len(sc.nodes), "import_s": t1 - t0, "load_s": time.perf_counter() - t1}
    stage = int(sys.argv[2])
    if stage >= 2:
        g = build_graph(sc)
        out["graph_s"] = time.perf_counter() - t1
    if stage >= 3:
        randomized_problem(sc, g)
        out["setup_s"] = time.perf_counter() - t1
    out["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(json.dumps(out))
    """
)


def run_stage(path: Path, stage: int) -> dict[str, float]:
    proc = subprocess.run(
        [sys.executable, "-c", STAGE, str(path), str(stage)],
        capture_output=True,
        text=True,
        check=True,
    )
    return dict(json.loads(proc.stdout.strip().splitlines()[-1]))


def run_plan(path: Path, out: Path) -> dict[str, float]:
    script = textwrap.dedent(
        f"""
        import resource, sys, time
        from feint.cli import main
        t0 = time.perf_counter()
        try:
            main([{str(path)!r}, "--time-limit", "3", "--workers", "1", "-o", {str(out)!r}])
        except SystemExit as e:
            code = e.code
        print(code, time.perf_counter() - t0,
              resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0)
        """
    ).replace("main([", "main(['plan', ")
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    code, wall, peak = proc.stdout.strip().splitlines()[-1].split()
    return {"exit": int(code), "plan_s": float(wall), "peak_mb": float(peak)}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=100)
    ap.add_argument("--cols", type=int, default=200)
    ap.add_argument("--out", default="benchmarks/results/setup.json")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "grid-city.yaml"
        t0 = time.perf_counter()
        write_city(path, args.rows, args.cols)
        rows = {
            "write_s": time.perf_counter() - t0,
            "file_mb": path.stat().st_size / 1e6,
            "load": run_stage(path, 1),
            "graph": run_stage(path, 2),
            "setup": run_stage(path, 3),
            "plan": run_plan(path, Path(tmp) / "plan.json"),
        }
    rows["rows"], rows["cols"] = args.rows, args.cols
    Path(args.out).write_text(json.dumps(rows, indent=2) + "\n", encoding="utf-8")
    n = rows["load"]["nodes"]
    print(f"| stage ({n:,} nodes, {rows['file_mb']:.1f} MB of YAML) | wall s | peak MB |")
    print("|---|---|---|")
    print(f"| imports of feint (any scenario) | {rows['load']['import_s']:.2f} | – |")
    print(f"| load_scenario | {rows['load']['load_s']:.2f} | {rows['load']['peak_mb']:.0f} |")
    print(f"| + build_graph | {rows['graph']['graph_s']:.2f} | {rows['graph']['peak_mb']:.0f} |")
    print(
        f"| + randomized problem (set-up) | {rows['setup']['setup_s']:.2f} | "
        f"{rows['setup']['peak_mb']:.0f} |"
    )
    p = rows["plan"]
    print(
        f"| feint plan --time-limit 3 (exit {p['exit']}) | {p['plan_s']:.2f} | {p['peak_mb']:.0f} |"
    )


if __name__ == "__main__":
    main()
