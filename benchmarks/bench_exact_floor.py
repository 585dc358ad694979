"""How fast can HiGHS prove the charles-river Problem 2 (N = 2) at best? The floor behind the
10-s target of the exact-methods issue.

1. ``feint plan charles-river --method milp --objective cost`` (``cuts``), with
   ``--write-model``: the final model, every cutset found by the lazy rounds included.
2. That file solved again from scratch by highspy alone, under several option sets. This is
   the run the lazy loop would make if it knew every needed cut before its first MIP solve:
   no cut management can beat it on this formulation.
3. The file's LP relaxation: the root bound with every cut in.

Usage: ``python benchmarks/bench_exact_floor.py [--limit SEC] [--settings "default;threads=1"]
[--out FILE]``. A setting is ``default`` or ``option=value[,option=value]`` in HiGHS's own
option names. Writes ``benchmarks/results/exact-floor.json`` after every run (a finished run
is never lost) and prints a Markdown table.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import tempfile
import time
from pathlib import Path
from typing import Any

import highspy
import numpy as np

from feint.core.scenario import load_scenario
from feint.planning.exact.milp import solve_milp

OUT = Path(__file__).parent / "results" / "exact-floor.json"
SETTINGS = (
    "default;threads=1;mip_heuristic_effort=0;mip_detect_symmetry=false;"
    "mip_allow_restart=false;presolve=off"
)


def _value(text: str) -> bool | int | float | str:
    if text in ("true", "false"):
        return text == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def resolve(path: Path, setting: str, limit: float, relax: bool = False) -> dict[str, Any]:
    """Solve the model file with highspy under one option set (or its LP relaxation), in a
    fresh process: HiGHS's thread pool is global and ignores a later ``threads``."""
    with multiprocessing.get_context("spawn").Pool(1) as pool:
        return pool.apply(_resolve, (path, setting, limit, relax))


def _resolve(path: Path, setting: str, limit: float, relax: bool) -> dict[str, Any]:
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    if h.readModel(str(path)) != highspy.HighsStatus.kOk:
        raise SystemExit(f"highspy could not read {path}")
    if setting != "default":
        for item in setting.split(","):
            key, _, text = item.partition("=")
            if h.setOptionValue(key, _value(text)) != highspy.HighsStatus.kOk:
                raise SystemExit(f"bad HiGHS option {item!r}")
    h.setOptionValue("mip_rel_gap", 1e-4)
    h.setOptionValue("time_limit", float(limit))
    n = h.getNumCol()
    if relax:
        h.changeColsIntegrality(
            n,
            np.arange(n, dtype=np.int32),
            np.zeros(n, dtype=np.uint8),  # kContinuous = 0
        )
    t0 = time.perf_counter()
    if h.run() != highspy.HighsStatus.kOk:
        raise SystemExit(f"HiGHS failed on {path} with {setting!r}")
    wall = time.perf_counter() - t0
    info = h.getInfo()
    return {
        "setting": "LP relaxation" if relax else setting,
        "status": h.modelStatusToString(h.getModelStatus()),
        "objective": info.objective_function_value,
        "bound": None if relax else info.mip_dual_bound,
        "nodes": None if relax else info.mip_node_count,
        "wall_s": wall,
        "rows": h.getNumRow(),
        "cols": n,
    }


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", default="charles-river")
    ap.add_argument("--objective", default="cost")
    ap.add_argument("--limit", type=float, default=300.0, help="seconds per run")
    ap.add_argument("--settings", default=SETTINGS, help="';'-separated HiGHS option sets")
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args()
    args.out.parent.mkdir(exist_ok=True)
    rows: list[dict[str, Any]] = []

    def keep(row: dict[str, Any]) -> None:
        rows.append(row)
        args.out.write_text(json.dumps(rows, indent=2) + "\n")
        print(json.dumps(row), flush=True)

    with tempfile.TemporaryDirectory() as tmp:
        model = Path(tmp) / "final.mps"
        t0 = time.perf_counter()
        res = solve_milp(
            load_scenario(args.scenario),
            objective=args.objective,
            time_limit=args.limit,
            write_model=model,
        )
        s = res.solver
        keep(
            {
                "setting": "feint plan (lazy rounds)",
                "status": str(res.status),
                "objective": s.get("objective"),
                "bound": s.get("bound"),
                "nodes": None,
                "wall_s": time.perf_counter() - t0,
                "cut_rounds": s.get("cut_rounds"),
                "cuts_added": s.get("cuts_added"),
            }
        )
        keep(resolve(model, "default", args.limit, relax=True))
        for setting in (x for x in args.settings.split(";") if x):
            keep(resolve(model, setting, args.limit))
    print("\n| run | status | objective | bound | nodes | wall s |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        bound = "–" if r["bound"] is None else f"{r['bound']:.2f}"
        nodes = "–" if r["nodes"] is None else str(r["nodes"])
        print(
            f"| {r['setting']} | {r['status']} | {r['objective']:.2f} | {bound} | {nodes} | "
            f"{r['wall_s']:.1f} |"
        )


if __name__ == "__main__":
    main()
