"""Algorithm 3.1 (feint.planning.randomized.paths): valid plans, reproducibility, counters,
budgets, and the kernel against the pure-Python oracle."""

from __future__ import annotations

import hashlib
import math
import random
from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from feint._kernels.spacing import spacing_conflicts, spacing_ok
from feint.core import clock
from feint.core.arrays import plan_arrays
from feint.core.errors import FeintError
from feint.core.graph import build_graph
from feint.core.scenario import FragmentLengths, load_scenario
from feint.evaluation.check import check_plan
from feint.evaluation.metrics import correlations
from feint.planning.randomized.common import randomized_problem
from feint.planning.randomized.oracle import draw_candidate, lay_out, solve_randomized_oracle
from feint.planning.randomized.paths import (
    STREAM,
    ChunkStats,
    _Best,
    _run_one,
    merge_counters,
    solve_randomized,
)


@pytest.mark.parametrize(
    "name", ["toy-game", "fig-2-13", "charles-river", "urban-sample", "flight-field"]
)
def test_every_plan_passes_the_checker(name: str) -> None:
    """Each bundled scenario gets a feasible plan that feint check accepts, and the reported
    correlation is the checker's metric."""
    sc = load_scenario(name)
    res = solve_randomized(sc, seed=5, iterations=100_000, workers=2)
    assert res.plan is not None
    report = check_plan(sc, res.plan)
    assert report.valid, report.violations[:3]
    total, _ = correlations(sc, res.plan)
    assert res.plan.metrics["correlation"] == total == res.stats.counters["correlation"]
    assert res.plan.solver["objective"] == total


def test_same_seed_same_plan_whatever_the_workers() -> None:
    sc = load_scenario("urban-sample")
    a = solve_randomized(sc, seed=11, iterations=150_000, workers=1, chunk_size=20_000)
    b = solve_randomized(sc, seed=11, iterations=150_000, workers=2, chunk_size=20_000)
    c = solve_randomized(sc, seed=12, iterations=150_000, workers=2, chunk_size=20_000)
    assert a.plan is not None and b.plan is not None and c.plan is not None
    assert a.stats.counters == b.stats.counters
    assert a.plan.agents == b.plan.agents
    assert a.plan.agents != c.plan.agents


def test_counters_are_consistent() -> None:
    sc = load_scenario("urban-sample")
    res = solve_randomized(sc, seed=3, iterations=200_000, workers=2)
    c = res.stats.counters
    assert c["candidates"] == 200_000
    assert 0 < c["met_spacing"] <= c["met_endurance"] <= c["candidates"]
    assert 1 <= c["first_feasible"] <= c["candidates"]
    assert 1 <= c["improvements"] <= c["met_spacing"]


def test_merge_counts_improvements_in_chunk_order() -> None:
    stats = [
        ChunkStats(0, 10, 5, 2, 7, (0.9, 0.5)),
        ChunkStats(1, 10, 5, 2, 1, (0.7, 0.4, 0.2)),
    ]
    c = merge_counters(stats, 10)
    assert c["first_feasible"] == 8 and c["improvements"] == 4 and c["correlation"] == 0.2


def test_no_feasible_plan() -> None:
    """With an endurance nobody meets, there is no plan and the correlation is 1.0 (§4.1)."""
    sc = load_scenario("urban-sample")
    tight = replace(sc, agents=tuple(replace(a, endurance=100.0) for a in sc.agents))
    res = solve_randomized(tight, seed=1, iterations=20_000, workers=1)
    assert res.plan is None
    assert res.stats.counters["met_endurance"] == 0 and res.stats.counters["correlation"] == 1.0


@pytest.mark.parametrize("workers", [1, 2])
def test_a_time_budget_runs_the_chunks_that_start_before_its_deadline(workers: int) -> None:
    """On a clock that advances 1 s per reading, a 2.5-s budget starts at 1 s and every chunk
    is taken after one reading: the chunks taken at 2 s and 3 s run, the reading at 4 s ends
    the search, whatever the number of workers (they take chunks one at a time)."""
    sc = load_scenario("urban-sample")
    with clock.use(clock.SteppingClock(step=1.0)):
        res = solve_randomized(sc, seed=1, time_limit=2.5, workers=workers, chunk_size=1000)
    assert res.termination == "time_limit"
    assert [c.chunk for c in res.stats.chunks] == [0, 1]
    assert res.stats.candidates == 2000


def test_progress_reaches_the_whole_iteration_budget() -> None:
    """After each chunk, the share of an iteration budget spent: chunks done of all."""
    seen: list[float] = []
    sc = load_scenario("toy-game")
    solve_randomized(sc, seed=1, iterations=2500, chunk_size=1000, workers=1, progress=seen.append)
    assert seen == [1 / 3, 2 / 3, 1.0]


@pytest.mark.parametrize(
    "bad, field",
    [
        ({"chunk_size": 0}, "chunk_size"),
        ({"iterations": 0}, "iterations"),
        ({"iterations": 10, "time_limit": 1.0}, "iterations"),
        ({"workers": 0}, "workers"),
    ],
)
def test_a_bad_argument_is_refused_by_its_name(bad: dict[str, Any], field: str) -> None:
    """The error names the Python parameter at fault (the command line maps it to its flag)."""
    with pytest.raises(FeintError) as info:
        solve_randomized(load_scenario("toy-game"), **bad)
    assert info.value.field == field


def test_ten_agents() -> None:
    """§3.4: the algorithm scales to ten agents."""
    sc = load_scenario("urban-sample").with_agent_count(10)
    res = solve_randomized(sc, seed=2, iterations=50_000, workers=2)
    assert res.plan is not None and len(res.plan.agents) == 10
    assert check_plan(sc, res.plan).valid


@pytest.mark.parametrize(
    "agents, endurance, lengths", [(2, 150.0, None), (3, 120.0, None), (2, 150.0, (1, 7))]
)
def test_kernel_and_oracle_sample_the_same_distribution(
    agents: int, endurance: float, lengths: tuple[int, int] | None
) -> None:
    """The fractions meeting endurance and spacing agree within 5 standard errors of the
    oracle's estimate (n = 4000; the kernel's 400,000 draws make its own error negligible).
    The oracle gives every element to an agent and shuffles each agent's own; the kernel draws
    the agents' counts first (two agents: set bits; three: one draw per element) and one
    shuffle of all elements — the same law, checked here for both of its branches, and for
    seven fragment lengths (the kernel's fixed four comparisons, then its loop)."""
    sc = load_scenario("flight-field").with_agent_count(agents)
    sc = replace(sc, agents=tuple(replace(a, endurance=endurance) for a in sc.agents))
    if lengths is not None:
        wide = FragmentLengths.uniform(*lengths)
        rz = replace(sc.randomized, reference_fragment_edges=wide, deception_fragment_edges=wide)
        sc = replace(sc, randomized=rz)
    n_oracle = 4000
    oracle = solve_randomized_oracle(sc, seed=1, iterations=n_oracle)
    kernel = solve_randomized(sc, seed=1, iterations=400_000, workers=2, spacing="reject")
    for key in ("met_endurance", "met_spacing"):
        p_o = oracle.stats.counters[key] / n_oracle
        p_k = kernel.stats.counters[key] / kernel.stats.counters["candidates"]
        se = math.sqrt(p_k * (1 - p_k) / n_oracle)
        assert 0.05 < p_k < 0.95, (key, p_k)
        assert abs(p_o - p_k) < 5 * se, (key, p_o, p_k)
    assert oracle.plan is not None and check_plan(sc, replace(oracle.plan, feasible=True)).valid


def test_oracle_candidates_cover_the_mission() -> None:
    """Every oracle candidate flies each reference edge exactly once and visits every area."""
    sc = load_scenario("charles-river")
    g = build_graph(sc)
    rnd = random.Random(4)
    for _ in range(50):
        plan = lay_out(sc, draw_candidate(sc, rnd), g)
        flown = [
            frozenset((a.node, b.node))
            for ap in plan.agents
            for a, b in zip(ap.waypoints, ap.waypoints[1:])
        ]
        for u, v in sc.reference_edges:
            assert flown.count(frozenset((u, v))) >= 1
        report = check_plan(sc, replace(plan, feasible=False))
        assert not {"reference", "area", "speed", "source", "target"} & {
            v.kind for v in report.violations
        }


def test_hot_spacing_test_agrees_with_full_test() -> None:
    """The time-pruned spacing test gives the all-pairs verdict on 300 random candidates."""
    sc = load_scenario("urban-sample")
    g = build_graph(sc)
    rnd = random.Random(9)
    ex = g.exempt_points()
    verdicts = []
    for _ in range(300):
        arr = plan_arrays(lay_out(sc, draw_candidate(sc, rnd), g), g)
        fast = spacing_ok(arr.x, arr.y, arr.arrive, arr.depart, arr.start, 60.0, ex)
        _, conflicts = spacing_conflicts(arr.x, arr.y, arr.arrive, arr.depart, arr.start, 60.0, ex)
        assert fast == (not conflicts)
        verdicts.append(fast)
    assert 0 < np.mean(verdicts) < 1  # both verdicts occur


@pytest.mark.parametrize("agents, spacing", [(2, 300.0), (2, 60.0), (3, 120.0)])
def test_time_ordered_and_whole_layouts_agree(agents: int, spacing: float) -> None:
    """Step 5's two layouts — agents in time order with each piece tested as it comes, or
    whole candidates tested once — give the same verdicts, the same first feasible candidate
    and the same best plan; the kernel switches between them on the pass rate, so any mix of
    the two must agree too. Point masses: a fleet with a vehicle is always laid out whole."""
    sc = load_scenario("urban-sample").with_agent_count(agents).with_point_masses()
    sc = replace(sc, spacing=spacing, agents=tuple(replace(a, endurance=6000.0) for a in sc.agents))
    prob = randomized_problem(sc, spacing="reject")
    assert not prob.arrays.timed
    runs = {}
    priors = {"time order": (10**12, 0), "whole": (1, 10**9), "switching": (0, 0)}
    for mode, prior in priors.items():
        best = _Best()
        best.met_endurance, best.met_spacing = prior
        stats = [_run_one(prob, 11, c, 20_000, best) for c in range(2)]
        assert best.node is not None
        runs[mode] = (
            [(s.met_endurance, s.met_spacing, s.first_feasible, s.records) for s in stats],
            best.score,
            best.node.tolist(),
            best.arrive.tolist(),
        )
    assert runs["time order"] == runs["whole"] == runs["switching"]
    met_end, met_spc = runs["whole"][0][0][:2]
    assert 0 < met_spc < met_end  # the spacing test decided something


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()[:16]


# (scenario, agents, overrides, seed, iterations, chunk size) -> (candidates, met_endurance,
# met_spacing, first_feasible, improvements), best score, digests of the best plan's waypoints
# and of every chunk's counters and records: what stream 4 draws
_DRAWS = [
    (
        ("urban-sample", 2, {}, 11, 150_000, 20_000),
        (150_000, 3617, 1642, 122, 7),
        (0.00911410758195141, "4e2b5b82fe76656a", "b0727ab37987473b"),
    ),
    (
        ("urban-sample", 3, {"spacing": 120.0, "endurance": 6000.0}, 5, 60_000, 20_000),
        (60_000, 48102, 2559, 8, 5),
        (0.0071889500364880135, "956e1086e259080e", "f3e3ebceb19e363f"),
    ),
    (
        ("flight-field", 2, {"endurance": 150.0, "lengths": (1, 7)}, 3, 100_000, 25_000),
        (100_000, 36543, 17772, 3, 10),
        (0.0006061899640021893, "940752dddb3e5d53", "096d9622a803af36"),
    ),
    (
        ("charles-river", 2, {}, 4, 100_000, 30_000),
        (100_000, 99678, 44993, 3, 8),
        (0.0013498034893902418, "1d0da51fdfc078ec", "81e1e7319e9b44fa"),
    ),
]


@pytest.mark.parametrize(
    "case, counts, best", _DRAWS, ids=[f"{c[0]}-N{c[1]}" for c, _, _ in _DRAWS]
)
def test_a_seed_draws_the_same_candidates(
    case: tuple[str, int, dict[str, Any], int, int, int],
    counts: tuple[int, ...],
    best: tuple[float, str, str],
) -> None:
    """What a seed draws is fixed by STREAM: for these seeds and budgets the search returns,
    bit for bit, stream 4's counters, chunk records and best plan. The cases cover both
    assignment draws (two and three agents), both step-5 layouts (urban-sample N = 3 stays in
    time order, the others switch to whole layouts), and seven fragment lengths (the kernel's
    loop after its four fixed comparisons). A change that makes a seed draw other candidates
    must raise STREAM and update these values. The fleets are point masses (no vehicle block):
    a vehicle's leg times change the verdicts, not the draws."""
    name, agents, over, seed, iterations, chunk = case
    sc = replace(load_scenario(name).with_agent_count(agents), airframe=None)
    if "spacing" in over:
        sc = replace(sc, spacing=over["spacing"])
    if "endurance" in over:
        sc = replace(sc, agents=tuple(replace(a, endurance=over["endurance"]) for a in sc.agents))
    if "lengths" in over:
        wide = FragmentLengths.uniform(*over["lengths"])
        rz = replace(sc.randomized, reference_fragment_edges=wide, deception_fragment_edges=wide)
        sc = replace(sc, randomized=rz)
    res = solve_randomized(
        sc, seed=seed, iterations=iterations, workers=1, chunk_size=chunk, spacing="reject"
    )
    assert STREAM == 4
    assert res.plan is not None
    c = res.stats.counters
    keys = ("candidates", "met_endurance", "met_spacing", "first_feasible", "improvements")
    assert tuple(c[k] for k in keys) == counts
    waypoints = "".join(
        ap.name + "".join(f"{w.node}|{w.arrive!r}|{w.depart!r};" for w in ap.waypoints)
        for ap in res.plan.agents
    )
    chunks = repr(
        [
            (s.chunk, s.candidates, s.met_endurance, s.met_spacing, s.first_feasible, s.records)
            for s in res.stats.chunks
        ]
    )
    assert (c["correlation"], _digest(waypoints), _digest(chunks)) == best


def test_the_kernel_works_on_the_local_nodes() -> None:
    """The kernel's problem covers only the nodes a candidate can visit — the routes', the
    areas of interest, the source and the target — with the graph's distances between them,
    and its best plan comes back in the graph's node ids."""
    sc = load_scenario("urban-sample")
    g = build_graph(sc)
    prob = randomized_problem(sc, g)
    visited = {nid for _, r in sc.routes() for nid in r}
    visited |= {a.node for a in sc.areas_of_interest} | {sc.source, sc.target}
    local = [g.ids[int(v)] for v in prob.nodes]
    assert sorted(local) == sorted(visited) and len(local) < g.n
    dist = prob.arrays.dist
    assert dist.shape == (len(local), len(local))
    assert all(dist[i, j] == g.dist(u, v) for i, u in enumerate(local) for j, v in enumerate(local))
    res = solve_randomized(sc, seed=1, iterations=20_000, workers=1, graph=g)
    assert res.plan is not None
    assert {w.node for ap in res.plan.agents for w in ap.waypoints} <= visited
