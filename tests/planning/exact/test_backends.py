"""Every exact backend alike (thesis §2.4): a known-optimum battery on milp-cuts, milp-flow and
cpsat, the loiter at the ends, proven infeasibility, the written models, and a property test
that the backends agree and bound the randomized planner."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from feint.core.scenario import Scenario, load_scenario, parse_scenario
from feint.evaluation.check import check_plan
from feint.evaluation.metrics import route_costs
from feint.planning.exact.cpsat import solve_cpsat
from feint.planning.exact.milp import solve_milp
from feint.planning.randomized.paths import solve_randomized
from tests.conftest import cross_scenario as cross
from tests.conftest import load
from tests.planning.exact.conftest import BACKENDS, solve

# (scenario, objective, optimum, why)
BATTERY = [
    ("toy-game", "time", 2.0, "one agent must fly Y: two unit edges at 1 m/s"),
    (
        "toy-game",
        "cost",
        3.0,
        "Y at a_r = 2 costs 4; endurance 4 leaves two edges: z-t there and back at a_d = -0.5",
    ),
    (
        "cross",
        "time",
        2 * math.sqrt(5) * 10 + 20,
        "someone flies H-N-H (2 x 223.6 m) and loiters 20 s",
    ),
    (
        "fig-2-13",
        "time",
        (2 * math.hypot(100, 50) + 200) / 10,
        "top row s-1-3-5-t, bottom s-2-4-6-t",
    ),
]


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize(
    "name, objective, optimum, why", BATTERY, ids=[b[0] + "-" + b[1] for b in BATTERY]
)
def test_known_optimum_battery(
    backend: str, name: str, objective: str, optimum: float, why: str
) -> None:
    """Every backend proves the hand-computed optimum, and its plan passes the checker."""
    sc = load(name)
    res = solve(backend, sc, objective)
    assert res.status == "optimal", (why, res.solver)
    assert res.solver["objective"] == pytest.approx(optimum, abs=2e-3 * max(1.0, optimum) / 10), why
    assert res.plan is not None and res.plan.feasible
    assert check_plan(sc, res.plan).valid


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("target, area", [("H", "H"), ("E", "E"), ("E", "H")])
def test_loiter_at_the_source_or_target_is_not_airborne(
    backend: str, target: str, area: str
) -> None:
    """docs/formats.md §2 counts airborne time from the first depart to the last arrive, so the plan
    loiters at an area of interest at the source before the take-off and at one at the target
    after the landing. The models count no airborne time for it: the `time` optimum is the one
    without the area, the model's value is the plan's, and the area is covered (the checker
    passes). The old models counted the loiter, overstating the optimum by up to t_v."""
    base = replace(cross(), target=target)
    with_area = replace(base, areas_of_interest=(replace(base.areas_of_interest[0], node=area),))
    without = replace(base, areas_of_interest=())
    res = solve(backend, with_area, "time")
    ref = solve(backend, without, "time")
    assert res.status == ref.status == "optimal", res.solver
    assert res.solver["objective"] == pytest.approx(ref.solver["objective"], abs=0.02)
    assert res.solver["model_objective"] == pytest.approx(res.solver["objective"], abs=0.02)
    assert res.plan is not None and check_plan(with_area, res.plan).valid
    loiter = with_area.areas_of_interest[0].loiter
    ends = [ap.waypoints[0 if area != target else -1] for ap in res.plan.agents]
    assert any(w.node == area and w.depart - w.arrive >= loiter - 1e-6 for w in ends)


def test_proven_infeasible(tmp_path: Path) -> None:
    """An endurance below the reference's flight time is proved infeasible by both solvers;
    also by ``--sum-bound``'s aggregate phase, after which ``--write-model`` still writes the
    (infeasible) min–max model."""
    import highspy

    sc = load_scenario("toy-game")
    tight = replace(sc, agents=tuple(replace(a, endurance=1.5) for a in sc.agents))
    assert solve_milp(tight, objective="time").status == "infeasible"
    assert solve_cpsat(tight, objective="time").status == "infeasible"
    two = tight.with_agent_count(2)
    res = solve_milp(two, objective="time", sum_bound=True, write_model=tmp_path / "m.lp")
    assert res.status == "infeasible" and res.solver["sum_phase"]["termination"] == "infeasible"
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.readModel(str(tmp_path / "m.lp"))
    h.run()
    assert h.getModelStatus() == highspy.HighsModelStatus.kInfeasible


@pytest.mark.parametrize("solve_exact, suffix", [(solve_milp, ".mps"), (solve_cpsat, ".pb")])
def test_write_model_checked_before_solving(
    solve_exact: object, suffix: str, tmp_path: Path
) -> None:
    """The Python API checks ``write_model`` as the CLI does, before any solving."""
    from feint.core.errors import FeintError

    sc = load_scenario("toy-game")
    for bad, what in ((tmp_path / "m.txt", "writes"), (tmp_path / "no" / f"m{suffix}", "folder")):
        with pytest.raises(FeintError, match=what):
            solve_exact(sc, objective="time", write_model=bad)  # type: ignore[operator]
    assert not list(tmp_path.rglob("*"))


@st.composite
def small_scenarios(draw: st.DrawFn) -> Scenario:
    n = draw(st.integers(4, 6))
    pts = draw(
        st.lists(
            st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=n, max_size=n, unique=True
        )
    )
    ids = [f"v{i}" for i in range(n)]
    ref_len = draw(st.integers(1, 2))
    ref = ids[: ref_len + 1]
    areas = draw(st.lists(st.sampled_from(ids[ref_len + 1 :]), max_size=2, unique=True))
    agents = draw(st.integers(1, 2))
    lines = ["format: feint-scenario/1", "name: random", "nodes:"]
    lines += [f"  {i}: [{x * 100}, {y * 100}]" for i, (x, y) in zip(ids, pts)]
    lines += [
        f"streets: [{{nodes: [{', '.join(ref)}], military: true}}]",
        f"reference: [{', '.join(ref)}]",
    ]
    if areas:
        lines.append(
            "areas_of_interest: [" + ", ".join(f"{{node: {a}, loiter: 15}}" for a in areas) + "]"
        )
    lines.append(f"target: {draw(st.sampled_from(ids))}")
    lines.append(f"agents: {{count: {agents}, speed: 10, endurance: 10000}}")
    lines.append("costs: {reference: 2.0, deception: 0}")
    return parse_scenario("\n".join(lines))


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(sc=small_scenarios(), objective=st.sampled_from(["time", "cost"]))
def test_backends_agree_and_bound_the_randomized_planner(sc: Scenario, objective: str) -> None:
    """milp (cuts), milp (flow) and cpsat prove the same optimum; every plan passes the
    checker; the randomized planner's best plan is never better than the proven optimum."""
    results = {b: solve(b, sc, objective) for b in BACKENDS}
    values = []
    for b, res in results.items():
        assert res.status == "optimal", (b, res.solver)
        assert res.plan is not None and check_plan(sc, res.plan).valid, b
        values.append(res.solver["objective"])
    # CP-SAT's integer times are rounded up to the millisecond
    assert max(values) - min(values) <= 0.02 + 1e-6 * abs(max(values))
    rnd = solve_randomized(sc, seed=1, iterations=3000, workers=1)
    if rnd.plan is not None:
        per_agent = (
            [ap.airborne for ap in rnd.plan.agents]
            if objective == "time"
            else route_costs(sc, rnd.plan)
        )
        assert max(per_agent) >= min(values) - 0.02


def test_written_model_is_the_one_solved_last(tmp_path: Path) -> None:
    """``--write-model``: the MILP file of ``cuts`` (MPS or LP) holds every cutset found, so
    HiGHS re-solving it alone reaches the reported optimum, with exactly ``cuts_added`` rows
    more than the file of ``none``, whose optimum is the thesis's model with its detached
    cycles (Fig 2-19), below the optimum. CP-SAT's binary and text files hold the same model,
    and re-solving it gives the same optimum."""
    import highspy
    from google.protobuf import text_format
    from ortools.sat import cp_model_pb2
    from ortools.sat.python import cp_model

    from feint.planning.exact.models.sat import SCALE

    def resolve(path: Path) -> tuple[float, int]:
        h = highspy.Highs()
        h.setOptionValue("output_flag", False)
        assert h.readModel(str(path)) == highspy.HighsStatus.kOk
        h.run()
        assert h.getModelStatus() == highspy.HighsModelStatus.kOptimal
        return h.getInfo().objective_function_value, h.getNumRow()

    sc = cross()
    rows, values = {}, {}
    for subtours, suffix in (("cuts", "mps"), ("cuts", "lp"), ("none", "mps")):
        path = tmp_path / f"{subtours}.{suffix}"
        res = solve_milp(sc, objective="cost", subtours=subtours, write_model=path)  # type: ignore[arg-type]
        values[subtours], rows[subtours, suffix] = resolve(path)
        assert values[subtours] == pytest.approx(res.solver["model_objective"], abs=1e-6)
        if subtours == "cuts":
            assert res.status == "optimal" and res.solver["cuts_added"] > 0
            cuts_added = res.solver["cuts_added"]
        else:
            assert res.solver["subtours_found"] and values["none"] < values["cuts"] - 1
    assert rows["cuts", "mps"] == rows["cuts", "lp"] == rows["none", "mps"] + cuts_added

    res = solve_cpsat(sc, objective="cost", write_model=tmp_path / "m.pb")
    solve_cpsat(sc, objective="cost", write_model=tmp_path / "m.pbtxt")
    binary, text = cp_model_pb2.CpModelProto(), cp_model_pb2.CpModelProto()
    binary.ParseFromString((tmp_path / "m.pb").read_bytes())
    text_format.Parse((tmp_path / "m.pbtxt").read_text(), text)
    assert binary == text and len(binary.variables) > 0
    model = cp_model.CpModel()
    assert model.proto.parse_text_format((tmp_path / "m.pbtxt").read_text())
    solver = cp_model.CpSolver()
    assert solver.solve(model) == cp_model.OPTIMAL
    assert solver.objective_value / SCALE == pytest.approx(res.solver["model_objective"], abs=1e-6)
