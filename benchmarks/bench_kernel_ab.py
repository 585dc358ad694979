"""Kernel A/B: the randomized generators' rate (candidates per second) in this tree against a
baseline revision, in one run.

Per case, one process per tree (``PYTHONPATH`` at the tree's ``src``; the baseline is a git
worktree under the system's temporary folder), both pinned to one core where ``taskset``
exists and kept alive: a short warm-up run compiles or loads the kernels, then the two
processes take turns, one timed run of a fixed candidate budget on one worker each, the trees
in alternating order. The figure per case is the median over rounds of the rate ratio of the
round (this tree ÷ baseline): the two trees of a round run seconds apart on the same core, so
the machine's drift cancels in the ratio.

Target: every ratio at least 0.97.

Usage: ``python benchmarks/bench_kernel_ab.py [--baseline 24c7706] [--rounds 12]``; writes
``benchmarks/results/kernel-ab-REV.json`` and prints a Markdown table.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

#: case → (scenario, agents, options, candidates). ``like_baseline`` runs the baseline's rules
#: in both trees: the scenario's vehicle block dropped (a point mass) and a candidate that
#: breaks ΔT thrown away (``spacing="reject"`` where the tree has it), so both trees draw and
#: test the same candidates and the ratio is the kernels' own (target ≥ 0.97). The other cases
#: run the defaults (urban-sample's vehicle, launch delays): the rate a user gets, against a
#: baseline that does less per candidate.
CASES: dict[str, tuple[str, int, dict[str, object], int]] = {
    "Algorithm 3.1, urban-sample, N = 2": (
        "urban-sample",
        2,
        {"score": "thesis", "like_baseline": True},
        5_000_000,
    ),
    "Algorithm 3.1, urban-sample, N = 3": (
        "urban-sample",
        3,
        {"score": "thesis", "like_baseline": True},
        1_000_000,
    ),
    "annealer, urban-sample, N = 2": (
        "urban-sample",
        2,
        {"score": "disclosure", "like_baseline": True},
        200_000,
    ),
    "Algorithm 3.1, urban-sample, N = 2, defaults": (
        "urban-sample",
        2,
        {"score": "thesis"},
        5_000_000,
    ),
    "annealer, urban-sample, N = 2, defaults": (
        "urban-sample",
        2,
        {"score": "disclosure"},
        200_000,
    ),
}

CHILD = """
import dataclasses, json, sys, time
import feint
name, agents, options, n = json.loads(sys.argv[1])
sc = feint.load_scenario(name).with_agent_count(agents)
if options.pop("like_baseline", False):
    if getattr(sc, "airframe", None) is not None:
        sc = dataclasses.replace(sc, airframe=None)
    if "spacing" in feint.RandomizedSearchParams.__dataclass_fields__:
        options["spacing"] = "reject"
feint.plan(sc, "randomized", iterations=max(1000, n // 50), seed=1, workers=1, **options)
print(json.dumps({"file": feint.__file__}), flush=True)
for _ in sys.stdin:  # one timed run per line
    t0 = time.perf_counter()
    out = feint.plan(sc, "randomized", iterations=n, seed=2, workers=1, **options)
    print(json.dumps({"rate": n / (time.perf_counter() - t0)}), flush=True)
"""


def worktree(rev: str) -> Path:
    path = Path(tempfile.gettempdir()) / f"feint-bench-{rev}"
    if not path.exists():
        subprocess.run(["git", "worktree", "add", "--detach", str(path), rev], cwd=REPO, check=True)
    return path / "src"


class Child:
    """A tree's process for one case: warmed up, then one timed run per :meth:`rate`."""

    def __init__(self, src: Path, case: tuple[str, int, dict[str, object], int]) -> None:
        pin = ["taskset", "-c", "0"] if shutil.which("taskset") else []
        self.proc = subprocess.Popen(
            [*pin, sys.executable, "-c", CHILD, json.dumps(case)],
            env=dict(os.environ, PYTHONPATH=str(src)),
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )
        file = json.loads(self._line())["file"]
        assert Path(file).resolve().is_relative_to(src.resolve()), file

    def _line(self) -> str:
        assert self.proc.stdout is not None
        line = self.proc.stdout.readline()
        if not line:
            raise RuntimeError(f"the child exited with {self.proc.wait()}")
        return line

    def rate(self) -> float:
        assert self.proc.stdin is not None
        self.proc.stdin.write("run\n")
        self.proc.stdin.flush()
        return float(json.loads(self._line())["rate"])

    def close(self) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.close()
        self.proc.wait()


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", default="24c7706")
    ap.add_argument("--rounds", type=int, default=12)
    args = ap.parse_args()
    trees = {"baseline": worktree(args.baseline), "new": REPO / "src"}
    results: dict[str, dict[str, list[float]]] = {c: {"baseline": [], "new": []} for c in CASES}
    for case, spec in CASES.items():
        children = {tree: Child(src, spec) for tree, src in trees.items()}
        for r in range(args.rounds):
            order = list(trees) if r % 2 == 0 else list(reversed(trees))
            for tree in order:
                results[case][tree].append(children[tree].rate())
        for child in children.values():
            child.close()
    table = {}
    for case, per in results.items():
        ratios = [n / b for n, b in zip(per["new"], per["baseline"], strict=True)]
        table[case] = {
            "candidates": CASES[case][3],
            "baseline_rate": statistics.median(per["baseline"]),
            "new_rate": statistics.median(per["new"]),
            "ratio_median": statistics.median(ratios),
            "ratio_range": [min(ratios), max(ratios)],
            "rounds": args.rounds,
            "baseline": args.baseline,
        }
    (REPO / "benchmarks" / "results" / f"kernel-ab-{args.baseline}.json").write_text(
        json.dumps(table, indent=2) + "\n"
    )
    print("| case | candidates | baseline /s | new /s | new / baseline, median | range |")
    print("|---|---|---|---|---|---|")
    for case, t in table.items():
        lo, hi = t["ratio_range"]
        print(
            f"| {case} | {t['candidates']:,} | {t['baseline_rate']:,.0f} | "
            f"{t['new_rate']:,.0f} | **{t['ratio_median']:.3f}** | {lo:.2f}–{hi:.2f} |"
        )


if __name__ == "__main__":
    main()
