"""Real streets in (``feint import osm``): the import of pyrosm's Helsinki extract to the bundled
``helsinki`` scenario (target: ≤ 30 s), and plans on it from every method, each through the
checker; for the exact methods, the time to a plan and the gap at 60 s with 2 and 3 agents
(the real-street target of the exact-methods issue).

Usage: ``python benchmarks/bench_import.py [--out FILE] [--quick]``; prints JSON rows and a
Markdown table. ``--quick`` skips the 60-s exact runs.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import pyrosm

from feint.core.errors import FeintError
from feint.core.scenario import Scenario, load_scenario
from feint.evaluation.check import check_plan
from feint.planning.methods import plan
from feint.readwrite.osm import import_osm

OUT = Path(__file__).parent / "results" / "import.json"
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scenarios"))
from author import HELSINKI_OPTIONS  # noqa: E402


def _cli_argv(pbf: str, out: str) -> list[str]:
    o: Any = HELSINKI_OPTIONS
    argv = ["feint", "import", "osm", pbf, "--reference", *o["reference"]]
    argv += ["--deception", str(o["deception"]), "--military", ",".join(o["military"])]
    argv += ["--edge-length", str(o["edge_length"])]
    for a in o["areas"]:
        argv += ["--area", a]
    argv += ["--endurance", str(o["endurance"]), "--spacing", str(o["spacing"]), "-o", out]
    return argv


def _row(sc: Scenario, method: str, **options: Any) -> dict[str, Any]:
    t0 = time.perf_counter()
    try:
        res = plan(sc, method, **options)
    except FeintError as exc:
        return {"method": method, "options": options, "refused": str(exc)[:120]}
    wall = time.perf_counter() - t0
    p = res.plan
    return {
        "method": method,
        "agents": sc.agent_count,
        "options": options,
        "wall_s": wall,
        "status": str(res.status),
        "objective": res.objective,
        "bound": res.bound,
        "gap": res.gap,
        "plan": p is not None,
        "valid": p is not None and check_plan(sc, p).valid,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    pbf = pyrosm.get_data("helsinki_pbf")
    rows: list[dict[str, Any]] = []

    # the import: in process (best of 3), and the command line from a cold start
    walls = []
    for _ in range(3):
        t0 = time.perf_counter()
        imp = import_osm(pbf, name="helsinki", **HELSINKI_OPTIONS)
        walls.append(time.perf_counter() - t0)
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "helsinki.yaml")
        t0 = time.perf_counter()
        subprocess.run(_cli_argv(pbf, out), check=True, capture_output=True)
        cli = time.perf_counter() - t0
    rows.append(
        {
            "part": "import",
            "in_process_s": walls,
            "median_s": statistics.median(walls),
            "cli_s": cli,
            "nodes": len(imp.scenario.nodes),
            "osm_nodes": imp.osm_nodes,
            "merged": imp.merged,
            "edge_lengths_m": imp.edge_lengths,
        }
    )
    print(json.dumps(rows[-1]), flush=True)

    sc = load_scenario("helsinki")
    for method, options in [
        ("randomized", {"seed": 1}),
        ("recursive", {}),
        ("exhaustive", {}),
        ("game", {}),
        ("milp", {"time_limit": 10.0}),
        ("cpsat", {"time_limit": 10.0}),
    ]:
        rows.append({"part": "methods", **_row(sc, method, **options)})
        print(json.dumps(rows[-1]), flush=True)
    if not args.quick:
        for n in (2, 3):
            scn = sc.with_agent_count(n)
            for method in ("milp", "cpsat"):
                for limit in (10.0, 60.0):
                    rows.append(
                        {
                            "part": "exact",
                            **_row(scn, method, objective="time", time_limit=limit),
                        }
                    )
                    print(json.dumps(rows[-1]), flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(rows, indent=1) + "\n")

    imp_row = rows[0]
    print("\n| import | in process (median of 3) | `feint import osm` (cold start) | nodes |")
    print("|---|---|---|---|")
    print(
        f"| Helsinki.osm.pbf → helsinki | {imp_row['median_s']:.2f} s | {imp_row['cli_s']:.2f} s "
        f"| {imp_row['nodes']} (from {imp_row['osm_nodes']} OSM nodes) |"
    )
    print("\n| part | method | agents | limit | wall | status | objective | gap | valid |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows[1:]:
        if "refused" in r:
            print(f"| {r['part']} | {r['method']} | | | | refused: {r['refused'][:60]}… | | | |")
            continue
        gap = "" if r["gap"] is None else f"{100 * r['gap']:.1f} %"
        obj = "" if r["objective"] is None else f"{r['objective']:.1f}"
        print(
            f"| {r['part']} | {r['method']} | {r['agents']} | "
            f"{r['options'].get('time_limit', '')} | {r['wall_s']:.1f} s | {r['status']} | "
            f"{obj} | {gap} | {r['valid']} |"
        )


if __name__ == "__main__":
    main()
