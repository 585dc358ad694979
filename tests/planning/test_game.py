"""The games of thesis §3.2 solved exactly (feint.planning.game): the values that follow from the
thesis's own reasoning on the toy environment, Assumption 4's threshold, the ordered
observations of Games Four and Five, flights decided by Problem 1, the typed report, the
outcomes without an answer (exit 3 and 4 in every entry point, budgets on an injected clock),
the game method and the command line."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest

from feint.core import clock
from feint.core.errors import FeintError
from feint.core.graph import build_graph
from feint.core.result import Status, Termination
from feint.core.scenario import Scenario, load_scenario
from feint.planning.game.equilibrium import solve_game
from feint.planning.game.errors import GameTimeLimit, InfeasibleGame
from feint.planning.game.flights import enumerate_strategies, flight_feasible, game_size
from feint.planning.game.observe import likelihood
from feint.planning.game.routes import route_set
from tests.conftest import run_cli


@pytest.fixture(scope="module")
def toy() -> Scenario:
    return load_scenario("toy-game")


@pytest.mark.parametrize(
    ("tmax", "q", "value"),
    [
        (2, 1.0, 1.0),  # Game One: only a route can be flown, and it is seen
        (2, 0.5, 0.875),  # nothing seen w.p. 1/4: a coin flip; else the route is named
        (4, 1.0, 0.5),  # Game Two: everything flown, nothing learned
        (4, 0.5, 0.5),
        (4, 0.25, 0.5),
        (3, 1.0, 1.0),  # Game Three: the extra edge of a half-flown route gives it away
    ],
)
def test_the_values_the_thesis_argues(toy: Scenario, tmax: int, q: float, value: float) -> None:
    r = solve_game(toy, q=q, tmax=tmax)
    assert abs(r.value - value) <= 1e-9
    assert r.chance == 0.5


def test_game_four_by_hand(toy: Scenario) -> None:
    """T_max = 3, q = 1/2: flying the reference and one edge of the other route, each of the
    four such flights w.p. 1/4, gives 11/16 (the table of docs/modelling.md), and nothing does
    better; player one's mixture is then symmetric in the routes."""
    r = solve_game(toy, q=0.5, tmax=3)
    assert r.value == pytest.approx(11 / 16, abs=1e-9)
    assert sum(m.probability for m in r.mixture) == pytest.approx(1.0, abs=1e-9)
    assert r.mixture_by_route() == pytest.approx({"reference": 0.5, "deception-1": 0.5})
    # what player two sees sums to one; each certainty vector c sums to one (Fig 3-5)
    assert sum(o.probability for o in r.responses) == pytest.approx(1.0)
    assert all(sum(o.certainty) == pytest.approx(1.0) for o in r.responses)
    # he names the most certain route, and his successes add up to the value
    assert sum(o.success for o in r.responses) == pytest.approx(r.value, abs=1e-9)
    nothing = r.response_to([])
    assert nothing is not None and nothing.certainty == pytest.approx((0.5, 0.5))
    both = r.response_to(["s-y", "y-t"])
    assert both is not None and both.ambush == ("reference",) and both.certainty[0] == 1.0


def test_a_flight_the_fleet_cannot_fly_is_no_strategy(toy: Scenario) -> None:
    """Without --tmax, Problem 1 decides the flights with travel included: on toy-game every
    edge is 1 m, so endurance 4 flies a route and one more edge (s-z-s-y-t) but not all four
    (5.41 m) — Game Three's strategies; endurance 2 only a route (Game One); 6 all of R."""
    assert solve_game(toy, q=0.5).value == pytest.approx(11 / 16, abs=1e-9)
    assert solve_game(toy.with_endurance(2.0), q=0.5).value == pytest.approx(0.875, abs=1e-9)
    assert solve_game(toy.with_endurance(6.0), q=0.5).value == pytest.approx(0.5, abs=1e-9)
    g = build_graph(toy)
    rs = route_set(toy)
    flown = flight_feasible(toy, g, rs, 0b0111)  # s-y, y-t, s-z
    assert flown is not None and len(flown.walks) == 1 and flown.loiters == ((),)
    walk = flown.walks[0]
    assert walk[0] == "s" and walk[-1] == "t"
    flown = {frozenset(p) for p in itertools.pairwise(walk)}
    assert {frozenset(e) for e in [("s", "y"), ("y", "t"), ("s", "z")]} <= flown
    length = sum(float(g.distance[g.index[a], g.index[b]]) for a, b in itertools.pairwise(walk))
    assert length <= toy.agents[0].endurance + 1e-6
    assert flight_feasible(toy, g, rs, 0b1111) is None


def test_the_threshold_of_assumption_4(toy: Scenario) -> None:
    """c′ at or below 1/|R| changes nothing (max c ≥ 1/2 always); at T_max = 2, q = 1/2 and
    c′ = 0.6 player one keeps the empty observation at c = (1/2, 1/2), where player two does
    not ambush, and loses only when a route is seen: 3/4. At q = 1 every observation is
    certain, so any c′ leaves the value at 1."""
    assert solve_game(toy, q=0.5, tmax=2, threshold=0.5).value == pytest.approx(0.875, abs=1e-6)
    r = solve_game(toy, q=0.5, tmax=2, threshold=0.6)
    assert r.value == pytest.approx(0.75, abs=1e-6)
    assert r.ambush_probability == pytest.approx(0.75, abs=1e-6)
    nothing = r.response_to([])
    assert nothing is not None and nothing.ambush == () and nothing.success == 0.0
    assert solve_game(toy, q=1.0, tmax=2, threshold=1.0).value == pytest.approx(1.0, abs=1e-6)
    # with every edge flown player two is never sure enough
    assert solve_game(toy, q=0.5, tmax=4, threshold=0.6).value == pytest.approx(0.0, abs=1e-6)
    # the responses account for the value: he wins the mass of the route he names where he
    # ambushes, nothing elsewhere
    r = solve_game(toy, q=0.5, tmax=3, threshold=0.6)
    assert sum(o.success for o in r.responses) == pytest.approx(r.value, abs=1e-5)
    assert all(o.success == 0.0 for o in r.responses if not o.ambush)
    # raising the threshold never helps player two
    values = [solve_game(toy, q=0.5, tmax=3, threshold=c).value for c in (0.4, 0.6, 0.8, 1.0)]
    assert all(a >= b - 1e-6 for a, b in itertools.pairwise(values))


@pytest.mark.parametrize(("tmax", "q"), [(2, 0.5), (3, 0.5), (3, 1.0), (4, 1.0), (4, 0.5)])
def test_ordered_observations(toy: Scenario, tmax: int, q: float) -> None:
    """Games Four and Five: seeing times and directions gains player two nothing when player
    one may fly any order and orientation (he randomises them), and Game Four's sequential
    coverage — the reference first, in order — never does better; with all of R flown and
    q = 1 it gives the reference away (the first pass names it)."""
    plain = solve_game(toy, q=q, tmax=tmax).value
    free = solve_game(toy, q=q, tmax=tmax, observe="ordered")
    seq = solve_game(toy, q=q, tmax=tmax, observe="ordered", order="sequential")
    assert free.value == pytest.approx(plain, abs=1e-8)
    assert seq.value >= plain - 1e-9
    if (tmax, q) == (4, 1.0):
        assert seq.value == pytest.approx(1.0, abs=1e-9) and plain == pytest.approx(0.5)
    assert all(m.passes is not None for m in free.mixture)
    assert "passes" in free.to_markdown()


def test_likelihood_columns_are_distributions(toy: Scenario) -> None:
    """Each pure strategy's observations have probabilities summing to one, for the set and
    the ordered observations."""
    rs = route_set(toy)
    for observe in ("set", "ordered"):
        strategies, _ = enumerate_strategies(toy, rs, tmax=3, observe=observe, order="any")
        mat, keys = likelihood(strategies, 0.3)
        assert np.allclose(np.asarray(mat.sum(axis=0)).ravel(), 1.0)
        assert len(keys) == mat.shape[0] == len(set(keys))


def test_a_game_too_large_is_refused_with_its_size() -> None:
    sc = load_scenario("urban-sample")
    with pytest.raises(FeintError) as info:
        solve_game(sc, q=0.5)
    assert info.value.field == "scenario" and "strategies" in str(info.value)
    assert "route edges" in str(info.value)
    strategies, entries = game_size(route_set(sc), 0.5, None, "set", "any")
    assert f"{strategies:,}" in str(info.value) and entries > strategies


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"q": 0.0}, "q"),
        ({"tmax": 0}, "tmax"),
        ({"threshold": 1.5}, "threshold"),
        ({"observe": "ordered"}, "observe"),
        ({"order": "sequential"}, "order"),
        ({"observe": "all"}, "observe"),
        ({"prior": "skewed"}, "prior"),
        ({"time_limit": 0.0}, "time_limit"),
    ],
)
def test_bad_options_name_the_parameter(toy: Scenario, kw: dict[str, object], field: str) -> None:
    with pytest.raises(FeintError) as info:
        solve_game(toy, **kw)  # type: ignore[arg-type]
    assert info.value.field == field


def test_no_route_within_tmax_is_infeasible_not_bad_input(toy: Scenario) -> None:
    """A game without a strategy for player one is an outcome (exit 4), not bad input: its
    exception is no FeintError, so that no entry point turns it into exit 2."""
    with pytest.raises(InfeasibleGame) as info:
        solve_game(toy, tmax=1)
    assert not isinstance(info.value, FeintError)
    assert info.value.status == Status.INFEASIBLE and info.value.exit_code == 4
    assert "no route" in str(info.value)


def test_the_hexagon_game() -> None:
    """toy-hexagon, routes of three edges: endurance 8 flies all of R (s-y1-y2-t-z2-z1-s, then
    s-t: 8 m), so nothing is learned; T_max = 3 flies a route alone, named unless all three
    edges go unseen (1 - 1/16); every further edge lowers the value, to 1/2 at T_max = 6."""
    sc = load_scenario("toy-hexagon")
    assert solve_game(sc.with_endurance(8.0), q=0.5).value == pytest.approx(0.5, abs=1e-9)
    assert solve_game(sc, q=0.5, tmax=3).value == pytest.approx(1 - 0.5**3 / 2, abs=1e-9)
    values = [solve_game(sc, q=0.5, tmax=t).value for t in (3, 4, 5, 6)]
    assert all(a >= b - 1e-9 for a, b in itertools.pairwise(values)) and values[
        -1
    ] == pytest.approx(0.5, abs=1e-9)


run = run_cli


def test_cli_game_json_and_markdown(capsys: pytest.CaptureFixture[str]) -> None:
    """`feint game --json` prints one JSON object whose value is the game's value, and
    nothing else on stdout; the Markdown report lists the mixture and the certainties."""
    code, out, err = run(["game", "toy-game", "--q", "0.5", "--tmax", "2", "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["format"] == "feint-game/1" and abs(d["value"] - 0.875) <= 1e-9
    assert math.isclose(sum(m["probability"] for m in d["mixture"]), 1.0)
    assert {"observed", "probability", "certainty", "ambush"} <= set(d["responses"][0])
    code, out, err = run(["game", "toy-game", "--q", "0.5", "--tmax", "3"], capsys)
    assert code == 0, err
    assert "value: 0.6875" in out and "| c reference | c deception-1 |" in out


def test_cli_game_errors(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(["game", "toy-game", "--tmax", "1"], capsys)
    assert code == 4 and "no route" in err
    code, _, err = run(["game", "urban-sample"], capsys)
    assert code == 2 and err.count("\n") == 1 and "strategies" in err
    code, _, err = run(["game", "toy-game", "--threshold", "2"], capsys)
    assert code == 2 and err.startswith("feint: error: --threshold: ") and err.count("\n") == 1
    code, _, err = run(["game", "toy-game", "--time-limit", "0"], capsys)
    assert code == 2 and err.startswith("feint: error: --time-limit: ")
    code, _, err = run(["game", "toy-game", "--top", "-1"], capsys)
    assert code == 2 and "--top" in err


def test_the_game_method_plays_the_equilibrium(toy: Scenario) -> None:
    """`--method game --observe set` draws a flight with its equilibrium probability given the
    reference: on toy-game at q = 1/2 (Game Three's strategies) the reference and one edge of
    Z, s-z or z-t, each half the time; every plan passes the checker; the seed decides the
    draw."""
    from feint.evaluation.check import check_plan
    from feint.planning.methods import plan

    drawn = []
    for seed in range(40):
        res = plan(toy, "game", q=0.5, seed=seed, observe="set")
        assert res.plan is not None and check_plan(toy, res.plan).valid
        assert res.stats.value == pytest.approx(11 / 16, abs=1e-9)
        drawn.append(tuple(res.stats.drawn_edges))
    assert set(drawn) == {("s-y", "y-t", "s-z"), ("s-y", "y-t", "z-t")}
    assert 10 <= drawn.count(("s-y", "y-t", "s-z")) <= 30
    again = plan(toy, "game", q=0.5, seed=7, observe="set")
    assert again.stats.drawn_edges == list(drawn[7])
    with pytest.raises(FeintError, match="q: detection probability"):
        plan(toy, "game", q=1.5)
    with pytest.raises(FeintError, match="strategies"):
        plan(load_scenario("urban-sample"), "game")


def test_the_game_of_passes(toy: Scenario) -> None:
    """observe="passes": the game feint evaluate plays — walks of the one agent, each pass seen
    with probability q, with its time and direction. Where only a route fits (endurance 2) it
    is Game One (7/8 at q = 1/2); with everything flyable it is Game Two (1/2). On toy-game's
    endurance 4 seeing passes and times is worth more to player two than seeing edge sets
    (11/16): the walks that fly a Z edge fly it twice, out and back, and times tell which route
    came last. The game method plays it by default with one agent, flying the drawn walk."""
    from feint.evaluation.check import check_plan
    from feint.planning.methods import plan

    assert solve_game(toy.with_endurance(2.0), q=0.5, observe="passes").value == pytest.approx(
        0.875, abs=1e-9
    )
    assert solve_game(toy.with_endurance(5.5), q=0.5, observe="passes").value == pytest.approx(
        0.5, abs=1e-9
    )
    r = solve_game(toy, q=0.5, observe="passes")
    assert r.value == pytest.approx(55 / 64, abs=1e-9)
    assert all(m.walks is not None and m.passes for m in r.mixture)
    assert sum(o.success for o in r.responses) == pytest.approx(r.value, abs=1e-9)
    res = plan(toy, "game", q=0.5, seed=3)
    assert res.stats.observe == "passes" and res.stats.value == pytest.approx(r.value)
    assert res.plan is not None and check_plan(toy, res.plan).valid
    uniform = solve_game(toy, q=0.5, observe="passes", prior="uniform")
    assert uniform.value == pytest.approx(r.value, abs=1e-9)  # toy-game is symmetric
    walks = {m.walks[0] for m in uniform.mixture if m.route == "reference" and m.walks}
    assert tuple(w.node for w in res.plan.agents[0].waypoints) in walks
    with pytest.raises(FeintError, match="^observe"):
        solve_game(load_scenario("charles-river"), observe="passes")
    with pytest.raises(FeintError, match="^observe"):
        solve_game(toy, observe="passes", tmax=3)


def test_the_uniform_prior() -> None:
    """With the reference drawn uniformly, each route's mixture weight is 1/|R|; on a game
    symmetric in the routes the value is the free game's."""
    sc = load_scenario("toy-hexagon")
    free = solve_game(sc, q=0.5, tmax=4)
    fixed = solve_game(sc, q=0.5, tmax=4, prior="uniform")
    assert fixed.value == pytest.approx(free.value, abs=1e-9)
    assert fixed.mixture_by_route() == pytest.approx({"reference": 0.5, "deception-1": 0.5})
    with pytest.raises(FeintError, match="^prior"):
        solve_game(sc, prior="skewed")  # type: ignore[arg-type]


def test_the_game_method_builds_the_graph_once(graph_builds: list[int]) -> None:
    """The game method, like every method, builds the scenario's graph once for the whole solve
    (walks, Problem 1's flights, spacing, check and metrics)."""
    from feint.planning.methods import plan

    sc = load_scenario("toy-hexagon")
    for observe in ("passes", "set"):
        graph_builds.clear()
        res = plan(sc, "game", q=0.5, observe=observe)
        assert len(graph_builds) == 1, observe
        assert res.plan is not None and res.exit_code == 0


def test_a_strategy_is_what_its_walk_flies() -> None:
    """Problem 1 may fly route edges beyond the flight asked for (on toy-hexagon at endurance
    8, a walk for three edges of Z and one of Y can cross s-y1 too): a strategy's edges are
    those its walk flies, so nothing flown goes unobservable, and flights flown alike are one
    strategy."""
    sc = load_scenario("toy-hexagon").with_endurance(8.0)
    rs = route_set(sc)
    strategies, solved = enumerate_strategies(sc, rs, tmax=None, observe="set", order="any")
    assert solved >= 1
    for st in strategies:
        assert st.flown is not None
        assert rs.mask_of_walks(st.flown.walks) == st.mask
        assert rs.mask(st.route) & ~st.mask == 0
    assert len({(st.route, st.mask) for st in strategies}) == len(strategies)


# ---------------------------------------------------------------------------------------------
# Budgets, on an injected clock: each reading of the stepping clock advances it by more than
# the whole time limit, so the first of the library's own deadline checks after the start finds
# the budget spent, however fast the machine (no assertion here depends on wall time)


def _spent() -> clock.SteppingClock:
    return clock.SteppingClock(step=1.0)


@pytest.mark.parametrize(
    "kw",
    [
        {"observe": "set"},  # stops before deciding a flight by Problem 1
        {"observe": "passes"},  # stops before the program, after the walks
        {"observe": "auto"},
        {"observe": "set", "tmax": 4},  # edges counted: stops before the program
        {"observe": "ordered", "tmax": 3},
        {"observe": "set", "tmax": 3, "threshold": 0.6},  # the MILP
    ],
)
def test_solve_game_out_of_time_is_no_answer(kw: dict[str, object]) -> None:
    """``solve_game`` with its budget spent raises :class:`GameTimeLimit`, an outcome (exit 3)
    and not bad input: it is no FeintError."""
    sc = load_scenario("toy-hexagon").with_endurance(8.0)
    with clock.use(_spent()), pytest.raises(GameTimeLimit) as info:
        solve_game(sc, q=0.5, time_limit=0.5, **kw)  # type: ignore[arg-type]
    assert not isinstance(info.value, FeintError)
    assert info.value.status == Status.NOT_FOUND and info.value.exit_code == 3
    assert info.value.termination == Termination.TIME_LIMIT
    assert "time limit" in str(info.value)


def test_a_budget_left_on_the_clock_changes_nothing() -> None:
    """The deadline checks fire only when the budget is spent: on a clock that barely moves, a
    time limit gives the game without one (the limit is far beyond any reading count)."""
    sc = load_scenario("toy-hexagon").with_endurance(8.0)
    free = solve_game(sc, q=0.5)
    with clock.use(clock.SteppingClock(step=1e-9)):
        timed = solve_game(sc, q=0.5, time_limit=1e4)
    assert timed.value == pytest.approx(free.value, abs=1e-9)
    assert timed.flights_decided == free.flights_decided and timed.mixture == free.mixture


@pytest.mark.parametrize("observe", ["passes", "set"])
def test_the_game_method_out_of_time_finds_no_plan(observe: str) -> None:
    """The game method with its budget spent returns no plan: not found within the budget
    (exit 3), as a planner out of time does."""
    from feint.planning.methods import plan

    sc = load_scenario("toy-hexagon").with_endurance(8.0)
    with clock.use(_spent()):
        res = plan(sc, "game", q=0.5, observe=observe, time_limit=0.5)
    assert res.status == Status.NOT_FOUND and res.termination == Termination.TIME_LIMIT
    assert res.plan is None and res.exit_code == 3 and "time limit" in res.message


def test_cli_game_out_of_time_exits_3(capsys: pytest.CaptureFixture[str]) -> None:
    with clock.use(_spent()):
        code, out, err = run(["game", "toy-hexagon", "--q", "0.5", "--time-limit", "0.5"], capsys)
    assert code == 3 and out == "" and "time limit" in err and err.count("\n") == 1


# ---------------------------------------------------------------------------------------------
# An infeasible game is exit 4 in every entry point


def test_the_game_method_on_an_infeasible_game_is_proven_infeasible(toy: Scenario) -> None:
    """With an endurance shorter than every route, player one has no strategy: the game method
    reports the plan proven infeasible (exit 4), as `feint game` does, for either game."""
    from feint.planning.methods import plan

    short = toy.with_endurance(1.5)  # every route of toy-game is 2 m
    for observe in ("passes", "set"):
        res = plan(short, "game", q=0.5, observe=observe)
        assert res.status == Status.INFEASIBLE and res.termination == Termination.INFEASIBLE
        assert res.plan is None and res.exit_code == 4 and "no route" in res.message


def test_cli_an_infeasible_game_exits_4_everywhere(
    toy: Scenario, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from feint.core.scenario import write_scenario

    short = tmp_path / "short.yaml"
    write_scenario(toy.with_endurance(1.5), short)
    code, out, err = run(["plan", str(short), "--method", "game", "--q", "0.5"], capsys)
    assert code == 4 and out == "" and "infeasible" in err
    code, out, err = run(["game", str(short), "--q", "0.5"], capsys)
    assert code == 4 and out == "" and "no route" in err


# ---------------------------------------------------------------------------------------------
# The typed report


def test_the_report_is_a_typed_report(toy: Scenario) -> None:
    """The result is a frozen Report: its dict is its JSON (with the format tag), its summary a
    Report of its own, and the Markdown shows the value and as many observations as asked."""
    import dataclasses

    from feint.core.report import Report
    from feint.planning.game.report import GameResult, GameSummary

    r = solve_game(toy, q=0.5, tmax=3)
    assert isinstance(r, GameResult) and isinstance(r, Report)
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.value = 0.0  # type: ignore[misc]
    d = json.loads(r.to_json())
    assert d == json.loads(json.dumps(r.to_dict())) and d["format"] == "feint-game/1"
    assert d["value"] == pytest.approx(11 / 16) and len(d["mixture"]) == len(r.mixture)
    assert r.to_json().endswith("}\n")
    s = r.summary()
    assert isinstance(s, GameSummary) and isinstance(s, Report)
    assert s.value == r.value and s.strategies == r.strategies and s.wall_s == r.wall_s
    assert set(s.to_dict()) == {f.name for f in dataclasses.fields(GameSummary)}
    md = r.to_markdown(top=2)
    assert md.startswith("# toy-game: the game of thesis §3.2\n") and "value: 0.6875" in md
    assert "(2 most probable of 15)" in md
    table = md.split("## Player two per observation")[1]
    assert sum(line.startswith("| ") for line in table.splitlines()) == 1 + 2  # header, 2 rows
    assert r.to_markdown() == r.to_markdown(top=20)
    with pytest.raises(FeintError, match="^top"):
        r.to_markdown(top=-1)


def test_cli_game_options_come_from_the_options_dataclass() -> None:
    """Every field of GameOptions is an option of `feint game` with the field's default: no
    default is written twice."""
    import dataclasses

    from feint.cli.game import game_cmd
    from feint.planning.game.options import GameOptions

    params = {p.name: p for p in game_cmd.params}
    given = game_cmd.make_context("game", []).params
    for f in dataclasses.fields(GameOptions):
        assert f.name in params, f.name
        assert given[f.name] is None  # not given: solve_game's own default applies
        assert (f.default is None) or f"[default: {f.default}]" in (params[f.name].help or "")
