"""The method table, the params classes and the one result type: every method is planned the
same way, refuses options it does not take, reports a typed result whose serialisation is the
plan's ``solver`` block, and is run on one graph built once."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import pytest

from feint.cli import main
from feint.core.errors import FeintError
from feint.core.params import PARAMS, MilpParams, cli_fields, flag_of
from feint.core.result import SolveResult, Status, Termination
from feint.core.scenario import load_scenario
from feint.evaluation.check import check_plan
from feint.planning.methods import METHODS, Method, get_method, plan
from tests.conftest import run_cli


def test_every_method_has_a_params_class_and_every_field_a_flag(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """``feint plan --help`` lists every params field of every method (so a documented option
    cannot go missing: ``--band`` among them), with the methods that take it."""
    assert set(METHODS) == set(PARAMS)
    with pytest.raises(SystemExit):
        main(["plan", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for name, (_, users) in cli_fields().items():
        assert flag_of(name) in text and f"({', '.join(users)})" in text, name
    assert "--band" in text and "(recursive)" in text


def test_an_option_the_method_does_not_take_is_refused() -> None:
    sc = load_scenario("toy-game")
    with pytest.raises(FeintError, match=r"^iterations: method 'milp' does not take it"):
        plan(sc, "milp", iterations=5)
    with pytest.raises(FeintError, match=r"^band: method 'randomized' .*recursive"):
        plan(sc, "randomized", band=1)
    with pytest.raises(FeintError, match=r"^band: must be >= 0"):
        plan(sc, "recursive", band=-1)
    with pytest.raises(FeintError, match=r"^gap: must be in \[0, 1\)"):
        MilpParams(gap=1.5)


def test_errors_name_the_parameter_and_the_command_line_its_flag(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """The library names the Python parameter at fault; ``feint plan`` shows the same error
    with its own flag, and a field that is no option of the command stays as it is."""
    with pytest.raises(FeintError, match=r"^time_limit: must be > 0"):
        plan(load_scenario("toy-game"), "randomized", time_limit=-1.0)
    code, _, err = run_cli(["plan", "toy-game", "--time-limit", "-1"], capsys)
    assert code == 2 and err.strip() == "feint: error: --time-limit: must be > 0, got -1.0"
    code, _, err = run_cli(["plan", "toy-game", "--method", "milp", "--iterations", "5"], capsys)
    assert code == 2 and err.startswith("feint: error: --iterations: method 'milp' does not")
    code, _, err = run_cli(["plan", "toy-game", "--method", "nope"], capsys)
    assert code == 2 and err.startswith("feint: error: --method: unknown method 'nope'")


def test_unavailable_method_says_what_is_missing() -> None:
    """``is_available`` imports the packages a method needs; a missing one makes the method
    refuse with the package's name (exit 2), not fail inside the solver."""
    missing = Method("ghost", "needs a package that is not there", "x:y", ("no_such_pkg_xyz",))
    assert not missing.is_available()
    assert all(m.is_available() for m in METHODS.values())
    table = dict(METHODS)
    METHODS["ghost"] = missing
    try:
        with pytest.raises(FeintError, match="no_such_pkg_xyz, which is not installed"):
            get_method("ghost")
    finally:
        METHODS.clear()
        METHODS.update(table)


def test_the_randomized_method_imports_no_exact_solver() -> None:
    """Planning with the randomized method imports neither Pyomo nor OR-Tools (the method
    table loads a solver only when its method runs)."""
    code = (
        "import sys; from feint import plan, load_scenario; "
        "out = plan(load_scenario('toy-game'), 'randomized', iterations=100_000, seed=1, "
        "workers=1); "
        "print(out.status, 'pyomo' in sys.modules, 'ortools' in sys.modules)"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.split() == ["feasible", "False", "False"]


@pytest.mark.parametrize(
    "method, options",
    [
        ("randomized", {"iterations": 2000, "seed": 1, "workers": 1}),
        ("milp", {"objective": "time", "warm_start": "randomized", "seed": 1}),
        ("cpsat", {"objective": "cost"}),
        ("recursive", {"band": 0}),
        ("exhaustive", {"objective": "time"}),
    ],
)
def test_one_result_shape_and_one_graph(
    method: str,
    options: dict[str, object],
    graph_builds: list[int],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Every method returns a SolveResult whose ``solver`` block is the plan's, with the
    status and termination as strings; the plan passes the checker; and the scenario's graph
    is built once for the whole solve (warm start, spacing, check and metrics included)."""
    sc = load_scenario("fig-2-13")
    res = plan(sc, method, **options)
    assert len(graph_builds) == 1
    assert isinstance(res, SolveResult) and res.method == method
    assert res.status in (Status.OPTIMAL, Status.FEASIBLE) and res.exit_code == 0
    assert isinstance(res.termination, Termination)
    assert res.plan is not None and res.plan.solver == res.solver
    assert res.solver["status"] == str(res.status) and res.solver["termination"] == str(
        res.termination
    )
    assert res.plan.fleet is not None and res.plan.fleet.count == len(sc.agents)
    monkeypatch.undo()
    assert check_plan(sc, res.plan).valid
    json.loads(res.plan.to_json())  # the record serialises


def test_params_are_plain_frozen_dataclasses() -> None:
    for cls in PARAMS.values():
        p = cls()
        assert dataclasses.is_dataclass(p)
        with pytest.raises(dataclasses.FrozenInstanceError):
            p.seed = 3  # type: ignore[misc]


def test_band_from_the_command_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``feint plan --method recursive --band W`` (Algorithm 2.2, Fig 2-10) plans and its plan
    records the band; a negative band is bad input."""
    out = tmp_path / "p.json"
    with pytest.raises(SystemExit) as info:
        main(["plan", "fig-2-13", "--method", "recursive", "--band", "1", "-o", str(out)])
    assert info.value.code == 0, capsys.readouterr().err
    assert json.loads(out.read_text())["solver"]["band"] == 1
    with pytest.raises(SystemExit) as info:
        main(["plan", "fig-2-13", "--method", "recursive", "--band", "-1"])
    assert info.value.code == 2 and "--band: must be >= 0" in capsys.readouterr().err
    with pytest.raises(SystemExit) as info:
        main(["plan", "fig-2-13", "--band", "1"])
    assert info.value.code == 2 and "--band: method 'randomized'" in capsys.readouterr().err


def test_every_randomized_field_reaches_its_code() -> None:
    """Each field of ``RandomizedSearchParams``, given through :func:`plan`, changes what runs
    or is refused: ``seed`` the plan, ``iterations`` the candidates drawn, ``time_limit`` the
    termination (on an injected clock), ``workers`` the threads recorded, ``score`` the
    generator and so the record's type, ``spacing`` whether a candidate that breaks ΔT is
    delayed or dropped, ``progress`` gets called."""
    from feint.core import clock
    from feint.core.instances import corridor_instance
    from feint.core.params import RandomizedSearchParams
    from feint.planning.randomized.anneal import DeceptiveStats
    from feint.planning.randomized.paths import RandomizedStats

    assert set(RandomizedSearchParams.names()) == {
        "seed", "time_limit", "iterations", "workers", "score", "spacing", "progress"
    }  # fmt: skip
    sc = load_scenario("urban-sample")
    a, b = (plan(sc, "randomized", score="thesis", iterations=3000, seed=s) for s in (1, 2))
    assert a.plan is not None and b.plan is not None and a.plan.agents != b.plan.agents
    assert a.stats is not None and a.stats.candidates == 3000
    with clock.use(clock.SteppingClock(step=1.0)):
        timed = plan(sc, "randomized", score="thesis", time_limit=2.5, workers=1)
    assert timed.termination == "time_limit"
    one, two = (
        plan(sc, "randomized", score="thesis", iterations=3000, seed=1, workers=w) for w in (1, 2)
    )
    assert one.stats is not None and two.stats is not None
    assert (one.stats.workers, two.stats.workers) == (1, 2)
    assert isinstance(a.stats, RandomizedStats)
    assert isinstance(plan(sc, "randomized", iterations=2000, seed=1).stats, DeceptiveStats)
    seen: list[float] = []
    plan(sc, "randomized", score="thesis", iterations=3000, progress=seen.append)
    assert seen and seen[-1] == pytest.approx(1.0)
    with pytest.raises(FeintError, match=r"^score: must be"):
        plan(sc, "randomized", score="both")
    corridor = corridor_instance(agents=2)
    for score in ("thesis", "disclosure"):
        spaced = {
            rule: plan(corridor, "randomized", score=score, iterations=3000, spacing=rule)
            for rule in ("delay", "reject")
        }
        assert spaced["reject"].stats is not None and spaced["reject"].stats.delayed == 0
        assert spaced["delay"].stats is not None and spaced["delay"].stats.delayed > 0
    with pytest.raises(FeintError, match=r"^spacing: must be"):
        plan(sc, "randomized", spacing="ignore")


def test_every_game_field_reaches_its_code() -> None:
    """Each field of ``GameParams``, given through :func:`plan`, changes what runs or is
    refused: ``q`` the game solved, ``observe`` its observations, ``seed`` the flight drawn,
    ``time_limit`` the outcome (on an injected clock)."""
    from feint.core import clock
    from feint.core.params import GameParams

    assert set(GameParams.names()) == {"q", "observe", "seed", "time_limit"}
    sc = load_scenario("toy-game")
    full, half = (plan(sc, "game", q=q, observe="set") for q in (1.0, 0.5))
    assert full.stats is not None and half.stats is not None
    assert (full.stats.q, half.stats.q) == (1.0, 0.5) and full.stats.value != half.stats.value
    passes = plan(sc, "game", observe="passes")
    assert passes.stats is not None and (passes.stats.observe, full.stats.observe) == (
        "passes",
        "set",
    )
    drawn = {
        tuple(plan(sc, "game", q=0.5, seed=s).stats.drawn_edges or ())  # type: ignore[union-attr]
        for s in range(8)
    }
    assert len(drawn) > 1  # the seed draws from the mixture
    with clock.use(clock.SteppingClock(step=1.0)):
        out = plan(sc, "game", time_limit=0.5)
    assert out.status == Status.NOT_FOUND and out.exit_code == 3
    with pytest.raises(FeintError, match=r"^q: detection probability"):
        plan(sc, "game", q=0.0)
