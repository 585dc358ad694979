"""How much a method's plans disclose: the ambush game of thesis §3.2 played many times.

:func:`evaluate` makes K *test plans* of a scenario with independent seeds and T *training plans*
per hypothesis "route h is the reference" (:func:`feint.evaluation.observers.swap_reference`), for
the adversary that knows the method (thesis §3.2, Problem 3). Every adversary of
:mod:`feint.evaluation.observers` then names a route on each test plan from what it sees with
detection
probability q (Assumption 2), and the report gives, per adversary:

* ``success`` — the mean over the test plans of P(top guess = reference), ties broken
  uniformly (a tie of k routes with the reference among them scores 1/k);
* ``low``, ``high`` — the 95 % Wilson score interval (:func:`wilson_interval`) of that mean on
  the K test plans found, with the fractional tie scores counted as their sum of successes;
* ``chance`` = 1/|R|, ``ratio`` = success/chance and ``high_ratio`` = high/chance: an upper
  ratio below 1 + ε bounds what the adversary gains over guessing;
* ``entropy_bits`` — the mean entropy of its posterior over R, against ``max_entropy_bits`` =
  log2 |R|.

Plans run on the sweep machinery (:func:`feint.study.sweep.run_batches`): a local process pool, a
Dask cluster or this process, each plan with one worker so that plans run in parallel across
processes. With ``work`` every finished plan is stored at once as a Parquet part, and ``resume``
skips the plans already there, so a killed run loses no finished plan. Every plan goes through
:func:`feint.evaluation.check.check_plan`.

A method whose test plans are all identical is *deterministic*: it plays a pure strategy, which
an adversary who knows the method reads off entirely (thesis §3.2); the report says so.
"""

from __future__ import annotations

import csv
import functools
import hashlib
import io
import json
import logging
import math
import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from feint.core import clock
from feint.core.errors import FeintError
from feint.core.plan import Plan, plan_from_dict
from feint.core.scenario import Scenario, scenario_from_dict, scenario_to_dict
from feint.evaluation.compare import markdown_cell
from feint.evaluation.observers import (
    ADVERSARIES,
    STATIC_ADVERSARIES,
    BayesAdversary,
    LearnedAdversary,
    Passes,
    ambush_success,
    check_q,
    entropy_bits,
    plan_passes,
    see,
    swap_reference,
)

log = logging.getLogger(__name__)

#: Training plans per hypothesis by default: with |R| = 3 and K = 100 test plans that is 190
#: plans, enough for the logistic regression's ten coefficients.
DEFAULT_TRAIN = 30
DEFAULT_PLANS = 100
#: Folds of the cross-validation behind ``balanced``.
FOLDS = 5
#: Seconds for deciding the game's flights beside a report.
GAME_TIME_S = 60.0
#: z of the two-sided 95 % interval.
Z95 = 1.959963984540054
TEST, TRAIN = 0, 1
# store index of a plan: tests 0..K-1, training plans of hypothesis h from (h + 1) * _BLOCK
_BLOCK = 1_000_000

Planner = Callable[[Scenario, int], "Plan | None"]

COLUMNS = [
    "adversary",
    "success",
    "low",
    "high",
    "balanced",
    "chance",
    "ratio",
    "high_ratio",
    "entropy_bits",
    "max_entropy_bits",
]


def wilson_interval(successes: float, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a proportion ``successes / n``.

    ``successes`` may be fractional (a sum of tie-broken scores): the interval is that of the
    proportion p̂ = successes / n, ``(p̂ + z²/2n ± z √(p̂(1-p̂)/n + z²/4n²)) / (1 + z²/n)``,
    clipped to [0, 1]; ``(0, 1)`` for n = 0.

    Examples
    --------
    >>> [round(v, 4) for v in wilson_interval(0, 5)]
    [0.0, 0.4345]
    >>> [round(v, 4) for v in wilson_interval(5, 5)]
    [0.5655, 1.0]
    """
    if n <= 0:
        return 0.0, 1.0
    p = min(1.0, max(0.0, successes / n))
    z2 = z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z / (1 + z2 / n) * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def plan_seed(seed: int, kind: int, hypothesis: int, index: int) -> int:
    """The seed of one plan: a function of the master seed, test/training, hypothesis and index
    only (``SeedSequence(entropy=seed, spawn_key=(kind, hypothesis, index))``)."""
    ss = np.random.SeedSequence(entropy=seed, spawn_key=(kind, hypothesis, index))
    return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))


def sight_seed(seed: int, kind: int, hypothesis: int, index: int) -> np.random.Generator:
    """The generator of the observers' draws (q < 1) on one plan."""
    return np.random.default_rng(
        np.random.SeedSequence(entropy=seed, spawn_key=(2, kind, hypothesis, index))
    )


@dataclass(frozen=True)
class Job:
    """One plan to make: test (``kind`` 0, the true reference) or training (``kind`` 1, under
    ``hypothesis``), the ``number``-th of its kind, stored under ``index``."""

    kind: int
    hypothesis: int
    number: int

    @property
    def index(self) -> int:
        if self.kind == TEST:
            return self.number
        return (self.hypothesis + 1) * _BLOCK + self.number


@dataclass(frozen=True)
class _Setup:
    """What a worker needs to make plans: plain data (a scenario pickles as its mapping)."""

    scenario: dict[str, Any]
    method: str
    options: dict[str, Any]
    seed: int
    planner: Planner | None = None
    # the scenario itself when running in this process (no pickling, no re-parsing)
    local: Scenario | None = field(default=None, compare=False)


@functools.lru_cache(maxsize=4)
def _scenario_of(text: str) -> Scenario:
    return scenario_from_dict(json.loads(text))


def _method_options(
    method: str, names: Sequence[str], seed: int, given: Mapping[str, Any]
) -> dict[str, Any]:
    """The options of one plan: its seed and one worker where the method takes them, and the
    options the caller gave (a method that refuses one raises :class:`FeintError`)."""
    out = dict(given)
    if "seed" in names:
        out["seed"] = seed
    if "workers" in names:
        out["workers"] = 1
    return out


def run_jobs(setup: _Setup, batch: Sequence[Job]) -> list[dict[str, Any]]:
    """Make the plans of ``batch`` one after the other (a top-level function, for process
    pools and Dask); each row holds the plan as JSON and what :func:`check_plan` found."""
    from feint.core.graph import build_graph
    from feint.evaluation.check import check_plan
    from feint.planning.methods import get_method
    from feint.planning.methods import plan as method_plan

    base = setup.local if setup.local is not None else _scenario_of(json.dumps(setup.scenario))
    names = get_method(setup.method).params.names() if setup.planner is None else ()
    rows = []
    for job in batch:
        sc = swap_reference(base, job.hypothesis)
        graph = build_graph(sc)
        seed = plan_seed(setup.seed, job.kind, job.hypothesis, job.number)
        t0 = clock.now()
        if setup.planner is not None:
            found = setup.planner(sc, seed)
            status = "feasible" if found is not None else "not_found"
        else:
            opts = _method_options(setup.method, names, seed, setup.options)
            try:
                res = method_plan(sc, setup.method, graph, **opts)
            except FeintError as exc:
                if job.kind == TEST:
                    raise
                # a hypothesis the method cannot take (e.g. the recursive method's stages
                # around a swapped reference): no training plan under it, as the report says
                res = None
                status = f"refused: {exc}"
            if res is not None:
                status = str(res.status)
            found = res.plan if res is not None and res.status.has_plan else None
        wall = clock.now() - t0
        valid = feasible = False
        if found is not None:
            report = check_plan(sc, found, graph)
            valid = report.valid
            feasible = bool(found.feasible)
        rows.append(
            {
                "index": job.index,
                "kind": job.kind,
                "hypothesis": job.hypothesis,
                "number": job.number,
                "seed": seed,
                "status": status,
                "found": found is not None,
                "feasible": feasible,
                "valid": valid,
                "wall_s": wall,
                "plan": found.to_json() if found is not None else "",
            }
        )
    return rows


def _provenance(setup: _Setup, q: float) -> dict[str, Any]:
    """What a stored plan depends on besides its index: the planners' random streams, the
    scenario, method, options, master seed and planner (not K, T or q: the plans do not depend
    on them, so a resumed run may ask for more plans or another q)."""
    from feint.planning.randomized.anneal import STREAM as DECEPTIVE_STREAM
    from feint.planning.randomized.paths import STREAM

    planner = setup.planner
    key = {
        "scenario": setup.scenario,
        "method": setup.method,
        "options": {k: repr(v) for k, v in sorted(setup.options.items())},
        "seed": setup.seed,
        "planner": None if planner is None else f"{planner.__module__}.{planner.__qualname__}",
    }
    digest = hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:16]
    return {"stream": STREAM, "deceptive_stream": DECEPTIVE_STREAM, "spec": digest}


def _check_count(name: str, value: Any, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value < _BLOCK:
        raise FeintError(name, f"must be an integer in {low}..{_BLOCK - 1}, got {value!r}")
    return value


def evaluate(
    scenario: Scenario,
    method: str = "randomized",
    *,
    plans: int = DEFAULT_PLANS,
    train: int = DEFAULT_TRAIN,
    time_limit: float | None = None,
    q: float = 1.0,
    seed: int = 0,
    workers: int | None = 1,
    scheduler: str | None = None,
    work: str | Path | None = None,
    resume: bool = False,
    planner: Planner | None = None,
    options: Mapping[str, Any] | None = None,
    progress: Callable[[int, int], None] | None = None,
    game: bool | None = None,
) -> dict[str, Any]:
    """Play the ambush game of thesis §3.2 against a method's plans and report each adversary.

    Parameters
    ----------
    scenario : Scenario
        The mission; it needs at least one deception route.
    method : str
        The planning method (``feint methods``); ignored when ``planner`` is given.
    plans : int
        K, the test plans (true reference), each with its own seed.
    train : int
        T, the training plans per hypothesis for the learned and bayes adversaries (0: they stay
        uniform).
    time_limit : float or None
        Passed to the method as ``time_limit`` when given.
    q : float
        Per-pass detection probability of Assumption 2, in (0, 1].
    seed : int
        Master seed: plan k's seed is :func:`plan_seed` (seed, kind, hypothesis, k).
    workers : int or None
        Local processes (None: all cores); 1 runs in this process.
    scheduler : str or None
        A Dask scheduler ``tcp://host:port`` instead of local processes.
    work : path or None
        Folder that keeps finished plans (Parquet parts); a temporary one if None.
    resume : bool
        Skip the plans already in ``work``.
    planner : callable or None
        ``planner(scenario, seed) -> Plan | None`` instead of a method; a top-level function
        when plans run in other processes.
    options : mapping or None
        Further options of the method (``iterations``, ...).
    progress : callable or None
        ``progress(done, total)`` after each plan.
    game : bool or None
        Report the exact game's value for the same q beside the adversaries (:func:`game_beside`):
        True requires it, False skips it, None (default) solves it when the scenario's game
        can be enumerated.

    Returns
    -------
    dict
        The report (docs/formats.md §5): header fields and ``adversaries``, one row each.

    Raises
    ------
    FeintError
        Bad input, naming the option (``--plans``, ``--q``, ...).
    """
    plans = _check_count("--plans", plans, 1)
    train = _check_count("--train", train, 0)
    q = check_q(q, "--q")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise FeintError("--seed", f"must be an integer >= 0, got {seed!r}")
    if workers is not None:
        _check_count("--workers", workers, 1)
    if scheduler is not None and not scheduler.startswith("tcp://"):
        raise FeintError("--scheduler", f"expected tcp://HOST:PORT, got {scheduler!r}")
    if time_limit is not None and not time_limit > 0:
        raise FeintError("--time-limit", f"must be > 0, got {time_limit!r}")
    routes = scenario.routes()
    if len(routes) < 2 or not scenario.reference_route:
        raise FeintError("scenario", "needs a reference and at least one deception route")
    given = dict(options or {})
    if time_limit is not None:
        given["time_limit"] = float(time_limit)
    if planner is None:
        from feint.planning.methods import get_method, make_params

        names = get_method(method).params.names()
        if "q" in names:
            given.setdefault("q", q)  # the game method plays the game of the q observed
        make_params(method, **_method_options(method, names, 0, given))  # fails before any plan
    yardstick = game_beside(scenario, q, game)  # before any plan: --game fails at once
    in_process = scheduler is None and workers == 1
    setup = _Setup(
        scenario_to_dict(scenario),
        method if planner is None else "planner",
        given,
        seed,
        planner,
        scenario if in_process else None,
    )
    n_routes = len(routes)
    wanted = [Job(TEST, 0, k) for k in range(plans)] + [
        Job(TRAIN, h, k) for h in range(n_routes) for k in range(train)
    ]
    t_start = clock.now()
    from feint.study.sweep import open_store, run_batches

    with tempfile.TemporaryDirectory(prefix="feint-evaluate-") as scratch:
        origin = _provenance(setup, q)
        store, done = open_store(work or scratch, origin, resume=resume, option="--work")
        todo = [j for j in wanted if j.index not in done]
        run_batches(
            functools.partial(run_jobs, setup),
            [[j] for j in todo],
            store,
            origin,
            workers=workers,
            scheduler=scheduler,
            progress=progress,
            finished=len(wanted) - len(todo),
            total=len(wanted),
            in_process=in_process,
        )
        rows = _read_rows(store, {j.index for j in wanted})
    report = _report(scenario, setup, rows, plans, train, q, seed)
    report["game"] = yardstick
    report["cost"]["ran"] = len(todo)
    report["cost"]["skipped"] = len(wanted) - len(todo)
    report["cost"]["elapsed_s"] = clock.now() - t_start
    return report


def balanced_success(
    training: Sequence[tuple[Passes, int]], routes: int, q: float, seed: int
) -> dict[str, float]:
    """Each adversary's success averaged over the hypotheses, on the training plans: every
    plan of hypothesis h scored against h, by an adversary fitted without it (``FOLDS``-fold
    cross-validation; the static ones need no fit). The test plans all have the scenario's
    reference, so a trained adversary's choice on an observation that tells nothing (say,
    nothing seen) scores all or nothing there; averaged over the hypotheses it scores its
    worth, as the game's player two does (:func:`game_beside`). NaN without two training
    plans."""
    out = dict.fromkeys(ADVERSARIES, float("nan"))
    if len(training) < 2:
        return out
    per: dict[str, list[list[float]]] = {a: [[] for _ in range(routes)] for a in ADVERSARIES}
    for seen, h in training:
        for name, fn in STATIC_ADVERSARIES.items():
            per[name][h].append(ambush_success(fn(seen, q), h))
    folds = min(FOLDS, len(training))
    for f in range(folds):
        fit = [t for k, t in enumerate(training) if k % folds != f]
        held = [t for k, t in enumerate(training) if k % folds == f]
        learned = LearnedAdversary.fit(fit, seed=seed)
        bayes = BayesAdversary.fit(fit, routes)
        for seen, h in held:
            per["learned"][h].append(ambush_success(learned.posterior(seen, q), h))
            per["bayes"][h].append(ambush_success(bayes.posterior(seen, q), h))
    for a in ADVERSARIES:
        means = [float(np.mean(v)) for v in per[a] if v]
        out[a] = float(np.mean(means)) if means else float("nan")
    return out


def game_beside(scenario: Scenario, q: float, want: bool | None = None) -> dict[str, Any]:
    """The yardstick of the report: the exact game of thesis §3.2
    (:func:`feint.planning.game.solve_game`) on the scenario's own flights for the same q,
    with the reference drawn uniformly as the report's balanced hypotheses have it — with one agent
    the game of passes, whose observer sees what this report's observers see (each pass with
    probability q, with its time and direction), else the game of seen edge sets
    (``observe="auto"``). Its value is the least any planner discloses to a player two who knows the
    planner's mixture; the adversaries' ``balanced`` success sits beside it.

    ``want`` None skips a game too large to enumerate (``{"skipped": reason}``); True raises."""
    from feint.planning.game.equilibrium import solve_game
    from feint.planning.game.errors import GameUnsolved

    if want is False:
        return {"skipped": "not asked for (--no-game)"}
    try:
        game = solve_game(scenario, q=q, observe="auto", prior="uniform", time_limit=GAME_TIME_S)
    except (FeintError, GameUnsolved) as exc:
        if want:
            raise
        return {"skipped": str(exc)}
    return game.summary().to_dict()


def _read_rows(store: Any, wanted: set[int]) -> list[dict[str, Any]]:
    if not store.parts():
        return []
    df = store.read()
    return [r for r in df.to_dict("records") if int(r["index"]) in wanted]


def _report(
    scenario: Scenario,
    setup: _Setup,
    rows: list[dict[str, Any]],
    plans: int,
    train: int,
    q: float,
    seed: int,
) -> dict[str, Any]:
    """The report from the stored plans: the adversaries fitted and scored."""
    from feint.core.graph import build_graph

    graph = build_graph(scenario)
    n_routes = len(scenario.routes())

    def seen_of(r: dict[str, Any]) -> tuple[Plan, Passes]:
        p = plan_from_dict(json.loads(r["plan"]))
        passes = plan_passes(scenario, p, graph)
        rng = sight_seed(seed, int(r["kind"]), int(r["hypothesis"]), int(r["number"]))
        return p, see(passes, q, rng)

    rows = sorted(rows, key=lambda r: int(r["index"]))
    tests = [r for r in rows if int(r["kind"]) == TEST]
    trains = [r for r in rows if int(r["kind"]) == TRAIN]
    t0 = clock.now()
    training = [(seen_of(r)[1], int(r["hypothesis"])) for r in trains if r["found"]]
    learned = LearnedAdversary.fit(training, seed=seed)
    bayes = BayesAdversary.fit(training, n_routes)
    balanced = balanced_success(training, n_routes, q, seed)
    fit_s = clock.now() - t0
    found = [r for r in tests if r["found"]]
    scores: dict[str, list[float]] = {a: [] for a in ADVERSARIES}
    ent: dict[str, list[float]] = {a: [] for a in ADVERSARIES}
    walks: set[str] = set()
    for r in found:
        p, seen = seen_of(r)
        walks.add(
            json.dumps([[(w.node, w.arrive, w.depart) for w in a.waypoints] for a in p.agents])
        )
        post = {name: fn(seen, q) for name, fn in STATIC_ADVERSARIES.items()}
        post["learned"] = learned.posterior(seen, q)
        post["bayes"] = bayes.posterior(seen, q)
        for a in ADVERSARIES:
            scores[a].append(ambush_success(post[a]))
            ent[a].append(entropy_bits(post[a]))
    chance = 1.0 / n_routes
    table = []
    for a in ADVERSARIES:
        n = len(scores[a])
        success = float(np.mean(scores[a])) if n else float("nan")
        low, high = wilson_interval(float(np.sum(scores[a])), n)
        table.append(
            {
                "adversary": a,
                "success": success,
                "low": low if n else float("nan"),
                "high": high if n else float("nan"),
                "balanced": balanced[a],
                "chance": chance,
                "ratio": success / chance,
                "high_ratio": high / chance if n else float("nan"),
                "entropy_bits": float(np.mean(ent[a])) if n else float("nan"),
                "max_entropy_bits": math.log2(n_routes),
            }
        )
    deterministic = len(found) >= 2 and len(walks) == 1
    return {
        "scenario": scenario.name,
        "method": setup.method,
        "options": {k: v for k, v in setup.options.items() if k != "time_limit"},
        "time_limit": setup.options.get("time_limit"),
        "plans": plans,
        "found": len(found),
        "train": train,
        "training_found": len(training),
        "training_found_by_hypothesis": [
            sum(1 for _, h in training if h == k) for k in range(n_routes)
        ],
        "routes": n_routes,
        "q": q,
        "seed": seed,
        "feasible_share": sum(bool(r["feasible"]) for r in tests) / plans,
        "valid_share": sum(bool(r["valid"]) for r in tests) / plans,
        "training_valid_share": (
            sum(bool(r["valid"]) for r in trains) / len(trains) if trains else float("nan")
        ),
        "deterministic": deterministic,
        "strategy": (
            "pure (all test plans identical)"
            if deterministic
            else "mixed"
            if len(found) >= 2
            else "unknown (fewer than two test plans)"
        ),
        "cost": {
            "test_wall_s": float(sum(r["wall_s"] for r in tests)),
            "train_wall_s": float(sum(r["wall_s"] for r in trains)),
            "fit_wall_s": fit_s,
            "plans_made": len(rows),
        },
        "adversaries": table,
    }


# ---------------------------------------------------------------------------------------------
# Output


def _cell(v: Any) -> str:
    return markdown_cell(v, false="no")


def to_markdown(report: dict[str, Any]) -> str:
    """The report as Markdown: a summary list, then one table row per adversary."""
    c = report["cost"]
    lines = [
        f"# {report['scenario']}: {report['method']}"
        + "".join(f" --{k.replace('_', '-')} {v}" for k, v in report["options"].items())
        + f", {report['plans']} test plans"
        + (f", {report['time_limit']:g} s each" if report["time_limit"] else ""),
        "",
        f"- found: {report['found']} of {report['plans']}, feasible share "
        f"{_cell(report['feasible_share'])}, valid share {_cell(report['valid_share'])}",
        f"- training plans: {report['training_found']} of {report['train'] * report['routes']} "
        f"({report['train']} per hypothesis, {report['routes']} routes; found per hypothesis "
        f"{report['training_found_by_hypothesis']})",
        f"- detection probability q = {_cell(report['q'])}, seed {report['seed']}",
        f"- strategy: {report['strategy']}"
        + (
            " — a deterministic method plays a pure strategy: an adversary who knows the "
            "method knows the plan"
            if report["deterministic"]
            else ""
        ),
        f"- cost: test plans {c['test_wall_s']:.1f} s, training plans {c['train_wall_s']:.1f} s, "
        f"fitting {c['fit_wall_s']:.2f} s, {c['plans_made']} plans",
        _game_line(report.get("game")),
        "",
        "| " + " | ".join(COLUMNS) + " |",
        "|" + "---|" * len(COLUMNS),
    ]
    lines += ["| " + " | ".join(_cell(r[k]) for k in COLUMNS) + " |" for r in report["adversaries"]]
    return "\n".join(lines) + "\n"


def _game_line(game: dict[str, Any] | None) -> str:
    if not game:
        return "- game value: not computed"
    if "skipped" in game:
        return f"- game value: not computed ({game['skipped']})"
    seen = "passes with times" if game.get("observe") == "passes" else "seen edge sets"
    return (
        f"- game value (thesis §3.2, exact): {_cell(game['value'])} at q = {_cell(game['q'])} on "
        f"{seen} — the least any planner discloses to a player two who knows its mixture; "
        f"compare the `balanced` column ({game['strategies']} pure strategies of player one; "
        "`feint game`)"
    )


HEADER = [
    "scenario",
    "method",
    "plans",
    "found",
    "feasible_share",
    "valid_share",
    "q",
    "deterministic",
]


def to_csv(report: dict[str, Any]) -> str:
    """One CSV row per adversary, with the report's header fields repeated."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=[*HEADER, "game_value", *COLUMNS])
    w.writeheader()
    value = (report.get("game") or {}).get("value")
    for r in report["adversaries"]:
        w.writerow({**{k: report[k] for k in HEADER}, "game_value": value, **r})
    return buf.getvalue()


def to_json(report: dict[str, Any]) -> str:
    """The report as JSON (NaN as null)."""
    from feint.core.plan import _json_safe

    return json.dumps(_json_safe(report), indent=2, allow_nan=False) + "\n"


__all__ = [
    "COLUMNS",
    "DEFAULT_PLANS",
    "DEFAULT_TRAIN",
    "Job",
    "balanced_success",
    "evaluate",
    "game_beside",
    "plan_seed",
    "run_jobs",
    "to_csv",
    "to_json",
    "to_markdown",
    "wilson_interval",
]
