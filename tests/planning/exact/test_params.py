"""Every field of ``MilpParams`` and ``CpsatParams`` reaches the code it names
(`feint.core.params`): run through the method table (:func:`feint.planning.methods.plan`), each
changes what the run does or records, or reaches the call it configures (a spy on that call)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from feint.core import clock
from feint.core.params import CpsatParams, MilpParams
from feint.core.scenario import load_scenario
from feint.planning.methods import plan
from tests.conftest import cross_scenario


class Spy:
    """Wraps ``module.name``: records each call's arguments, then calls the real function."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch, module: Any, name: str) -> None:
        self.calls: list[tuple[tuple[Any, ...], dict[str, Any]]] = []
        real: Callable[..., Any] = getattr(module, name)

        def wrapper(*args: Any, **kw: Any) -> Any:
            self.calls.append((args, kw))
            return real(*args, **kw)

        monkeypatch.setattr(module, name, wrapper)


def test_every_field_is_tested() -> None:
    """The tests below cover the params classes as they are: a new field needs a test."""
    assert set(MilpParams.names()) == {
        "objective",
        "time_limit",
        "gap",
        "subtours",
        "formulation",
        "warm_start",
        "sum_bound",
        "write_model",
        "seed",
        "workers",
        "node_limit",
    }
    assert set(CpsatParams.names()) == {
        "objective",
        "time_limit",
        "gap",
        "warm_start",
        "write_model",
        "seed",
        "workers",
        "work_limit",
    }


def test_the_machine_free_limits_reach_the_solvers() -> None:
    """``node_limit`` (milp) stops HiGHS's branch and bound where the proof needs more nodes,
    the same on any machine; ``work_limit`` (cpsat) reaches CP-SAT's deterministic time; a
    limit that is not > 0 is refused naming the field."""
    from feint.core.errors import FeintError
    from feint.core.instances import euclidean_instance

    sc = euclidean_instance(10, agents=2, seed=1)
    limited = plan(sc, "milp", objective="time", node_limit=1, warm_start="none")
    full = plan(sc, "milp", objective="time", warm_start="none")
    assert limited.termination == "iteration_limit" and full.termination == "optimal"
    assert plan(sc, "cpsat", objective="time", work_limit=0.5).plan is not None
    with pytest.raises(FeintError, match=r"^node_limit: must be > 0"):
        MilpParams(node_limit=0)
    with pytest.raises(FeintError, match=r"^work_limit: must be > 0"):
        CpsatParams(work_limit=-1.0)


@pytest.mark.parametrize("method", ["milp", "cpsat"])
def test_objective_picks_the_problem(method: str) -> None:
    """``time`` minimises the largest airborne time (Problem 1), ``cost`` the largest route
    cost (Problem 2): on Fig 2-13 the two optima differ, and each is the other's worse."""
    sc = load_scenario("fig-2-13")
    time, cost = (plan(sc, method, objective=o) for o in ("time", "cost"))
    assert time.status == cost.status == "optimal"
    assert time.solver["objective_kind"] == "time" and cost.solver["objective_kind"] == "cost"
    assert time.plan is not None and cost.plan is not None
    assert time.objective == pytest.approx(time.plan.metrics["max_flight_time"])
    assert cost.objective == pytest.approx(cost.plan.metrics["max_route_cost"])
    assert cost.plan.metrics["max_flight_time"] >= time.objective - 1e-6  # type: ignore[operator]
    assert time.plan.metrics["max_route_cost"] >= cost.objective - 1e-6  # type: ignore[operator]


@pytest.mark.parametrize("method", ["milp", "cpsat"])
def test_time_limit_sets_the_deadlines(method: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """``time_limit`` is what the run's deadlines are computed from (its budget logic is
    `test_budget.py`'s); without it there is none."""
    import feint.planning.exact.prepare as prepare_mod

    spy = Spy(monkeypatch, prepare_mod, "deadlines")
    sc = cross_scenario()
    plan(sc, method, time_limit=7.5, warm_start="none")
    plan(sc, method, warm_start="none")
    assert [args[1] for args, _ in spy.calls] == [7.5, None]


def test_gap_reaches_highs_and_the_proof(monkeypatch: pytest.MonkeyPatch) -> None:
    """``gap`` is HiGHS's relative gap, and the one the plan is proved within."""
    import feint.planning.exact.milp as milp_mod

    spy = Spy(monkeypatch, milp_mod, "mip_cut_rounds")
    res = plan(cross_scenario(), "milp", gap=0.25, warm_start="none")
    assert [args[5] for args, _ in spy.calls] == [0.25]
    assert res.solver["gap_limit"] == 0.25


def test_gap_reaches_cpsat(monkeypatch: pytest.MonkeyPatch) -> None:
    """``gap`` is CP-SAT's ``relative_gap_limit``, and the one the plan is proved within."""
    import feint.planning.exact.cpsat as cpsat_mod

    spy = Spy(monkeypatch, cpsat_mod, "cpsat_solver")
    res = plan(cross_scenario(), "cpsat", gap=0.25, warm_start="none")
    assert [kw["gap"] for _, kw in spy.calls] == [0.25]
    assert res.solver["gap_limit"] == 0.25
    solver = cpsat_mod.cpsat_solver(seed=3, gap=0.25, workers=2, seconds=4.0, work_limit=1.5)
    p = solver.parameters
    assert (p.relative_gap_limit, p.random_seed, p.num_workers) == (0.25, 3, 2)
    assert (p.max_time_in_seconds, p.max_deterministic_time) == (4.0, 1.5)


def test_subtours_choose_the_elimination() -> None:
    """On the cross under Problem 2 the deception loop C-N-C pays for itself: without subtour
    elimination (``none``) the solution holds it detached and cannot be flown; ``cuts`` and
    ``flow`` return the same flyable optimum."""
    sc = cross_scenario()
    runs = {
        s: plan(sc, "milp", objective="cost", subtours=s, warm_start="none")
        for s in (
            "cuts",
            "flow",
            "none",
        )
    }
    assert runs["none"].status == "not_found" and runs["none"].solver["subtours_found"]
    assert runs["cuts"].status == runs["flow"].status == "optimal"
    assert runs["cuts"].objective == pytest.approx(runs["flow"].objective, rel=1e-6)
    assert runs["cuts"].solver["cuts_added"] > 0 and runs["flow"].solver["cuts_added"] == 0


def test_formulation_chooses_the_model() -> None:
    """``formulation`` picks the model that runs (``auto`` the directed one on the cross)."""
    sc = cross_scenario()
    chosen = {f: plan(sc, "milp", formulation=f, warm_start="none") for f in ("auto", "undirected")}
    assert chosen["auto"].solver["formulation"] == "directed"
    assert chosen["undirected"].solver["formulation"] == "undirected"
    assert chosen["auto"].objective == pytest.approx(chosen["undirected"].objective, rel=2e-4)


@pytest.mark.parametrize("method", ["milp", "cpsat"])
def test_warm_start_chooses_the_start(method: str) -> None:
    """``warm_start`` picks the plan the solver starts from: OR-Tools routing's (handed over
    as a MIP start or hints), a randomized one, or none."""
    sc = load_scenario("fig-2-13")
    runs = {}
    for kind in ("routing", "randomized", "none"):
        with clock.use(clock.SteppingClock(step=1.0)):  # the randomized search: one chunk
            runs[kind] = plan(sc, method, warm_start=kind, workers=1)
    given = "accepted" if method == "milp" else "hinted"
    assert runs["routing"].solver["warm_start"] == runs["randomized"].solver["warm_start"] == given
    assert runs["none"].solver.get("warm_start") is None
    assert runs["none"].solver.get("incumbent") is None
    assert {r.status for r in runs.values()} == {"optimal"}


def test_sum_bound_runs_the_aggregate_phase() -> None:
    """``sum_bound`` solves the aggregate problem first and records its phase."""
    sc = cross_scenario()
    on = plan(sc, "milp", sum_bound=True, warm_start="none")
    off = plan(sc, "milp", warm_start="none")
    assert on.solver["sum_phase"]["termination"] == "optimal" and on.solver["sum_bound"] > 0
    assert "sum_phase" not in off.solver


@pytest.mark.parametrize("method, suffix", [("milp", ".lp"), ("cpsat", ".pbtxt")])
def test_write_model_writes_the_model(method: str, suffix: str, tmp_path: Path) -> None:
    path = tmp_path / f"model{suffix}"
    plan(load_scenario("toy-game"), method, write_model=str(path))
    assert path.stat().st_size > 0


@pytest.mark.parametrize("method", ["milp", "cpsat"])
def test_seed_and_workers_reach_the_randomized_start(
    method: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``seed`` and ``workers`` are the randomized warm start's seed and threads."""
    import feint.planning.randomized.paths as paths_mod

    spy = Spy(monkeypatch, paths_mod, "solve_randomized")
    with clock.use(clock.SteppingClock(step=1.0)):
        plan(load_scenario("toy-game"), method, warm_start="randomized", seed=11, workers=1)
    assert [(kw["seed"], kw["workers"]) for _, kw in spy.calls] == [(11, 1)]


def test_workers_are_highs_threads(monkeypatch: pytest.MonkeyPatch) -> None:
    """``workers`` is the number of threads every HiGHS solve of the routing may use."""
    from pyomo.contrib.solver.solvers.highs import Highs

    spy = Spy(monkeypatch, Highs, "solve")
    threads = []
    for workers in (1, 2):
        plan(cross_scenario(), "milp", workers=workers, warm_start="none")
        # the routing's solves (the spacing step's Model 2.3 is not the routing's)
        threads.append({kw["threads"] for _, kw in spy.calls if "threads" in kw})
        spy.calls.clear()
    assert threads == [{1}, {2}]


def test_seed_and_workers_reach_cpsat(monkeypatch: pytest.MonkeyPatch) -> None:
    """``seed`` is CP-SAT's random seed and ``workers`` its search workers (one without it)."""
    import feint.planning.exact.cpsat as cpsat_mod

    spy = Spy(monkeypatch, cpsat_mod, "cpsat_solver")
    sc = cross_scenario()
    for options in ({"seed": 5, "workers": 2}, {"seed": 6}):
        plan(sc, "cpsat", warm_start="none", **options)
    assert [(kw["seed"], kw["workers"]) for _, kw in spy.calls] == [(5, 2), (6, None)]
    assert (
        cpsat_mod.cpsat_solver(
            seed=6, gap=0, workers=None, seconds=None, work_limit=None
        ).parameters.num_workers
        == 1
    )
