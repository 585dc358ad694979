"""The yardstick of the games of thesis §3.2: the default planner's ambush success against the
learned adversary (``feint evaluate``) beside the exact game's value (``feint game``).

Rows, each written to the output as it finishes (``--resume`` skips those already there):

* ``lp``: the LP of ``toy-game`` (T_max = 2, 3, 4 edges; q = 0.5, 1), its solve time (target:
  under 1 s) and value;
* ``yardstick``: ``toy-game`` with endurance T_max ∈ {2, 3, 4} and ``toy-hexagon`` with
  endurance ∈ {5, 8}, q ∈ {0.5, 1}: ``evaluate`` with K test plans and T training plans per
  hypothesis of the ``randomized`` method (its default score, ``--time-limit`` per plan) and
  of the ``game`` method (no time limit: a
  strategy drawn from the equilibrium), beside the game of passes on the scenario's own walks
  (``observe="passes"``: what evaluate's observers see), the game of seen edge sets on its
  flights (Problem 1) and the game with travel disregarded (``--tmax``, toy-game only, where
  endurance counts edges) — target: the learned adversary within 0.05 of the game's value.
  Success is reported on the test plans (the scenario's reference) and ``balanced`` (over every
  hypothesis, cross-validated on the training plans: :func:`feint.study.ambush.balanced_success`),
  which is what the game's value measures.

Usage: ``python benchmarks/bench_game.py [--plans K] [--train T] [--time-limit S] [--resume]
[--out FILE]``; ``--table`` prints the output's rows as Markdown.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

from feint.core.scenario import load_scenario
from feint.evaluation.observers import STATIC
from feint.planning.game.equilibrium import solve_game
from feint.study.ambush import evaluate

OUT = Path(__file__).parent / "results" / "game.json"
CASES = [("toy-game", e) for e in (2.0, 3.0, 4.0)] + [("toy-hexagon", e) for e in (5.0, 8.0)]
METHODS = ("randomized", "game")
QS = (0.5, 1.0)


def lp_rows() -> list[dict[str, Any]]:
    sc = load_scenario("toy-game")
    rows = []
    for tmax in (2, 3, 4):
        for q in QS:
            t0 = time.perf_counter()
            r = solve_game(sc, q=q, tmax=tmax)
            rows.append(
                {
                    "part": "lp",
                    "key": f"lp-{tmax}-{q}",
                    "tmax": tmax,
                    "q": q,
                    "value": r.value,
                    "wall_s": time.perf_counter() - t0,
                    "strategies": r.strategies,
                    "observations": r.observations,
                }
            )
    return rows


def yardstick_row(
    name: str, endurance: float, q: float, method: str, args: argparse.Namespace
) -> dict:
    sc = load_scenario(name).with_endurance(endurance)
    game = solve_game(sc, q=q, observe="passes", prior="uniform")
    edge_sets = solve_game(sc, q=q).value
    ignored = solve_game(sc, q=q, tmax=int(endurance)).value if name == "toy-game" else None
    t0 = time.perf_counter()
    rep = evaluate(
        sc,
        method,
        plans=args.plans,
        train=args.train,
        time_limit=args.time_limit if method == "randomized" else None,
        q=q,
        seed=args.seed,
        workers=2,
        game=False,
    )
    rows = {r["adversary"]: r for r in rep["adversaries"]}
    learned = rows["learned"]
    return {
        "part": "yardstick",
        "key": f"{name}-{endurance:g}-{q}-{method}",
        "method": method,
        "scenario": name,
        "endurance": endurance,
        "q": q,
        "game_value": game.value,
        "game_edge_sets": edge_sets,
        "game_travel_ignored": ignored,
        "learned": learned["success"],
        "learned_low": learned["low"],
        "learned_high": learned["high"],
        "learned_balanced": learned["balanced"],
        "bayes": rows["bayes"]["success"],
        "bayes_balanced": rows["bayes"]["balanced"],
        "best_static": max(rows[a]["balanced"] for a in STATIC),
        "difference": learned["balanced"] - game.value,
        "found": rep["found"],
        "valid_share": rep["valid_share"],
        "wall_s": time.perf_counter() - t0,
    }


def table(rows: list[dict[str, Any]]) -> str:
    out = ["| T_max (edges) | q | LP value | LP wall s |", "|---|---|---|---|"]
    out += [
        f"| {r['tmax']} | {r['q']:g} | {r['value']:.6g} | {r['wall_s']:.3f} |"
        for r in rows
        if r["part"] == "lp"
    ]
    out += [
        "",
        "| scenario | endurance | q | method | game: passes | game: edge sets "
        "| game: travel ignored "
        "| learned: test [95 %] | learned: balanced | bayes: balanced | best static: balanced "
        "| learned balanced − game | valid |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if r["part"] != "yardstick":
            continue
        ign = "–" if r["game_travel_ignored"] is None else f"{r['game_travel_ignored']:.4g}"
        out.append(
            f"| {r['scenario']} | {r['endurance']:g} | {r['q']:g} | {r['method']} "
            f"| {r['game_value']:.4g} | {r['game_edge_sets']:.4g} | {ign} "
            f"| {r['learned']:.3f} [{r['learned_low']:.3f}, {r['learned_high']:.3f}] "
            f"| {r['learned_balanced']:.3f} | {r['bayes_balanced']:.3f} | {r['best_static']:.3f} "
            f"| {r['difference']:+.3f} | {r['valid_share']:g} |"
        )
    return "\n".join(out) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plans", type=int, default=200)
    ap.add_argument("--train", type=int, default=100)
    ap.add_argument("--time-limit", type=float, default=0.2)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--table", action="store_true")
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args()
    rows: list[dict[str, Any]] = []
    if (args.resume or args.table) and args.out.exists():
        rows = json.loads(args.out.read_text())
    if args.table:
        print(table(rows), end="")
        return
    done = {r["key"] for r in rows}

    def keep(row: dict[str, Any]) -> None:
        rows.append(row)
        args.out.parent.mkdir(parents=True, exist_ok=True)
        tmp = args.out.with_suffix(".tmp")
        tmp.write_text(json.dumps(rows, indent=1))
        tmp.replace(args.out)
        print(json.dumps(row), flush=True)

    if not any(r["part"] == "lp" for r in rows):
        for row in lp_rows():
            keep(row)
    for name, endurance in CASES:
        for q in QS:
            for method in METHODS:
                if f"{name}-{endurance:g}-{q}-{method}" not in done:
                    keep(yardstick_row(name, endurance, q, method, args))
    print(table(rows), end="")


if __name__ == "__main__":
    main()
