"""The checker (docs/formats.md §2) on hand-built plans, one test per violation kind, and its
spacing verdict against brute-force sampling on random plans."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from feint._kernels.spacing import spacing_conflicts, spacing_ok
from feint.core.arrays import plan_arrays
from feint.core.graph import build_graph
from feint.core.plan import Fleet, Waypoint, plan_from_dict, shift_agent
from feint.core.scenario import Scenario, parse_scenario
from feint.evaluation.check import check_plan
from feint.planning.finish import finalize_plan
from tests.conftest import make_plan

D = math.hypot(200, 100) / 10  # E -> H or N -> H: 22.36 s


def kinds(report) -> list[str]:  # type: ignore[no-untyped-def]
    return sorted(v.kind for v in report.violations)


def valid_plan(sc: Scenario):  # type: ignore[no-untyped-def]
    """uav1 flies the reference W-C-E at once; uav2 the deception route S-C-N 60 s later and
    loiters at N. uav1's E->H leg crosses S-C at (0, -50) 33.8 s before uav2 does."""
    return make_plan(
        sc,
        [
            [("H", 0, 0), ("W", 10, 10), ("C", 20, 20), ("E", 30, 30), ("H", 30 + D, 30 + D)],
            [("H", 0, 60), ("S", 70, 70), ("C", 80, 80), ("N", 90, 110), ("H", 110 + D, 110 + D)],
        ],
    )


def test_valid_plan(cross: Scenario) -> None:
    """A plan that keeps every rule is valid, with the spacing margin of its closest pass."""
    report = check_plan(cross, valid_plan(cross))
    assert report.valid, report.violations
    assert report.spacing_margin == pytest.approx(33.82, abs=0.01)
    assert report.airborne == pytest.approx((30 + D, 50 + D))


def test_crossing_in_mid_segment(cross: Scenario) -> None:
    """uav2 flies S-C when uav1's E->H line crosses it: 3.8 s apart at (0, -50)."""
    p = make_plan(
        cross,
        [
            [("H", 0, 0), ("W", 10, 10), ("C", 20, 20), ("E", 30, 30), ("H", 30 + D, 30 + D)],
            [("H", 0, 30), ("S", 40, 40), ("C", 50, 50), ("N", 60, 80), ("H", 80 + D, 80 + D)],
        ],
        feasible=False,
    )
    report = check_plan(cross, p)
    assert kinds(report) == ["spacing"]
    (v,) = report.violations
    assert "(0.00, -50.00)" in v.message and "3.82" in v.message
    assert "leg E->H" in v.message and "leg S->C" in v.message


def test_overlap_flown_in_opposite_directions(cross: Scenario) -> None:
    """uav1 flies C->E while uav2 flies E->C: they meet mid-edge, gap 0."""
    p = make_plan(
        cross,
        [
            [("H", 0, 0), ("W", 10, 10), ("C", 20, 20), ("E", 30, 30), ("H", 30 + D, 30 + D)],
            [
                ("H", 0, 0),
                ("E", D, D),
                ("C", D + 10, D + 10),
                ("W", D + 20, D + 20),
                ("H", D + 30, D + 30),
            ],
        ],
        feasible=False,
    )
    report = check_plan(cross, p)
    hits = [v for v in report.violations if "leg C->E" in v.message and "leg E->C" in v.message]
    assert hits and "only 0.000 s" in hits[0].message
    assert report.spacing_margin == 0.0


def test_wait_crossed_by_another_agent(cross: Scenario) -> None:
    """uav2 waits at C from 20 s to 90 s; uav1 passes C at 50 s."""
    p = make_plan(
        cross,
        [
            [("H", 0, 30), ("W", 40, 40), ("C", 50, 50), ("E", 60, 60), ("H", 60 + D, 60 + D)],
            [("H", 0, 0), ("S", 10, 10), ("C", 20, 90), ("N", 100, 120), ("H", 120 + D, 120 + D)],
        ],
        feasible=False,
    )
    report = check_plan(cross, p)
    assert set(kinds(report)) == {"spacing"}
    assert all("wait at C" in v.message for v in report.violations)
    assert all("(0.00, 0.00)" in v.message for v in report.violations)


def test_source_and_target_are_exempt(cross: Scenario) -> None:
    """Two agents leaving H together in different directions and landing together share only H,
    which is exempt; the same meeting at C is not."""
    p = make_plan(
        cross,
        [
            [("H", 0, 0), ("W", 10, 10), ("H", 20, 20)],
            [("H", 0, 0), ("S", 10, 10), ("H", 20, 20)],
        ],
        feasible=False,
    )
    assert "spacing" not in kinds(check_plan(cross, p))
    moved = parse_scenario(
        "\n".join(
            line.replace("source: H", "source: C").replace("target: H", "target: C")
            for line in _cross_text().splitlines()
        )
    )
    q = make_plan(
        moved,
        [
            [("C", 0, 0), ("W", 10, 10), ("H", 20, 20), ("S", 30, 30), ("C", 40, 40)],
            [("C", 0, 0), ("S", 10, 10), ("H", 20, 20), ("W", 30, 30), ("C", 40, 40)],
        ],
        feasible=False,
    )
    assert any("(-100.00, -100.00)" in v.message for v in check_plan(moved, q).violations)


def _cross_text() -> str:
    from tests.conftest import CROSS_YAML

    return CROSS_YAML


def test_endurance(cross: Scenario) -> None:
    p = valid_plan(cross)
    short = replace(cross, agents=tuple(replace(a, endurance=60.0) for a in cross.agents))
    report = check_plan(short, replace(p, feasible=False))
    msgs = [v.message for v in report.violations if v.kind == "endurance"]
    assert len(msgs) == 1 and "airborne 72.361 s > endurance 60 s" in msgs[0]


def test_speed_and_order(cross: Scenario) -> None:
    p = make_plan(
        cross,
        [
            [("H", 0, 0), ("W", 5, 4), ("C", 20, 20), ("E", 30, 30), ("H", 30 + D, 30 + D)],
            [("H", 0, 60), ("S", 70, 70), ("C", 80, 80), ("N", 90, 110), ("H", 110 + D, 110 + D)],
        ],
        feasible=False,
    )
    report = check_plan(cross, p)
    assert kinds(report) == ["order", "speed"]
    speed = next(v for v in report.violations if v.kind == "speed")
    assert "leg H->W: 100.000 m" in speed.message and "20.000 m/s > speed 10 m/s" in speed.message


def test_source_target_and_nodes(cross: Scenario) -> None:
    p = make_plan(cross, [[("W", 0, 0), ("C", 10, 10), ("E", 20, 20)]], feasible=False)
    assert {"source", "target"} <= set(kinds(check_plan(cross, p)))
    bad = replace(
        p,
        agents=(replace(p.agents[0], waypoints=(Waypoint("Q", 0, 0, 0, 0),)),),
    )
    assert "node" in kinds(check_plan(cross, bad))
    moved = replace(
        valid_plan(cross).agents[0],
        waypoints=(Waypoint("H", -90.0, -100.0, 0, 0), *valid_plan(cross).agents[0].waypoints[1:]),
    )
    off = replace(valid_plan(cross), agents=(moved, valid_plan(cross).agents[1]), feasible=False)
    assert "position" in kinds(check_plan(cross, off))


def test_coverage(cross: Scenario) -> None:
    """An uncovered reference edge and an area of interest loitered too briefly."""
    p = make_plan(
        cross,
        [[("H", 0, 0), ("W", 10, 10), ("C", 20, 20), ("N", 30, 35), ("H", 35 + D, 35 + D)]],
        feasible=False,
    )
    report = check_plan(cross, p)
    msgs = {v.kind: v.message for v in report.violations}
    assert msgs["reference"] == "reference edge C-E is not flown"
    assert "longest wait 5.000 s < loiter 20 s" in msgs["area"]
    none = make_plan(cross, [[("H", 0, 0), ("W", 10, 10), ("H", 20, 20)]], feasible=False)
    assert (
        "is not visited" in {v.kind: v.message for v in check_plan(cross, none).violations}["area"]
    )


def test_feasible_flag_must_match(cross: Scenario) -> None:
    """feasible is true exactly when the rules hold."""
    good = valid_plan(cross)
    assert kinds(check_plan(cross, replace(good, feasible=False))) == ["flag"]
    bad = make_plan(cross, [[("H", 0, 0), ("H", 1, 1)]], feasible=True)
    report = check_plan(cross, bad)
    assert "flag" in kinds(report) and not report.rules_hold


def test_finalize_sets_flag_and_metrics(cross: Scenario) -> None:
    plan = replace(valid_plan(cross), feasible=False)
    final, report = finalize_plan(cross, plan, build_graph(cross))
    assert final.feasible and report.valid
    assert final.metrics["max_flight_time"] == pytest.approx(50 + D)
    assert set(final.metrics["route_correlation"]) == {"reference", "deception-1"}


def test_plan_records_its_fleet(cross: Scenario) -> None:
    """finalize_plan records the scenario's fleet; the plan file carries it and reads it back,
    and a plan file without one (an outside tool's) stays valid."""
    final, _ = finalize_plan(cross, valid_plan(cross))
    assert final.fleet == Fleet(count=2, speed=10.0, endurance=200.0)
    data = json.loads(final.to_json())
    assert data["fleet"] == {"count": 2, "speed": 10.0, "endurance": 200.0}
    assert plan_from_dict(data) == final
    del data["fleet"]
    assert plan_from_dict(data) == replace(final, fleet=None)


def test_fleet(cross: Scenario) -> None:
    """A plan may fly fewer agents than the scenario's fleet, not more: five agents (the two
    of the valid plan, and uav1's flight three more times, 300 s apart) against a fleet of one
    is one fleet violation that names --agents 5, and valid against the fleet of five."""
    two = valid_plan(cross)
    again = (replace(shift_agent(two.agents[0], 300.0 * k), name=f"uav{k + 2}") for k in (1, 2, 3))
    five = replace(two, agents=(*two.agents, *again), feasible=False)
    report = check_plan(cross.with_agent_count(1), five)
    assert [str(v) for v in report.violations] == [
        "fleet: plan flies 5 agents, the scenario's fleet has 1 (check with --agents 5)"
    ]
    assert check_plan(cross.with_agent_count(5), replace(five, feasible=True)).valid
    assert check_plan(cross.with_agent_count(3), two).valid  # one agent stays on the ground


# ---------------------------------------------------------------------------------------------
# Property test: the checker's spacing against brute-force sampling of the trajectories

LATTICE = 4
STEP = 100.0
SPEED = 10.0
LATTICE_YAML = "\n".join(
    ["format: feint-scenario/1", "name: lattice", "nodes:"]
    + [f"  p{i}{j}: [{i * STEP}, {j * STEP}]" for i in range(LATTICE) for j in range(LATTICE)]
    + [
        "areas_of_interest: [{node: p00, loiter: 0}]",
        "source: p00",
        "target: p33",
        f"agents: {{count: 2, speed: {SPEED}, endurance: 100000}}",
        "spacing: 1",
    ]
)


def _samples(wps: list[tuple[str, float, float]], sc: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """Dense (position, time) samples of one agent from first departure to last arrival."""
    pts, ts = [], []
    for k, (n, a, d) in enumerate(wps):
        x, y = sc.nodes[n]
        if 0 < k < len(wps) - 1 and d > a:
            tt = np.arange(a, d + 1e-9, 0.02)
            pts.append(np.tile([x, y], (tt.size, 1)))
            ts.append(tt)
        if k + 1 < len(wps):
            n2, a2, _ = wps[k + 1]
            x2, y2 = sc.nodes[n2]
            length = math.hypot(x2 - x, y2 - y)
            lam = np.linspace(0, 1, max(2, int(length / 0.1) + 1))
            pts.append(np.column_stack([x + lam * (x2 - x), y + lam * (y2 - y)]))
            ts.append(d + lam * (a2 - d))
    return np.vstack(pts), np.concatenate(ts)


def brute_gap(
    sc: Scenario, agents: list[list[tuple[str, float, float]]], delta: float, radius: float
) -> float:
    """min |t_a - t_b| over sample pairs closer than ``delta``, leaving out samples within
    ``radius`` of the exempt points (paths leaving one point at a small angle stay closer than
    ``delta`` for a while; on the 100 m lattice no shared point lies within 5.5 m of a node
    without being the node)."""
    (pa, ta), (pb, tb) = (_samples(w, sc) for w in agents)
    ex = np.array([sc.nodes[sc.source], sc.nodes[sc.target]])

    def keep(p: np.ndarray) -> np.ndarray:
        return np.min(np.linalg.norm(p[:, None, :] - ex[None], axis=2), axis=1) > radius

    ka, kb = keep(pa), keep(pb)
    pa, ta, pb, tb = pa[ka], ta[ka], pb[kb], tb[kb]
    if not len(pa) or not len(pb):
        return math.inf
    pairs = cKDTree(pa).sparse_distance_matrix(cKDTree(pb), delta, output_type="ndarray")
    if not len(pairs):
        return math.inf
    return float(np.min(np.abs(ta[pairs["i"]] - tb[pairs["j"]])))


@st.composite
def lattice_plans(draw: st.DrawFn) -> list[list[tuple[str, float, float]]]:
    sc = parse_scenario(LATTICE_YAML)
    agents = []
    for _ in range(2):
        walk = ["p00"]
        for _ in range(draw(st.integers(1, 4))):
            nxt = draw(st.sampled_from([f"p{i}{j}" for i in range(4) for j in range(4)]))
            if nxt != walk[-1]:
                walk.append(nxt)
        if walk[-1] != "p33":
            walk.append("p33")
        t = float(draw(st.integers(0, 60)))
        stops = []
        for k, n in enumerate(walk):
            if k:
                t += math.dist(sc.nodes[walk[k - 1]], sc.nodes[n]) / SPEED
            wait = float(draw(st.sampled_from([0, 0, 5, 20]))) if 0 < k < len(walk) - 1 else 0.0
            stops.append((n, t, t + wait))
            t += wait
        agents.append(stops)
    return agents


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(agents=lattice_plans(), spacing=st.floats(1.0, 60.0))
def test_spacing_matches_brute_force(
    agents: list[list[tuple[str, float, float]]], spacing: float
) -> None:
    """The exact gap equals the sampled one within the sampling tolerance, the verdict agrees
    away from the boundary, and the hot-loop test agrees with the full one everywhere."""
    sc = replace(parse_scenario(LATTICE_YAML), spacing=spacing)
    plan = make_plan(sc, agents)
    report = check_plan(sc, plan)
    exact = report.spacing_margin
    sampled = brute_gap(sc, agents, delta=0.5, radius=5.0)
    # an overlap flown in opposite directions from an exempt point: the gap changes by 2/speed
    # per metre, and the samples start 5 m out; plus sampling error
    tol = 2 * 5.0 / SPEED + 0.2
    if math.isinf(exact):
        assert math.isinf(sampled) or sampled > 1e6
    else:
        assert sampled == pytest.approx(exact, abs=tol) or (math.isinf(sampled) and exact < tol)
    violated = any(v.kind == "spacing" for v in report.violations)
    if abs(exact - spacing) > tol:
        assert violated == (sampled < spacing)
    graph = build_graph(sc)
    arr = plan_arrays(plan, graph)
    exempt = graph.exempt_points()
    fast = spacing_ok(arr.x, arr.y, arr.arrive, arr.depart, arr.start, spacing, exempt)
    _, conflicts = spacing_conflicts(
        arr.x, arr.y, arr.arrive, arr.depart, arr.start, spacing, exempt
    )
    assert fast == (len(conflicts) == 0) == (not violated)


def test_the_report_lists_the_rule_families_in_order_and_renders_itself(cross: Scenario) -> None:
    """One agent that starts at W, flies W->C at 100 m/s, lands after 300 s, leaves C-E and N
    out: its violations come in check_plan's order (per agent its ends, speed, endurance; then
    coverage; then the flag); ``lines()`` is one ``kind: agent: message`` each, ``summary()``
    the line ``feint check`` prints on stderr, ``to_dict()`` null for a margin never shared."""
    p = make_plan(cross, [[("W", 0, 0), ("C", 1, 1), ("H", 300, 300)]])
    report = check_plan(cross, p)
    assert [v.kind for v in report.violations] == [
        "source",
        "speed",
        "endurance",
        "reference",
        "area",
        "flag",
    ]
    lines = report.lines()
    assert lines[0] == "source: uav1: starts at W, not at H"
    assert lines[1] == (
        "speed: uav1: leg W->C: 100.000 m from 0.000 s to 1.000 s needs 100.000 m/s > speed 10 m/s"
    )
    assert lines[3] == "reference: reference edge C-E is not flown"
    assert report.summary() == (
        "INVALID: 6 violations; airborne [300.0] s; spacing margin none shared"
    )
    d = json.loads(report.to_json())
    assert d["valid"] is False and d["spacing_margin"] is None and d["airborne"] == [300.0]
    assert d["violations"][0] == {
        "kind": "source",
        "agent": "uav1",
        "message": "starts at W, not at H",
    }
    valid = check_plan(cross, valid_plan(cross))
    assert valid.lines() == []
    assert valid.summary() == "valid: 0 violations; airborne [52.4, 72.4] s; spacing margin 33.82 s"


def test_the_spacing_rule_compiles_only_for_big_plans_or_once_numba_is_loaded() -> None:
    """A plan of few piece pairs is checked by the pure twin unless numba is loaded already; a
    plan of more than PURE_SPACING_MAX_PAIRS pairs by the compiled kernel (the pair count, not
    a clock, decides)."""
    import feint._kernels.spacing as compiled
    from feint.evaluation.check import PURE_SPACING_MAX_PAIRS, _spacing_kernel

    pure = _spacing_kernel([65, 54], numba_loaded=False)
    assert pure.__name__ == "feint._kernels._pure_spacing"
    assert _spacing_kernel([65, 54], numba_loaded=True) is compiled
    side = math.isqrt(PURE_SPACING_MAX_PAIRS)  # pieces per agent: 2 n - 3 for n waypoints
    assert _spacing_kernel([(side + 3) // 2] * 2, numba_loaded=False) is pure
    assert _spacing_kernel([(side + 3) // 2 + 1] * 2, numba_loaded=False) is compiled
    assert _spacing_kernel([side // 2] * 5, numba_loaded=False) is compiled  # 10 agent pairs


# ---------------------------------------------------------------------------------------------
# A mixed fleet (thesis §5.2): each agent judged by its own type

MIXED_CROSS = (
    _cross_text()
    .replace(
        "agents: {count: 2, speed: 10, endurance: 200}",
        """reference_sensor: camera
agents:
  - {type: fast, count: 1, speed: 10, endurance: 200, sensors: [camera]}
  - {type: slow, count: 1, speed: 5, endurance: 150, sensors: [ir], launch: S, recovery: S}""",
    )
    .replace("{node: N, loiter: 20}", "{node: N, loiter: 20, sensor: ir}")
)


@pytest.fixture
def mixed() -> Scenario:
    return parse_scenario(MIXED_CROSS)


def mixed_plan(sc: Scenario, feasible: bool = True):  # type: ignore[no-untyped-def]
    """uav1 (fast, camera) touches S as uav2 launches there, then flies the reference; uav2
    (slow, ir) flies S-C-N, loiters 50 s at N and returns to S, 130 s airborne."""
    return make_plan(
        sc,
        [
            [("H", 0, 0), ("S", 10, 10), ("H", 20, 20), ("W", 30, 55), ("C", 65, 65),
             ("E", 75, 75), ("H", 75 + D, 75 + D)],
            [("S", 10, 10), ("C", 30, 30), ("N", 50, 100), ("C", 120, 120), ("S", 140, 140)],
        ],
        feasible=feasible,
    )  # fmt: skip


def test_a_mixed_fleet_plan(mixed: Scenario) -> None:
    """Each agent at its own speed and endurance, from its own site; they meet only at S,
    uav2's launch site, which the spacing rule exempts as it does the source and target;
    against a fleet that flies uav2 from H to H, S is no site: uav2 starts and ends at the
    wrong node and the meeting at S breaks the spacing."""
    report = check_plan(mixed, mixed_plan(mixed))
    assert report.valid, report.violations
    assert report.airborne == pytest.approx((75 + D, 130.0))
    at_h = parse_scenario(MIXED_CROSS.replace(", launch: S, recovery: S", ""))
    report = check_plan(at_h, mixed_plan(at_h, feasible=False))
    assert set(kinds(report)) == {"source", "spacing", "target"}
    assert "uav2" in str(report.violations[0]) and "not at H" in str(report.violations[0])


def test_each_agent_by_its_own_speed_and_endurance(mixed: Scenario) -> None:
    """uav2 (5 m/s) flying S-C in 10 s breaks its own speed; loitering 100 s at N its own
    endurance of 150 s; uav1 flies the same legs at 10 m/s within its own."""
    p = mixed_plan(mixed, feasible=False)
    fast = [("S", 0, 0), ("C", 10, 10), ("N", 30, 130), ("C", 150, 150), ("S", 170, 170)]
    bad = replace(p, agents=(p.agents[0], make_plan(mixed, [[], fast]).agents[1]))
    report = check_plan(mixed, bad)
    msgs = {v.kind: str(v) for v in report.violations}
    assert set(msgs) >= {"speed", "endurance"}
    assert "uav2" in msgs["speed"] and "speed 5 m/s" in msgs["speed"]
    assert "uav2" in msgs["endurance"] and "endurance 150 s" in msgs["endurance"]


def test_only_a_carrier_observes(mixed: Scenario) -> None:
    """N requires ir: uav1 (camera) loitering there in uav2's stead does not count; the
    reference requires the camera: uav2 flying W-C-E in uav1's stead does not count. Either
    may fly over what it cannot observe."""
    p = mixed_plan(mixed, feasible=False)
    swapped = make_plan(
        mixed,
        [
            [("H", 0, 0), ("S", 10, 10), ("C", 20, 20), ("N", 30, 80), ("C", 90, 90),
             ("S", 100, 100), ("H", 110, 110)],
            [("S", 10, 10), ("C", 30, 30), ("W", 50, 50), ("C", 70, 70), ("E", 90, 90),
             ("C", 110, 110), ("S", 130, 130)],
        ],
        feasible=False,
    )  # fmt: skip
    msgs = [str(v) for v in check_plan(mixed, swapped).violations if v.kind != "spacing"]
    assert (
        "area: uav1: area of interest N requires sensor 'ir': visited only by uav1 "
        "without 'ir'" in msgs
    )
    assert any(
        m.startswith("reference: uav2:")
        and "requires sensor 'camera': flown only by uav2 without 'camera'" in m
        for m in msgs
    )
    assert check_plan(mixed, replace(p, feasible=True)).valid  # fly-overs of C by both
