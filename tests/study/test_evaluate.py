"""feint.study.ambush: the ambush game over many plans (thesis §3.2, Problem 3), its interval and
its resumable store, and the ``feint evaluate`` command."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from feint.core.errors import FeintError
from feint.core.graph import build_graph
from feint.core.plan import Plan
from feint.core.report import Report
from feint.core.scenario import Scenario, load_scenario
from feint.evaluation.observers import LearnedAdversary, plan_passes, swap_reference
from feint.planning.game.report import GameSummary
from feint.study.ambush import evaluate, wilson_interval
from feint.study.ambush_report import EvaluationReport, GameSkipped
from tests.conftest import make_plan, run_cli


def _fly(scenario: Scenario, routes: list[tuple[str, ...]]) -> Plan:
    """One agent flies ``routes`` one after the other, each in the order given (jumps between
    routes are no route edge, so unobserved)."""
    speed = scenario.agents[0].speed
    stops: list[tuple[str, float, float]] = []
    t = 0.0
    for route in routes:
        for n in route:
            if stops:
                (x0, y0), (x1, y1) = scenario.nodes[stops[-1][0]], scenario.nodes[n]
                t += math.hypot(x1 - x0, y1 - y0) / speed
            stops.append((n, t, t))
    return make_plan(scenario, [stops])


def leaky_planner(scenario: Scenario, seed: int) -> Plan:
    """A planted leak: one agent flies the reference first, then the deception routes in a
    random order and orientation."""
    rng = np.random.default_rng(seed)
    routes = [r for _, r in scenario.routes()]
    order = [routes[0]] + [routes[1 + int(i)] for i in rng.permutation(len(routes) - 1)]
    return _fly(
        scenario,
        [
            tuple(route) if k == 0 or rng.random() < 0.5 else tuple(reversed(route))
            for k, route in enumerate(order)
        ],
    )


def fair_planner(scenario: Scenario, seed: int) -> Plan:
    """No leak: one agent flies every route of R in a random order and orientation."""
    rng = np.random.default_rng(seed)
    routes = [r for _, r in scenario.routes()]
    order = [routes[int(i)] for i in rng.permutation(len(routes))]
    return _fly(
        scenario,
        [tuple(route) if rng.random() < 0.5 else tuple(reversed(route)) for route in order],
    )


def numbers(report: EvaluationReport) -> dict[str, Any]:
    """The report without its wall times."""
    return {k: v for k, v in report.to_dict().items() if k != "cost"}


def test_wilson_interval_on_small_counts() -> None:
    """Hand-checked: 0 of 5 → [0, z²/(n + z²)] = [0, 0.4345]; 5 of 5 → [n/(n + z²), 1]."""
    lo, hi = wilson_interval(0, 5)
    assert lo == 0.0 and hi == pytest.approx(3.8415 / 8.8415, abs=1e-4)
    lo, hi = wilson_interval(5, 5)
    assert lo == pytest.approx(5 / 8.8415, abs=1e-4) and hi == 1.0
    lo, hi = wilson_interval(2.5, 5)  # fractional tie scores: symmetric about one half
    assert lo + hi == pytest.approx(1.0)
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_learned_adversary_detects_a_planted_leak() -> None:
    """The adversary that watched the method plan every hypothesis names the reference of the
    leaky planner (always flown first) on nearly every test plan."""
    sc = load_scenario("flight-field")
    report = evaluate(sc, plans=10, train=6, planner=leaky_planner, seed=3)
    learned = report.score_of("learned")
    assert report.found == 10 and report.routes == 3
    assert learned.success >= 0.9
    assert learned.chance == pytest.approx(1 / 3)
    assert learned.max_entropy_bits == pytest.approx(math.log2(3))


def test_no_leak_stays_at_chance() -> None:
    """Against a planner that treats every route alike, the static adversaries score exactly
    chance and the learned one's interval holds chance."""
    sc = load_scenario("flight-field")
    report = evaluate(sc, plans=12, train=5, planner=fair_planner, seed=0)
    learned = report.score_of("learned")
    assert report.score_of("coverage").success == pytest.approx(1 / 3)
    assert report.score_of("order").success == pytest.approx(1 / 3)
    assert learned.low <= 1 / 3 <= learned.high


def _training(planner: Any, per: int) -> list[tuple[Any, int]]:
    sc = load_scenario("flight-field")
    graph = build_graph(sc)
    return [
        (plan_passes(sc, planner(swap_reference(sc, h), 100 * h + k), graph), h)
        for h in range(3)
        for k in range(per)
    ]


@pytest.mark.parametrize("per", [5, 30])
def test_learned_adversary_bets_only_on_what_held_out_plans_confirm(per: int) -> None:
    """On plans with no tell, the fitted odds predict held-out plans worse than the uniform
    guess (held-out loss >= log 3), so the adversary is uniform: every route tied. Its model,
    kept without that check, would still name several routes — per-route standardisation keeps
    it from keying on what a route is — but by noise."""
    training = _training(fair_planner, per)
    model = LearnedAdversary.fit(training)
    assert model.model is None and model.held_out >= math.log(3)
    sc = load_scenario("flight-field")
    graph = build_graph(sc)
    tests = [plan_passes(sc, fair_planner(sc, 1000 + k), graph) for k in range(12)]
    assert all(np.allclose(model.posterior(p), 1 / 3) for p in tests)
    raw = LearnedAdversary.fit(training, check=False)
    assert raw.model is not None
    assert len({int(np.argmax(raw.posterior(p))) for p in tests}) > 1


def test_a_hypothesis_with_one_plan_does_not_turn_the_check_off() -> None:
    """Hypothesis 2 with a single training plan stays in every fitting part; the others are
    validated, and the tell-less model is dropped as with full training."""
    training = _training(fair_planner, 5)
    thin = [t for t in training if t[1] != 2] + [next(t for t in training if t[1] == 2)]
    model = LearnedAdversary.fit(thin)
    assert math.isfinite(model.held_out) and model.model is None
    assert math.isnan(LearnedAdversary.fit(_training(fair_planner, 1)).held_out)


def test_learned_adversary_keeps_a_confirmed_tell() -> None:
    """The planted leak predicts held-out plans almost surely: the model is kept."""
    model = LearnedAdversary.fit(_training(leaky_planner, 6))
    assert model.model is not None and model.held_out < 0.1


def test_rows_reproducible_by_seed_and_resume_skips(tmp_path: Path) -> None:
    """Two runs with one seed give the same numbers (q < 1 included); a resumed run with one
    more test plan makes only that plan, and its numbers match a fresh run's."""
    sc = load_scenario("flight-field")
    kw: dict[str, Any] = {"plans": 3, "train": 2, "planner": leaky_planner, "q": 0.7, "seed": 5}
    a, b = evaluate(sc, **kw), evaluate(sc, **kw)
    assert numbers(a) == numbers(b)
    # flight-field's 36 route edges: the game is not enumerated, and the report says why
    assert isinstance(a.game, GameSkipped) and "up to" in a.game.skipped
    assert "game value: not computed" in a.to_markdown()
    work = tmp_path / "work"
    first = evaluate(sc, **kw, work=work)
    assert first.cost.ran == 3 + 3 * 2 and numbers(first) == numbers(a)
    more = evaluate(sc, **{**kw, "plans": 4}, work=work, resume=True)
    assert more.cost.ran == 1 and more.cost.skipped == 9
    assert numbers(more) == numbers(evaluate(sc, **{**kw, "plans": 4}))
    assert "| learned |" in more.to_markdown() and more.to_csv().count("\n") == 7
    # the same plans made in a process pool (the planner pickled by reference)
    assert numbers(evaluate(sc, **kw, workers=2)) == numbers(a)


run = run_cli


def test_cli_bad_q_is_one_line_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    """Bad input is one line naming the option (the library names the parameter, ``q``; the
    command line shows it as its flag)."""
    code, _, err = run(["evaluate", "toy-game", "--q", "2"], capsys)
    assert code == 2 and err.count("\n") == 1
    assert err.startswith("feint: error: --q: detection probability must be in (0, 1]")


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"plans": 0}, "plans"),
        ({"train": -1}, "train"),
        ({"q": 0.0}, "q"),
        ({"seed": -1}, "seed"),
        ({"workers": 0}, "workers"),
        ({"scheduler": "localhost:8786"}, "scheduler"),
        ({"time_limit": 0.0}, "time_limit"),
        ({"resume": True}, "resume"),
    ],
)
def test_bad_input_names_the_parameter(kwargs: dict[str, Any], field: str) -> None:
    """Each bad argument is refused before any plan, naming the Python parameter."""
    with pytest.raises(FeintError) as info:
        evaluate(load_scenario("toy-game"), planner=no_plan, **kwargs)
    assert info.value.field == field


def test_cli_tiny_evaluation_end_to_end(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The randomized method on toy-game, with an iteration budget (its plans a function of
    the seed alone): every plan passes check_plan, and the report names every adversary; milp,
    deterministic, plays a pure strategy and the report says so, and the adversary that knows
    it names the reference on every plan."""
    argv = ["evaluate", "toy-game", "--plans", "4", "--train", "2", "--iterations", "2000"]
    code, out, err = run([*argv, "--json", "--workers", "1"], capsys)
    assert code == 0, err
    report = json.loads(out)
    assert report["method"] == "randomized" and report["found"] == 4
    assert report["options"] == {"iterations": 2000} and report["time_limit"] is None
    assert report["valid_share"] == 1.0 and report["training_valid_share"] == 1.0
    # the yardstick beside: the exact game of passes on toy-game's one agent (q = 1: every walk
    # flies a route and at most one more edge, which names the route)
    assert report["game"]["value"] == pytest.approx(1.0, abs=1e-9)
    assert report["game"]["observe"] == "passes" and report["game"]["q"] == 1.0
    assert report["game"]["strategies"] == 10  # the walks of 4 m or less covering Y or Z
    code, out, err = run(
        [
            *("evaluate", "toy-game", "--method", "milp", "--plans", "2", "--train", "1"),
            *("--json", "--workers", "1", "--objective", "time"),
        ],
        capsys,
    )
    assert code == 0, err
    pure = json.loads(out)
    assert pure["deterministic"] is True and "pure" in pure["strategy"]
    assert pure["valid_share"] == 1.0
    assert {r["adversary"]: r["success"] for r in pure["adversaries"]}["learned"] == 1.0
    assert [r["adversary"] for r in report["adversaries"]] == [
        "coverage",
        "density",
        "order",
        "timing",
        "learned",
        "bayes",
    ]
    out_file = tmp_path / "report.md"
    code, _, err = run([*argv, "--workers", "1", "-o", str(out_file)], capsys)
    assert code == 0, err
    text = out_file.read_text()
    assert "| coverage |" in text and text.endswith(" |\n")
    assert "game value (thesis §3.2, exact): 1 at q = 1" in text
    code, out, err = run([*argv, "--workers", "1", "--csv"], capsys)
    assert code == 0, err
    assert out.splitlines()[0].startswith("scenario,method,plans,found,") and out.count("\n") == 7


def test_cli_refuses_two_formats_and_workers_with_a_scheduler(
    capsys: pytest.CaptureFixture[str],
) -> None:
    for extra in (["--csv", "--json"], ["--workers", "1", "--scheduler", "tcp://127.0.0.1:1"]):
        code, _, err = run(["evaluate", "toy-game", *extra], capsys)
        assert code == 2 and err.count("\n") == 1, err
    assert err.startswith("feint: error: --workers: give workers or a scheduler, not both")
    with pytest.raises(FeintError, match="^workers: give workers or a scheduler"):
        evaluate(load_scenario("toy-game"), plans=2, workers=1, scheduler="tcp://127.0.0.1:1")


def no_plan(scenario: Scenario, seed: int) -> Plan | None:
    """A planner that never finds a plan."""
    return None


def test_no_test_plan_found() -> None:
    """Nothing found: the counts say so, the rates are undefined (null in JSON)."""
    report = evaluate(load_scenario("toy-game"), plans=2, train=1, planner=no_plan)
    assert report.found == 0 and report.feasible_share == 0.0
    assert all(math.isnan(r.success) for r in report.adversaries)
    assert json.loads(report.to_json())["adversaries"][0]["success"] is None


def test_the_report_is_typed_and_keeps_its_json_fields() -> None:
    """A frozen :class:`Report`: its JSON has the fields of docs/formats.md §5, in order, and
    its Markdown a heading, the summary and the table of adversaries."""
    import dataclasses

    report = evaluate(load_scenario("toy-game"), plans=2, train=1, planner=route_only_planner)
    assert isinstance(report, Report) and isinstance(report.game, GameSummary)
    with pytest.raises(dataclasses.FrozenInstanceError):
        report.found = 0  # type: ignore[misc]
    data = json.loads(report.to_json())
    assert list(data) == [
        *("scenario", "method", "options", "time_limit", "plans", "found", "train"),
        *("training_found", "training_found_by_hypothesis", "routes", "q", "seed"),
        *("feasible_share", "valid_share", "training_valid_share", "deterministic"),
        *("strategy", "cost", "adversaries", "game"),
    ]
    assert list(data["cost"]) == [
        *("test_wall_s", "train_wall_s", "fit_wall_s", "plans_made", "ran", "skipped"),
        "elapsed_s",
    ]
    assert data["cost"]["ran"] == 2 + 2 * 1 and data["routes"] == 2
    assert data["method"] == "planner" and data["deterministic"] is True
    text = report.to_markdown()
    assert text.startswith("# toy-game: planner, 2 test plans\n\n- found: 2 of 2")
    assert "| adversary | success | low | high | balanced |" in text
    assert report.score_of("coverage").success == 1.0
    with pytest.raises(KeyError):
        report.score_of("nobody")


def test_a_dask_cluster_gives_the_same_report(tmp_path: Path) -> None:
    """The default planner with an iteration budget (its plans a function of the seed alone),
    once in this process and once on a distributed.LocalCluster: the same numbers; every plan
    passes the checker."""
    from distributed import LocalCluster

    sc = load_scenario("charles-river")
    kw: dict[str, Any] = {"plans": 3, "train": 1, "seed": 2, "options": {"iterations": 8_000}}
    local = evaluate(sc, **kw, workers=1)
    with LocalCluster(
        n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        remote = evaluate(
            sc, **kw, workers=None, scheduler=cluster.scheduler_address, work=tmp_path / "w"
        )
    assert numbers(remote) == numbers(local)
    assert local.valid_share == 1.0 and local.training_valid_share == 1.0
    assert local.strategy == "mixed"


def test_a_hypothesis_the_method_refuses_leaves_no_training_plan() -> None:
    """The recursive method cannot stage urban-sample around a swapped reference (its source
    is then in no first stage): those hypotheses give no training plan, the report says so,
    and the evaluation goes on; fewer than two test plans say nothing about the strategy."""
    sc = load_scenario("urban-sample")
    report = evaluate(sc, "recursive", plans=1, train=1, workers=1)
    assert report.found == 1 and report.valid_share == 1.0
    assert report.training_found_by_hypothesis == (1, 0, 0, 0, 0, 0, 0)
    assert report.strategy.startswith("unknown")


def route_only_planner(scenario: Scenario, seed: int) -> Plan:
    """Flies the reference alone: what the observers see of it names it, unless nothing is
    seen."""
    return _fly(scenario, [tuple(scenario.reference_route)])


def test_bayes_and_balanced_on_the_game_of_one_route() -> None:
    """toy-game with the reference flown alone, q = 1/2, as in Game One: a route seen is named,
    nothing seen (probability 1/4) is a coin flip, so this planner discloses 7/8 — more than
    the 55/64 of the game of passes on toy-game's own walks, which the report gives beside.
    The static adversaries and the bayes adversary (player two of the game, on seen edge sets)
    are at 7/8 averaged over the hypotheses (``balanced``), each within sampling error. (On the
    test plans alone a trained adversary names one fixed route on "nothing seen", all or
    nothing there: why ``balanced`` exists.)"""
    sc = load_scenario("toy-game")
    report = evaluate(sc, plans=40, train=80, planner=route_only_planner, q=0.5, seed=1)
    # toy-game's own walks, each pass seen: 55/64 (docs/modelling.md)
    assert isinstance(report.game, GameSummary)
    assert report.game.value == pytest.approx(55 / 64, abs=1e-9)
    for name in ("coverage", "bayes"):
        assert report.score_of(name).balanced == pytest.approx(0.875, abs=0.08), name
    assert "| balanced |" in report.to_markdown()


def test_bayes_reads_a_leak_off_the_seen_edges() -> None:
    """The leaky planner flies every route of flight-field, so the edges seen tell nothing at
    q = 1 and the bayes adversary (edge sets only) stays at chance where the learned one, who
    sees order and time, names the reference."""
    sc = load_scenario("flight-field")
    report = evaluate(sc, plans=10, train=6, planner=leaky_planner, seed=3)
    assert report.score_of("bayes").success == pytest.approx(1 / 3, abs=1e-9)
    assert report.score_of("learned").balanced >= 0.8


def test_bayes_ties_whatever_the_counts() -> None:
    """Two hypotheses that always show the same observation tie, even when one found fewer
    training plans: the bayes adversary compares shares, not smoothed counts."""
    from feint.evaluation.observers import BayesAdversary, see

    sc = load_scenario("toy-game")
    passes = plan_passes(sc, _fly(sc, [tuple(sc.reference_route)]))
    nothing = see(passes, 1e-9, seed=0)  # nothing seen
    model = BayesAdversary.fit([(nothing, 0)] * 100 + [(nothing, 1)] * 99, 2)
    assert model.posterior(nothing).tolist() == [0.5, 0.5]
    # an observation no training plan showed tells nothing either
    assert model.posterior(passes).tolist() == [0.5, 0.5]
