"""Does the plans' law depend on which route is labelled the reference? From stored plans.

Reads the plans of a ``bench_evaluate.py`` work directory (test plans under the scenario's own
reference, training plans under every hypothesis "route h is the reference") and reports:

* a permutation test of the label (thesis §3.2: "make no distinction between the deception
  routes and the reference"): per feature of :func:`~feint.evaluation.observers.route_features`,
  the sum over routes of the squared standardised difference between the route's mean as the
  reference and as a decoy, against the same statistic under 1,000 shuffles of the hypotheses;
  a small p says the law depends on the label;
* the learned adversary's held-out loss against the uniform guess's log |R| (its check), and how
  often its model, kept without that check, names each route on the test plans and on the
  training plans where that route is a decoy: a route named more often than chance whichever
  route is the reference is the model's luck, not a tell.

Usage: ``python benchmarks/label_symmetry.py SCENARIO WORK_DIR`` (e.g.
``urban-sample benchmarks/work/evaluate-urban-sample``); prints Markdown.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from feint.core.graph import build_graph
from feint.core.plan import plan_from_dict
from feint.core.scenario import load_scenario
from feint.evaluation.observers import FEATURES, LearnedAdversary, plan_passes, route_features

SHUFFLES = 1000


def _stat(feats: np.ndarray, refs: np.ndarray, sd: np.ndarray) -> np.ndarray:
    """Per feature: Σ_r ((mean as reference − mean as decoy) / its standard error)²."""
    out = np.zeros(feats.shape[2])
    for r in range(feats.shape[1]):
        a, b = feats[refs == r, r], feats[refs != r, r]
        if len(a) and len(b):
            se = sd[r] * math.sqrt(1 / len(a) + 1 / len(b))
            out += ((a.mean(0) - b.mean(0)) / se) ** 2
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario")
    ap.add_argument("work", type=Path)
    args = ap.parse_args()
    import pandas as pd

    sc = load_scenario(args.scenario)
    graph = build_graph(sc)
    df = pd.concat([pd.read_parquet(p) for p in sorted(args.work.glob("part-*.parquet"))])
    df = df[df["found"]]
    passes = [plan_passes(sc, plan_from_dict(json.loads(p)), graph) for p in df["plan"]]
    feats = np.stack([route_features(p) for p in passes])
    refs = df["hypothesis"].to_numpy().astype(np.int64)
    train = df["kind"].to_numpy() == 1
    sd = feats.std(axis=0)
    sd[sd < 1e-12] = 1.0
    observed = _stat(feats, refs, sd)
    rng = np.random.default_rng(0)
    null = np.stack([_stat(feats, rng.permutation(refs), sd) for _ in range(SHUFFLES)])
    print(f"# {args.scenario}: {len(df)} plans, {int(train.sum())} of them training\n")
    print("| feature | statistic | p |\n|---|---|---|")
    for j, name in enumerate(FEATURES):
        if np.all(sd[:, j] == 1.0):
            continue
        print(f"| {name} | {observed[j]:.2f} | {(null[:, j] >= observed[j]).mean():.3f} |")
    total = (null.sum(axis=1) >= observed.sum()).mean()
    print(f"| all | {observed.sum():.2f} | {total:.3f} |\n")
    routes = feats.shape[1]
    training = [(passes[k], int(refs[k])) for k in np.flatnonzero(train)]
    fitted = LearnedAdversary.fit(training)
    print(
        f"- held-out loss {fitted.held_out:.4f} vs log |R| {math.log(routes):.4f}: model "
        f"{'kept' if fitted.model is not None else 'dropped (uniform)'}"
    )
    raw = LearnedAdversary.fit(training, check=False)
    named = np.array([int(np.argmax(raw.posterior(p))) for p in passes])
    test = np.bincount(named[~train], minlength=routes) / max(int((~train).sum()), 1)
    decoy = [float((named[train & (refs != r)] == r).mean()) for r in range(routes)]
    print(
        "- unchecked model, share of plans naming each route (chance "
        f"{1 / routes:.3f}): test {np.round(test, 3).tolist()}; "
        f"as a decoy {np.round(decoy, 3).tolist()}"
    )


if __name__ == "__main__":
    main()
