"""Who is fooled: every method against every adversary on charles-river and urban-sample.

Runs ``feint evaluate`` for each method on both scenarios and writes one report per pair to
``experiments/results/who-is-fooled/<scenario>--<label>.json`` (the notebook's "who is fooled"
section reads them). Budgets are small, as for a notebook: the randomized planner and its thesis
score K = 20 test plans, T = 6 training plans per hypothesis, 3 s each; the exact methods are
deterministic (pure strategies), so K = 2 and T = 1 plans show all there is, 10 s each. The
plans are kept under ``--work`` (default ``experiments/results/who-is-fooled/work``, not
committed), so an interrupted run resumes.

Usage: ``python experiments/who_is_fooled.py [--workers 2] [--scale 1.0]`` (``--scale``
multiplies every budget).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from feint.core.scenario import load_scenario
from feint.study.ambush import evaluate

OUT = Path(__file__).resolve().parent / "results" / "who-is-fooled"

#: (label, method, options, K, T, seconds)
RUNS: list[tuple[str, str, dict[str, Any], int, int, float]] = [
    ("randomized", "randomized", {}, 20, 6, 3.0),
    ("randomized --score thesis", "randomized", {"score": "thesis"}, 20, 6, 3.0),
    ("milp", "milp", {}, 2, 1, 10.0),
    ("cpsat", "cpsat", {}, 2, 1, 10.0),
    ("recursive", "recursive", {}, 2, 1, 10.0),
]
SCENARIOS = ("charles-river", "urban-sample")


def report_path(scenario: str, label: str) -> Path:
    return OUT / f"{scenario}--{label.replace(' ', '_').replace('-', '')}.json"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--scale", type=float, default=1.0)
    ap.add_argument("--work", type=Path, default=OUT / "work")
    args = ap.parse_args()
    for name in SCENARIOS:
        sc = load_scenario(name)
        for label, method, options, k, t, seconds in RUNS:
            work = args.work / report_path(name, label).stem
            report = evaluate(
                sc,
                method,
                plans=k,
                train=t,
                time_limit=seconds * args.scale,
                workers=args.workers,
                work=work,
                resume=work.exists(),
                options=options,
            )
            data = {**report.to_dict(), "label": label}
            report_path(name, label).write_text(json.dumps(data, indent=1))
            rows = {r.adversary: r.success for r in report.adversaries}
            print(name, label, report.found, report.strategy, rows, flush=True)


if __name__ == "__main__":
    main()
