"""How fast a command starts: ``feint --version``, ``feint --help``, ``feint plan --help`` and
``feint check`` of a plan, each in a fresh process, median of 5 runs (after one warm-up run,
so that Python's and numba's caches are as a user's second call finds them).

Targets: ``--version`` and ``--help`` within 0.3 s, ``feint check`` within 0.6 s (of a
one-agent plan of toy-game and a two-agent plan of urban-sample).

With ``--baseline REV`` the same commands also run from a git worktree of ``REV`` (made under
the system's temporary folder, run with ``PYTHONPATH`` pointing at its ``src``), interleaved
with this tree's runs, so both are measured in one run on one machine.

Usage: ``python benchmarks/bench_cli.py [--baseline 24c7706] [--runs 5]``; writes
``benchmarks/results/cli.json`` and prints a Markdown table.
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

REPO = Path(__file__).resolve().parents[1]
TARGETS = {
    "--version": 0.3,
    "--help": 0.3,
    "plan --help": 0.3,
    "check, one agent": 0.6,
    "check, two agents": 0.6,
}
#: the plans checked: (scenario, agents)
PLANS = {"check, one agent": ("toy-game", 1), "check, two agents": ("urban-sample", 2)}


def commands(plan_files: dict[str, Path]) -> dict[str, list[str]]:
    return {
        "--version": ["--version"],
        "--help": ["--help"],
        "plan --help": ["plan", "--help"],
        **{
            name: ["check", PLANS[name][0], str(path), "--agents", str(PLANS[name][1])]
            for name, path in plan_files.items()
        },
    }


def timed(argv: list[str], src: Path) -> float:
    """Wall seconds of ``python -m feint.cli ARGV`` with ``src`` first on the path."""
    env = dict(os.environ, PYTHONPATH=str(src))
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "feint.cli", *argv],
        env=env,
        capture_output=True,
        check=False,
    )
    return time.perf_counter() - t0


def worktree(rev: str) -> Path:
    path = Path(tempfile.gettempdir()) / f"feint-bench-{rev}"
    if not path.exists():
        subprocess.run(["git", "worktree", "add", "--detach", str(path), rev], cwd=REPO, check=True)
    return path / "src"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", default=None, help="a git revision to measure beside")
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    trees = {"this tree": REPO / "src"}
    if args.baseline:
        trees[args.baseline] = worktree(args.baseline)
    with tempfile.TemporaryDirectory() as tmp:
        plan_files = {}
        for name, (scenario, agents) in PLANS.items():
            plan_files[name] = Path(tmp) / f"{scenario}.json"
            argv = ["plan", scenario, "--agents", str(agents), "--iterations", "20000"]
            subprocess.run(
                [sys.executable, "-m", "feint.cli", *argv, "-o", str(plan_files[name])],
                env=dict(os.environ, PYTHONPATH=str(REPO / "src")),
                capture_output=True,
                check=True,
            )
        cmds = commands(plan_files)
        rows: dict[str, dict[str, list[float]]] = {c: {t: [] for t in trees} for c in cmds}
        for name, argv in cmds.items():
            for src in trees.values():
                timed(argv, src)  # warm-up
            for _ in range(args.runs):
                for tree, src in trees.items():
                    rows[name][tree].append(timed(argv, src))
    out = {
        name: {tree: {"median_s": statistics.median(v), "runs": v} for tree, v in per.items()}
        | {"target_s": TARGETS[name]}
        for name, per in rows.items()
    }
    (REPO / "benchmarks" / "results" / "cli.json").write_text(json.dumps(out, indent=2) + "\n")
    header = "| command | " + " | ".join(f"{t}, median s" for t in trees) + " | target |"
    print(header)
    print("|---" * (len(trees) + 2) + "|")
    for name, per in out.items():
        cells = " | ".join(f"{per[t]['median_s']:.3f}" for t in trees)
        print(f"| `feint {name}` | {cells} | {TARGETS[name]} s |")


if __name__ == "__main__":
    main()
