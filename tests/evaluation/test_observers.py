"""The adversaries of feint.evaluation.observers (thesis §3.2) on hand-built plans with known
answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from feint.core.errors import FeintError
from feint.core.graph import build_graph
from feint.core.scenario import load_scenario
from feint.drawing.plots import plot_plan
from feint.evaluation.metrics import correlations, observations, plan_metrics
from feint.evaluation.observers import (
    STATIC,
    LearnedAdversary,
    ambush_success,
    coverage_posterior,
    entropy_bits,
    plan_passes,
    posteriors,
    route_rho,
    see,
    static_posteriors,
    swap_reference,
)
from tests.conftest import make_plan


def toy_reference_only():  # type: ignore[no-untyped-def]
    sc = load_scenario("toy-game")
    return sc, make_plan(sc, [[("s", 0, 0), ("y", 1, 1), ("t", 2, 2)]])


def toy_symmetric():  # type: ignore[no-untyped-def]
    """Two agents fly Y and Z at the same times: nothing tells the routes apart."""
    sc = load_scenario("toy-game").with_agent_count(2)
    plan = make_plan(
        sc,
        [[("s", 0, 0), ("y", 1, 1), ("t", 2, 2)], [("s", 0, 0), ("z", 1, 1), ("t", 2, 2)]],
    )
    return sc, plan


def test_reference_only_plan_is_named_with_certainty() -> None:
    """Only the reference is flown: coverage names it with probability 1, and so does every
    static adversary (the unflown route has no passes, no ρ, no times)."""
    sc, plan = toy_reference_only()
    post = posteriors(sc, plan)
    assert post["coverage"] == {"reference": 1.0, "deception-1": 0.0}
    for name in STATIC:
        assert ambush_success(np.array(list(post[name].values()))) == 1.0


def test_symmetric_plan_scores_chance_for_every_static_adversary() -> None:
    """A plan symmetric in the two routes leaves every static adversary at chance 0.5."""
    sc, plan = toy_symmetric()
    ps = plan_passes(sc, plan)
    for name, p in static_posteriors(ps).items():
        assert p.tolist() == [0.5, 0.5], name
        assert ambush_success(p) == 0.5
        assert entropy_bits(p) == pytest.approx(1.0)
    assert plan_metrics(sc, plan).disclosure == dict.fromkeys(STATIC, 0.5)


def test_passes_are_the_one_observation_model() -> None:
    """The passes regroup the kernel's observations: metrics.observations (built on them) and
    the eq. 3.1 ρ on all passes agree with the kernel's correlations."""
    sc, plan = toy_symmetric()
    ps = plan_passes(sc, plan)
    assert ps.edges.tolist() == [2, 2] and len(ps.route) == 4
    assert sorted(zip(ps.route.tolist(), ps.edge.tolist())) == [(0, 0), (0, 1), (1, 0), (1, 1)]
    obs = observations(sc, plan)
    assert obs["reference"] == [(0, 0.0, 0.0), (0, 1.0, 1.0), (0, 1.0, 1.0), (0, 2.0, 2.0)]
    _, rho = correlations(sc, plan)
    assert route_rho(ps).tolist() == pytest.approx([rho["reference"], rho["deception-1"]])


def test_plan_metrics_gain_route_coverage_and_disclosure() -> None:
    """route_coverage is the share of each route's edges flown; correlation keeps its value."""
    sc, plan = toy_reference_only()
    m = plan_metrics(sc, plan)
    assert m.route_coverage == {"reference": 1.0, "deception-1": 0.0}
    assert m.disclosure == dict.fromkeys(STATIC, 1.0)
    assert m.correlation == correlations(sc, plan)[0]


def test_partial_sight_is_reproducible_by_seed() -> None:
    """q < 1: the same seed sees the same passes; q = 1 sees all of them."""
    sc = load_scenario("flight-field")
    ref = sc.reference_route
    plan = make_plan(sc, [[(n, 3.0 * k, 3.0 * k) for k, n in enumerate(ref)]])
    ps = plan_passes(sc, plan, build_graph(sc))
    a, b = see(ps, 0.5, seed=7), see(ps, 0.5, seed=7)
    assert a.edge.tolist() == b.edge.tolist() and 0 < len(a.edge) < len(ps.edge)
    assert see(ps, 1.0, seed=1) is ps
    with pytest.raises(FeintError, match="q"):
        see(ps, 0.0)


def test_coverage_likelihood_under_partial_sight() -> None:
    """(1 - q)^unseen: reference fully seen (0 unseen), deception 1 of 2 edges seen."""
    sc = load_scenario("toy-game")
    plan = make_plan(sc, [[("s", 0, 0), ("y", 1, 1), ("t", 2, 2), ("z", 3, 3)]])
    post = coverage_posterior(plan_passes(sc, plan), q=0.5)
    assert post.tolist() == pytest.approx([1 / 1.5, 0.5 / 1.5])


def test_swap_reference_keeps_the_mission() -> None:
    """h = 0 is the scenario; h = 1 exchanges the two routes and keeps source and target."""
    sc = load_scenario("toy-game")
    assert swap_reference(sc, 0) is sc
    sw = swap_reference(sc, 1)
    assert sw.reference_route == ("s", "z", "t") and sw.deception_routes == (("s", "y", "t"),)
    assert (sw.source, sw.target, sw.agents) == (sc.source, sc.target, sc.agents)
    with pytest.raises(FeintError, match="hypothesis"):
        swap_reference(sc, 2)


def test_learned_adversary_without_training_is_uniform() -> None:
    sc, plan = toy_reference_only()
    assert LearnedAdversary.fit([]).posterior(plan_passes(sc, plan)).tolist() == [0.5, 0.5]


def test_ties_and_entropy() -> None:
    assert ambush_success(np.array([0.4, 0.4, 0.2])) == 0.5
    assert ambush_success(np.array([0.4, 0.4, 0.2]), reference=2) == 0.0
    assert entropy_bits(np.array([0.25] * 4)) == pytest.approx(2.0)
    assert math.isclose(entropy_bits(np.array([1.0, 0.0])), 0.0)


def test_plot_has_the_posterior_panel() -> None:
    """posteriors=True adds one panel below the 2 × (1 + windows) grid; the default keeps it."""
    sc, plan = toy_reference_only()
    assert len(plot_plan(sc, plan, windows=1).axes) == 4
    fig = plot_plan(sc, plan, windows=1, posteriors=True)
    assert len(fig.axes) == 5
    assert [t.get_text() for t in fig.axes[-1].get_legend().get_texts()] == [
        "reference",
        "deception-1",
    ]
