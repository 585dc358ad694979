"""How much a method's plans disclose: the ambush game of thesis §3.2 played many times.

:func:`evaluate` makes K *test plans* of a scenario with independent seeds and T *training plans*
per hypothesis "route h is the reference" (:func:`feint.evaluation.observers.swap_reference`), for
the adversary that knows the method (thesis §3.2, Problem 3); :mod:`feint.study.ambush_plans`
makes them. Every adversary of :mod:`feint.evaluation.observers` then names a route on each test
plan from what it sees with detection probability q (Assumption 2), and the report
(:class:`feint.study.ambush_report.EvaluationReport`) gives, per adversary:

* ``success`` — the mean over the test plans of P(top guess = reference), ties broken
  uniformly (a tie of k routes with the reference among them scores 1/k);
* ``low``, ``high`` — the 95 % Wilson score interval (:func:`wilson_interval`) of that mean on
  the K test plans found, with the fractional tie scores counted as their sum of successes;
* ``chance`` = 1/|R|, ``ratio`` = success/chance and ``high_ratio`` = high/chance: an upper
  ratio below 1 + ε bounds what the adversary gains over guessing;
* ``entropy_bits`` — the mean entropy of its posterior over R, against ``max_entropy_bits`` =
  log2 |R|.

Plans run on the sweep machinery (:func:`feint.study.sweep.run_batches`): a local process pool, a
Dask cluster or this process, each plan on one CPU core so that plans run in parallel across
processes. With ``work`` every finished plan is stored at once as a Parquet part, and ``resume``
skips the plans already there, so a killed run loses no finished plan. Every plan goes through
:func:`feint.evaluation.check.check_plan`.

A method whose test plans are all identical is *deterministic*: it plays a pure strategy, which
an adversary who knows the method reads off entirely (thesis §3.2); the report says so.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from feint.core import clock
from feint.core.errors import FeintError
from feint.core.plan import Plan, plan_from_dict
from feint.core.scenario import Scenario, scenario_to_dict
from feint.evaluation.observers import (
    ADVERSARIES,
    FOLDS,
    STATIC_ADVERSARIES,
    BayesAdversary,
    LearnedAdversary,
    Passes,
    ambush_success,
    check_q,
    entropy_bits,
    plan_passes,
    see,
)
from feint.planning.game.report import GameSummary
from feint.study.ambush_plans import (
    TEST,
    TRAIN,
    Planner,
    PlanSetup,
    check_count,
    jobs,
    make_plans,
    plan_options,
    sight_seed,
)
from feint.study.ambush_report import (
    AdversaryScore,
    EvaluationCost,
    EvaluationReport,
    GameSkipped,
)

log = logging.getLogger(__name__)

#: Training plans per hypothesis by default: with |R| = 3 and K = 100 test plans that is 190
#: plans, enough for the logistic regression's ten coefficients.
DEFAULT_TRAIN = 30
DEFAULT_PLANS = 100
#: Seconds for deciding the game's flights beside a report.
GAME_TIME_S = 60.0
#: z of the two-sided 95 % interval.
Z95 = 1.959963984540054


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


def _checked(
    scenario: Scenario,
    plans: int,
    train: int,
    q: float,
    seed: int,
    workers: int | None,
    scheduler: str | None,
    time_limit: float | None,
    work: str | Path | None,
    resume: bool,
) -> tuple[int, int, float]:
    """(K, T, q) of an evaluation, every argument checked; :class:`FeintError` names the
    parameter at fault."""
    plans = check_count("plans", plans, 1)
    train = check_count("train", train, 0)
    q = check_q(q, "q")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise FeintError("seed", f"must be an integer >= 0, got {seed!r}")
    if workers is not None:
        check_count("workers", workers, 1)
        if scheduler is not None:
            raise FeintError("workers", "give workers or a scheduler, not both")
    if scheduler is not None and not scheduler.startswith("tcp://"):
        raise FeintError("scheduler", f"expected tcp://HOST:PORT, got {scheduler!r}")
    if time_limit is not None and not time_limit > 0:
        raise FeintError("time_limit", f"must be > 0, got {time_limit!r}")
    if resume and work is None:
        raise FeintError("resume", "needs a work folder to resume from")
    if len(scenario.routes()) < 2 or not scenario.reference_route:
        raise FeintError("scenario", "needs a reference and at least one deception route")
    return plans, train, q


def _method_given(
    method: str,
    planner: Planner | None,
    options: Mapping[str, Any] | None,
    q: float,
    time_limit: float | None,
) -> dict[str, Any]:
    """The options every plan gets, checked against the method's params before any plan."""
    given = dict(options or {})
    if time_limit is not None:
        given["time_limit"] = float(time_limit)
    if planner is None:
        from feint.planning.methods import get_method, make_params

        names = get_method(method).params.names()
        if "q" in names:
            given.setdefault("q", q)  # the game method plays the game of the q observed
        make_params(method, **plan_options(names, 0, given))  # fails before any plan
    return given


def evaluate(
    scenario: Scenario,
    method: str = "randomized",
    *,
    plans: int = DEFAULT_PLANS,
    train: int = DEFAULT_TRAIN,
    time_limit: float | None = None,
    q: float = 1.0,
    seed: int = 0,
    workers: int | None = None,
    scheduler: str | None = None,
    work: str | Path | None = None,
    resume: bool = False,
    planner: Planner | None = None,
    options: Mapping[str, Any] | None = None,
    progress: Callable[[int, int], None] | None = None,
    game: bool | None = None,
) -> EvaluationReport:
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
        Master seed: plan k's seed is :func:`~feint.study.ambush_plans.plan_seed` (seed, kind,
        hypothesis, k).
    workers : int or None
        The CPU cores the evaluation may use, one process per core, each plan on one core
        (None, the default: all this process may use); 1 runs in this process.
    scheduler : str or None
        A Dask scheduler ``tcp://host:port`` that makes the plans instead (``workers`` is then
        not used).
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
    EvaluationReport
        The report (docs/formats.md §5): the set-up, the plans found, one
        :class:`~feint.study.ambush_report.AdversaryScore` per adversary and the game beside.

    Raises
    ------
    FeintError
        Bad input, naming the parameter (``plans``, ``q``, ``workers``, ...).
    """
    plans, train, q = _checked(
        scenario, plans, train, q, seed, workers, scheduler, time_limit, work, resume
    )
    given = _method_given(method, planner, options, q, time_limit)
    yardstick = game_beside(scenario, q, game)  # before any plan: game=True fails at once
    in_process = scheduler is None and workers == 1
    name = method if planner is None else "planner"
    local = scenario if in_process else None
    setup = PlanSetup(scenario_to_dict(scenario), name, given, seed, planner, local)
    wanted = jobs(plans, train, len(scenario.routes()))
    t0 = clock.now()
    rows, ran = make_plans(
        setup,
        wanted,
        work=work,
        resume=resume,
        workers=workers,
        scheduler=scheduler,
        progress=progress,
        in_process=in_process,
    )
    report = score_plans(scenario, setup, rows, plans, train, q)
    skipped = len(wanted) - ran
    cost = dataclasses.replace(report.cost, ran=ran, skipped=skipped, elapsed_s=clock.now() - t0)
    return dataclasses.replace(report, game=yardstick, cost=cost)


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


def game_beside(
    scenario: Scenario, q: float, want: bool | None = None
) -> GameSummary | GameSkipped:
    """The yardstick of the report: the exact game of thesis §3.2
    (:func:`feint.planning.game.solve_game`) on the scenario's own flights for the same q,
    with the reference drawn uniformly as the report's balanced hypotheses have it — with one
    agent the game of passes, whose observer sees what this report's observers see (each pass
    with probability q, with its time and direction), else the game of seen edge sets
    (``observe="auto"``). Its value is the least any planner discloses to a player two who knows
    the planner's mixture; the adversaries' ``balanced`` success sits beside it.

    ``want`` None skips a game too large to enumerate, or without an answer within
    :data:`GAME_TIME_S` (:class:`GameSkipped`, with the reason); True raises."""
    from feint.planning.game.equilibrium import solve_game
    from feint.planning.game.errors import GameUnsolved

    if want is False:
        return GameSkipped("not asked for (game=False)")
    try:
        game = solve_game(scenario, q=q, observe="auto", prior="uniform", time_limit=GAME_TIME_S)
    except (FeintError, GameUnsolved) as exc:
        if want:
            raise
        return GameSkipped(str(exc))
    return game.summary()


# ---------------------------------------------------------------------------------------------
# Scoring the stored plans


def _seen(
    scenario: Scenario, graph: Any, row: Mapping[str, Any], q: float, seed: int
) -> tuple[Plan, Passes]:
    """A stored plan and the passes its observers see (their draws seeded by the plan's key)."""
    p = plan_from_dict(json.loads(row["plan"]))
    passes = plan_passes(scenario, p, graph)
    rng = sight_seed(seed, int(row["kind"]), int(row["hypothesis"]), int(row["number"]))
    return p, see(passes, q, rng)


def _walk(p: Plan) -> str:
    return json.dumps([[(w.node, w.arrive, w.depart) for w in a.waypoints] for a in p.agents])


def _adversary_scores(
    seen: Sequence[Passes],
    learned: LearnedAdversary,
    bayes: BayesAdversary,
    balanced: Mapping[str, float],
    routes: int,
    q: float,
) -> tuple[AdversaryScore, ...]:
    """Every adversary on the test plans seen: success, interval, entropy, against chance."""
    scores: dict[str, list[float]] = {a: [] for a in ADVERSARIES}
    ent: dict[str, list[float]] = {a: [] for a in ADVERSARIES}
    for s in seen:
        post = {name: fn(s, q) for name, fn in STATIC_ADVERSARIES.items()}
        post["learned"] = learned.posterior(s, q)
        post["bayes"] = bayes.posterior(s, q)
        for a in ADVERSARIES:
            scores[a].append(ambush_success(post[a]))
            ent[a].append(entropy_bits(post[a]))
    chance = 1.0 / routes
    nan = float("nan")
    table = []
    for a in ADVERSARIES:
        n = len(scores[a])
        success = float(np.mean(scores[a])) if n else nan
        low, high = wilson_interval(float(np.sum(scores[a])), n)
        table.append(
            AdversaryScore(
                adversary=a,
                success=success,
                low=low if n else nan,
                high=high if n else nan,
                balanced=balanced[a],
                chance=chance,
                ratio=success / chance,
                high_ratio=high / chance if n else nan,
                entropy_bits=float(np.mean(ent[a])) if n else nan,
                max_entropy_bits=math.log2(routes),
            )
        )
    return tuple(table)


def _strategy(found: int, walks: int) -> tuple[bool, str]:
    """(deterministic, the strategy in words) from the test plans found and their distinct
    walks."""
    if found < 2:
        return False, "unknown (fewer than two test plans)"
    if walks == 1:
        return True, "pure (all test plans identical)"
    return False, "mixed"


def score_plans(
    scenario: Scenario,
    setup: PlanSetup,
    rows: Sequence[Mapping[str, Any]],
    plans: int,
    train: int,
    q: float,
) -> EvaluationReport:
    """The report from the stored plans (in index order): the adversaries fitted on the
    training plans and scored on the test plans. The game beside is left to the caller."""
    from feint.core.graph import build_graph

    graph = build_graph(scenario)
    routes = len(scenario.routes())
    seed = setup.seed
    tests = [r for r in rows if int(r["kind"]) == TEST]
    trains = [r for r in rows if int(r["kind"]) == TRAIN]
    t0 = clock.now()
    training = [
        (_seen(scenario, graph, r, q, seed)[1], int(r["hypothesis"])) for r in trains if r["found"]
    ]
    learned = LearnedAdversary.fit(training, seed=seed)
    bayes = BayesAdversary.fit(training, routes)
    balanced = balanced_success(training, routes, q, seed)
    fit_s = clock.now() - t0
    found = [_seen(scenario, graph, r, q, seed) for r in tests if r["found"]]
    deterministic, strategy = _strategy(len(found), len({_walk(p) for p, _ in found}))
    return EvaluationReport(
        scenario=scenario.name,
        method=setup.method,
        options={k: v for k, v in setup.options.items() if k != "time_limit"},
        time_limit=setup.options.get("time_limit"),
        plans=plans,
        found=len(found),
        train=train,
        training_found=len(training),
        training_found_by_hypothesis=tuple(
            sum(1 for _, h in training if h == k) for k in range(routes)
        ),
        routes=routes,
        q=q,
        seed=seed,
        feasible_share=sum(bool(r["feasible"]) for r in tests) / plans,
        valid_share=sum(bool(r["valid"]) for r in tests) / plans,
        training_valid_share=(
            sum(bool(r["valid"]) for r in trains) / len(trains) if trains else float("nan")
        ),
        deterministic=deterministic,
        strategy=strategy,
        cost=EvaluationCost(
            test_wall_s=float(sum(r["wall_s"] for r in tests)),
            train_wall_s=float(sum(r["wall_s"] for r in trains)),
            fit_wall_s=fit_s,
            plans_made=len(rows),
        ),
        adversaries=_adversary_scores([s for _, s in found], learned, bayes, balanced, routes, q),
        game=GameSkipped("not computed"),
    )


__all__ = [
    "DEFAULT_PLANS",
    "DEFAULT_TRAIN",
    "EvaluationReport",
    "balanced_success",
    "evaluate",
    "game_beside",
    "score_plans",
    "wilson_interval",
]
