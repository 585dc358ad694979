"""Adversaries that name the reference route from what the observers see (thesis §3.2).

Thesis §3.2 sets the game: player one (the UAVs) flies the reference route p_r and deception
routes; player two (the ground observers) watches the routes of R = {p_r} ∪ deception routes and
names one as the convoy's route. The observation model is the one of docs/formats.md §3 (the
kernel :func:`feint._kernels.correlation.route_observations`): each flight of a route edge — a
*pass* — yields ``(s(u), depart_u)`` and ``(s(v), arrive_v)`` on that route. With Assumption 2's
imperfect sensing (a detection probability q on every edge flown), each pass is seen
independently with probability ``q`` (:func:`see`), so an edge flown twice has two chances;
``q = 1`` sees everything.

Every adversary returns a posterior over R, an array in ``scenario.routes()`` order:

* ``coverage`` — the reference is always fully flown, so under "r is the reference" each of its
  edges is missed with probability (1 - q) if flown once: the likelihood is taken ∝
  (1 - q)^(unseen edges of r), a heuristic (an edge flown k times is missed with probability
  (1 - q)^k, and the observer cannot count the passes it missed); at q = 1, uniform over the
  fully seen routes (uniform over all if none is);
* ``density`` — seen passes per edge; the route(s) with the highest mean;
* ``order`` — |ρ_r| of eq. 3.1 (thesis §3.3.3) on the seen observations: the reference flown in
  order is the thesis's clue; the largest |ρ_r| among routes with a defined ρ;
* ``timing`` — the mean time of a route's seen observations: the route reconnoitred earliest
  (the convoy follows its reconnaissance), among the routes seen at all;
* ``learned`` — :class:`LearnedAdversary`, Problem 3's player two who knows the method and
  learns from its plans what tells the reference apart;
* ``bayes`` — :class:`BayesAdversary`, the player two of the game of §3.2
  (:mod:`feint.planning.game.report`): he sees which route edges were seen, and names the route most
  likely under the method's mixture as its training plans show it — the best response to the method
  on the game's observations, as the training plans estimate it.

The *ambush success* of a posterior is P(top guess is the reference) with ties broken
uniformly, ``[ref ∈ argmax] / |argmax|`` (:func:`ambush_success`): a plan symmetric in two
routes scores exactly chance.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from feint._kernels.correlation import observed_rho, route_observations
from feint.core.arrays import plan_arrays
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import check_q
from feint.core.plan import Plan
from feint.core.scenario import Scenario

#: The adversaries that need no training, in report order.
STATIC = ("coverage", "density", "order", "timing")
#: Every adversary, in report order.
ADVERSARIES = (*STATIC, "learned", "bayes")
#: Feature names of :func:`route_features` (per route, per plan).
FEATURES = (
    "coverage",
    "passes_per_edge",
    "abs_rho",
    "rho",
    "rho_defined",
    "first_seen",
    "last_seen",
    "mean_seen",
    "spread",
    "agents_seen",
)
#: Folds of the cross-validations: the learned adversary's held-out check and ``balanced``.
FOLDS = 5
# relative tolerance for ties between adversary scores
_TIE = 1e-9


@dataclass(frozen=True)
class Passes:
    """The passes of a plan over the routes of R (docs/formats.md §3), one row per pass.

    Attributes
    ----------
    names : list of str
        Route names in ``scenario.routes()`` order.
    edges : ndarray of int, shape (R,)
        Edge count of each route.
    route, edge, agent : ndarray of int, shape (P,)
        Route index, edge index along the route (0 = the edge leaving its first node) and agent
        index of each pass.
    s, t : ndarray of float, shape (P, 2)
        The pass's two observations: ``(s(u), s(v))`` and ``(depart_u, arrive_v)``.
    end : float
        The mission's end time (last arrival of any agent; 1 for an empty plan).
    agents : int
        Number of agents of the plan.
    """

    names: list[str]
    edges: np.ndarray
    route: np.ndarray
    edge: np.ndarray
    agent: np.ndarray
    s: np.ndarray
    t: np.ndarray
    end: float
    agents: int

    def subset(self, mask: np.ndarray) -> Passes:
        """The passes where ``mask`` holds."""
        return dataclasses.replace(
            self,
            route=self.route[mask],
            edge=self.edge[mask],
            agent=self.agent[mask],
            s=self.s[mask],
            t=self.t[mask],
        )


def plan_passes(scenario: Scenario, plan: Plan, graph: EnvironmentGraph | None = None) -> Passes:
    """Every pass of ``plan`` over the routes of R, from the one observation kernel.

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> sc = load_scenario("toy-game")
    >>> plan_passes(sc, Plan(sc.name, "manual", agents=())).edges.tolist()
    [2, 2]
    """
    graph = graph if graph is not None else build_graph(scenario)
    pos, s_of, _, names = graph.route_arrays()
    n_edges = np.array([len(r) - 1 for _, r in scenario.routes()], dtype=np.int64)
    end = max((a.waypoints[-1].arrive for a in plan.agents if a.waypoints), default=0.0)
    arr = plan_arrays(plan, graph)
    rows: list[tuple[int, int, float, float]] = []
    if names and not (arr.node < 0).any():
        rows = route_observations(arr.node, arr.arrive, arr.depart, arr.start, pos, s_of)
    # the kernel yields each pass as two consecutive observations of one route
    obs = np.array([(r, a, s, t) for r, a, s, t in rows], dtype=np.float64).reshape(-1, 2, 4)
    route = obs[:, 0, 0].astype(np.int64)
    s = obs[:, :, 2]
    edge = np.zeros(len(route), dtype=np.int64)
    for r in range(len(names)):
        here = route == r
        if here.any():
            # s is strictly increasing along a simple route: the edge starts at the smaller s
            lo = np.minimum(s[here, 0], s[here, 1])
            edge[here] = np.searchsorted(s_of[r, : n_edges[r] + 1], lo, side="left")
    return Passes(
        names=list(names),
        edges=n_edges,
        route=route,
        edge=np.minimum(edge, np.maximum(n_edges[route] - 1, 0)) if len(route) else edge,
        agent=obs[:, 0, 1].astype(np.int64),
        s=s,
        t=obs[:, :, 3],
        end=float(end) if end > 0 else 1.0,
        agents=len(plan.agents),
    )


def see(passes: Passes, q: float = 1.0, seed: int | np.random.Generator | None = None) -> Passes:
    """The passes the observers see: each independently with probability ``q`` (thesis §3.2,
    Assumption 2); ``q = 1`` sees all of them and draws nothing.

    Parameters
    ----------
    passes : Passes
        All passes of a plan (:func:`plan_passes`).
    q : float
        Per-pass detection probability, in (0, 1].
    seed : int, Generator or None
        Seed of the draws; the same seed sees the same passes.
    """
    q = check_q(q)
    if q >= 1.0:
        return passes
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    return passes.subset(rng.random(len(passes.route)) < q)


# ---------------------------------------------------------------------------------------------
# Per-route statistics of the seen passes


def seen_edges(passes: Passes) -> np.ndarray:
    """Distinct edges seen on each route, shape (R,)."""
    out = np.zeros(len(passes.names), dtype=np.int64)
    for r in range(len(passes.names)):
        out[r] = len(np.unique(passes.edge[passes.route == r]))
    return out


def route_rho(passes: Passes) -> np.ndarray:
    """ρ_r of eq. 3.1 (thesis §3.3.3) on the seen observations, NaN where undefined (fewer than
    two observations, or no spread in s or t): the kernel's own computation
    (:func:`feint._kernels.correlation.observed_rho`) on a subset of the observations; at q = 1 it
    equals :func:`feint.evaluation.metrics.correlations` (a test checks it)."""
    n = len(passes.names)
    cnt = np.bincount(passes.route, minlength=n).astype(np.int64) * 2
    width = max(int(cnt.max(initial=0)), 2)
    obs_s = np.zeros((n, width))
    obs_t = np.zeros((n, width))
    for r in range(n):
        here = passes.route == r
        # a pass's two observations in order, passes in plan order: the kernel's order
        obs_s[r, : cnt[r]] = passes.s[here].ravel()
        obs_t[r, : cnt[r]] = passes.t[here].ravel()
    return np.asarray(observed_rho(obs_s, obs_t, cnt))


def _argmax_posterior(score: np.ndarray, eligible: np.ndarray | None = None) -> np.ndarray:
    """Uniform over the routes of highest score (among ``eligible``); uniform over all if none
    is eligible."""
    n = len(score)
    ok = np.isfinite(score) if eligible is None else eligible & np.isfinite(score)
    if n == 0:
        return np.zeros(0)
    if not ok.any():
        return np.full(n, 1.0 / n)
    best = score[ok].max()
    top = ok & (score >= best - _TIE * max(1.0, abs(best)))
    return np.asarray(top / top.sum(), dtype=np.float64)


# ---------------------------------------------------------------------------------------------
# The static adversaries


def coverage_posterior(seen: Passes, q: float = 1.0) -> np.ndarray:
    """P(r is the reference | the edges seen) ∝ (1 - q)^(unseen edges of r): the reference is
    fully flown, and an edge flown once is missed with probability 1 - q (Assumption 2; a
    heuristic for edges flown more often, whose missed passes the observer cannot count). At
    q = 1 it is uniform over the fully seen routes, uniform over all if none is."""
    unseen = seen.edges - seen_edges(seen)
    if q >= 1.0:
        full = unseen == 0
        n = len(unseen)
        if not full.any():
            return np.full(n, 1.0 / max(n, 1))
        return np.asarray(full / full.sum(), dtype=np.float64)
    like = (1.0 - q) ** unseen.astype(np.float64)
    return np.asarray(like / like.sum(), dtype=np.float64)


def density_posterior(seen: Passes, q: float = 1.0) -> np.ndarray:
    """Uniform over the routes with the most seen passes per edge."""
    count = np.bincount(seen.route, minlength=len(seen.names)).astype(np.float64)
    return _argmax_posterior(count / np.maximum(seen.edges, 1))


def order_posterior(seen: Passes, q: float = 1.0) -> np.ndarray:
    """Uniform over the routes of largest |ρ_r| (eq. 3.1, thesis §3.3.3) among those with a
    defined ρ: certainty grows with correlation (thesis §3.2, Assumptions 5 and 6), so the
    reference flown in order is the clue the thesis's score hides."""
    return _argmax_posterior(np.abs(route_rho(seen)))


def _times(seen: Passes, r: int) -> np.ndarray:
    return np.asarray(seen.t[seen.route == r].ravel(), dtype=np.float64)


def timing_posterior(seen: Passes, q: float = 1.0) -> np.ndarray:
    """Uniform over the routes whose seen observations have the earliest mean time, among the
    routes seen at all: the convoy follows its reconnaissance, so the route scouted first is
    the guess."""
    n = len(seen.names)
    mean = np.full(n, np.nan)
    for r in range(n):
        t = _times(seen, r)
        if len(t):
            mean[r] = t.mean() / seen.end
    return _argmax_posterior(-mean)


STATIC_ADVERSARIES: dict[str, Callable[[Passes, float], np.ndarray]] = {
    "coverage": coverage_posterior,
    "density": density_posterior,
    "order": order_posterior,
    "timing": timing_posterior,
}


def ambush_success(posterior: np.ndarray, reference: int = 0) -> float:
    """P(the top guess is the reference) with ties broken uniformly:
    ``[reference ∈ argmax] / |argmax|``.

    Examples
    --------
    >>> ambush_success(np.array([0.5, 0.5]))
    0.5
    >>> ambush_success(np.array([0.2, 0.8]))
    0.0
    """
    p = np.asarray(posterior, dtype=np.float64)
    if p.size == 0:
        return 0.0
    best = p.max()
    top = p >= best - _TIE * max(1.0, abs(best))
    return float(top[reference]) / float(top.sum())


def entropy_bits(posterior: np.ndarray) -> float:
    """Shannon entropy of a posterior in bits."""
    p = np.asarray(posterior, dtype=np.float64)
    p = p[p > 0]
    return float(-(p * np.log2(p)).sum())


def static_posteriors(seen: Passes, q: float = 1.0) -> dict[str, np.ndarray]:
    """Every static adversary's posterior, in :data:`STATIC` order."""
    return {name: fn(seen, q) for name, fn in STATIC_ADVERSARIES.items()}


def disclosure(passes: Passes) -> dict[str, float]:
    """Each static adversary's ambush success on a plan at q = 1 (the ``disclosure`` metric of
    docs/formats.md §3): 1 names the reference, 1/|R| is chance on a symmetric plan."""
    if not passes.names:
        return {}
    return {name: ambush_success(p) for name, p in static_posteriors(passes).items()}


def posteriors(
    scenario: Scenario, plan: Plan, graph: EnvironmentGraph | None = None
) -> dict[str, dict[str, float]]:
    """Each static adversary's posterior over the routes of a plan at q = 1, by route name.

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> sc = load_scenario("toy-game")
    >>> posteriors(sc, Plan(sc.name, "manual", agents=()))["coverage"]
    {'reference': 0.5, 'deception-1': 0.5}
    """
    ps = plan_passes(scenario, plan, graph)
    return {
        name: {r: float(v) for r, v in zip(ps.names, p, strict=True)}
        for name, p in static_posteriors(ps).items()
    }


# ---------------------------------------------------------------------------------------------
# The adversary that knows the method (thesis §3.2, Problem 3)


def swap_reference(scenario: Scenario, h: int) -> Scenario:
    """The scenario under the hypothesis "route h is the reference": the reference exchanged
    with deception route h (``h`` indexes ``scenario.routes()``; 0 is the scenario itself). The
    source, target, areas of interest, fleet and budget stay.

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> sc = load_scenario("toy-game")
    >>> swap_reference(sc, 1).reference_route
    ('s', 'z', 't')
    """
    n = 1 + len(scenario.deception_routes)
    if isinstance(h, bool) or not isinstance(h, int) or not 0 <= h < n:
        raise FeintError("hypothesis", f"must be a route index in 0..{n - 1}, got {h!r}")
    if h == 0:
        return scenario
    dec = list(scenario.deception_routes)
    ref = scenario.reference_route
    new_ref, dec[h - 1] = dec[h - 1], ref
    return dataclasses.replace(
        scenario,
        reference_route=new_ref,
        deception_routes=tuple(dec),
        source=scenario.source,
        target=scenario.target,
    )


def route_features(seen: Passes) -> np.ndarray:
    """The :data:`FEATURES` of each route on a plan's seen passes, shape (R, F): coverage share,
    seen passes per edge, |ρ|, signed ρ (0 where undefined) and whether it is defined, first,
    last and mean seen time and their standard deviation as fractions of the mission's end
    time (1 where a route is unseen), and the share of the agents seen on it."""
    n = len(seen.names)
    out = np.zeros((n, len(FEATURES)))
    rho = route_rho(seen)
    cover = seen_edges(seen) / np.maximum(seen.edges, 1)
    count = np.bincount(seen.route, minlength=n) / np.maximum(seen.edges, 1)
    for r in range(n):
        t = _times(seen, r) / seen.end
        defined = not math.isnan(rho[r])
        agents = len(np.unique(seen.agent[seen.route == r])) / max(seen.agents, 1)
        out[r] = (
            cover[r],
            count[r],
            abs(rho[r]) if defined else 0.0,
            rho[r] if defined else 0.0,
            float(defined),
            t.min() if len(t) else 1.0,
            t.max() if len(t) else 1.0,
            t.mean() if len(t) else 1.0,
            t.std() if len(t) else 0.0,
            agents,
        )
    return out


@dataclass
class LearnedAdversary:
    """Player two of the repeated game, who "will undoubtedly discover player one's deception"
    (thesis §3.2, Game One) and plays Problem 3's two-player zero-sum game knowing the method:
    it has watched the method plan the same environment under every hypothesis "route h is the
    reference" (:func:`swap_reference`) and learned what tells the reference apart.

    Model: a binary logistic regression on (route, plan) rows with label "this route is the
    hypothesis' reference", on the :func:`route_features` standardised *per route* (the mean
    and standard deviation of that route's features over all training plans). The posterior
    over R is ∝ the predicted odds, normalised — a conditional logit in effect. Logistic
    regression because the training sets are small (T plans per hypothesis) and its odds are
    smooth and calibrated, where a tree ensemble would overfit them; L2-regularised (C = 1),
    fitted by deterministic L-BFGS. Per-route standardisation removes what a route *is* (its
    length, where it lies): under balanced hypotheses those carry no information, and a model
    keying on them would name the same route on every plan. No route identity or length is fed.

    The model is kept only where it predicts held-out plans better than the uniform guess: the
    mean negative log-likelihood of the held-out plans' references under its posterior
    (``FOLDS``-fold, stratified by hypothesis, over the hypotheses with two training plans or
    more); where no hypothesis has two, it is kept unchecked. A model fitted on plans that carry
    no tell still has odds that differ by route — noise, shaped by each route's feature
    distribution — and its top guess then falls on some routes more often than on others
    whichever is the reference; naming the scenario's own reference more often than chance that
    way is luck, not disclosure. The adversary that knows the method bets only on what it can
    confirm, and is otherwise uniform (every route tied).

    Build with :meth:`fit`; with no usable training plan it is uniform.
    """

    mean: np.ndarray
    scale: np.ndarray
    model: Any | None
    #: Held-out mean negative log-likelihood of the reference (NaN where not validated).
    held_out: float = math.nan

    @classmethod
    def fit(
        cls, training: Sequence[tuple[Passes, int]], seed: int | None = 0, check: bool = True
    ) -> LearnedAdversary:
        """Fit on ``(seen passes, index of the hypothesis' reference)`` pairs.

        Parameters
        ----------
        training : sequence of (Passes, int)
            The seen passes of each training plan (all with the routes in the same order) and
            the index of the route that was the reference when it was planned.
        seed : int or None
            Seed of the classifier (``random_state``).
        check : bool
            Keep the model only where it beats the uniform guess on held-out plans (the class
            docstring); False keeps it unchecked, to see what it would name.
        """
        if not training:
            return cls(np.zeros(0), np.zeros(0), None)
        feats = np.stack([route_features(p) for p, _ in training])  # (n, R, F)
        refs = np.array([h for _, h in training], dtype=np.int64)
        mean, scale = _route_scale(feats)
        model = _logit(feats, refs, mean, scale, seed)
        if model is None or not check:
            return cls(mean, scale, model)
        # stratified folds over the hypotheses with two plans or more: the j-th plan of each in
        # fold j % folds, a hypothesis with one plan always in the fitting part, so that every
        # fitting part has every hypothesis; no hypothesis with two: not validated, kept
        counts = np.bincount(refs)
        several = counts[counts >= 2]
        folds = min(FOLDS, int(several.min())) if several.size else 0
        rank = np.full(len(refs), -1, dtype=np.int64)
        for h in np.flatnonzero(counts >= 2):
            rank[refs == h] = np.arange(int(counts[h]))
        loss: list[float] = []
        for f in range(folds if folds >= 2 else 0):
            held = (rank >= 0) & (rank % folds == f)
            m_f, s_f = _route_scale(feats[~held])
            fold_model = _logit(feats[~held], refs[~held], m_f, s_f, seed)
            for x, h in zip(feats[held], refs[held], strict=True):
                post = _posterior(fold_model, (x - m_f) / s_f)
                loss.append(-math.log(max(float(post[h]), 1e-300)))
        held_out = float(np.mean(loss)) if loss else math.nan
        if held_out >= math.log(feats.shape[1]):
            return cls(mean, scale, None, held_out)
        return cls(mean, scale, model, held_out)

    def posterior(self, seen: Passes, q: float = 1.0) -> np.ndarray:
        """The posterior over R on one plan's seen passes."""
        n = len(seen.names)
        if self.model is None or n == 0:
            return np.full(n, 1.0 / max(n, 1))
        return _posterior(self.model, (route_features(seen) - self.mean) / self.scale)


def _route_scale(feats: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-route mean and standard deviation of ``feats`` (n, R, F) over its plans."""
    scale = feats.std(axis=0)
    scale[scale < 1e-12] = 1.0
    return feats.mean(axis=0), scale


def _logit(
    feats: np.ndarray, refs: np.ndarray, mean: np.ndarray, scale: np.ndarray, seed: int | None
) -> Any | None:
    """The logistic regression of :class:`LearnedAdversary` on standardised ``feats`` with
    reference ``refs[k]`` in plan k; None when the rows carry one label only."""
    labels = np.zeros(feats.shape[:2], dtype=np.int64)
    labels[np.arange(len(refs)), refs] = 1
    y = labels.ravel()
    if y.size == 0 or y.min() == y.max():
        return None
    from sklearn.linear_model import LogisticRegression  # type: ignore[import-untyped]

    model = LogisticRegression(C=1.0, max_iter=1000, random_state=seed)
    model.fit(((feats - mean) / scale).reshape(-1, feats.shape[2]), y)
    return model


def _posterior(model: Any | None, x: np.ndarray) -> np.ndarray:
    """The posterior over R of one plan's standardised features ``x`` (R, F): the odds
    normalised; uniform without a model."""
    if model is None:
        return np.full(x.shape[0], 1.0 / max(x.shape[0], 1))
    logit = model.decision_function(x)
    w = np.exp(logit - logit.max())
    return np.asarray(w / w.sum())


def seen_key(seen: Passes) -> tuple[tuple[int, int], ...]:
    """The game's observation of a plan's seen passes: the set of (route, edge) seen."""
    return tuple(sorted({(int(r), int(e)) for r, e in zip(seen.route, seen.edge, strict=True)}))


@dataclass
class BayesAdversary:
    """Player two of the game of thesis §3.2 against the method's empirical mixture.

    The observation O is the set of route edges seen (:func:`seen_key`); the training plans of
    hypothesis h estimate P(O | h) by the share n_h(O) / n_h of its plans that showed O. With
    balanced hypotheses the posterior over R is ∝ that share (uniform on an observation no training
    plan showed). Shares rather than smoothed counts: two hypotheses that always show the same
    observation tie, however many plans each found. It ignores times and order, which the learned
    adversary weighs, so against a method its success tends to the best that edge sets allow — the
    value of the game of edge sets for the method's mixture, at most the value of the game of passes
    (:func:`feint.planning.game.solve_game`). On a scenario where nearly every plan's
    observation is new (many route edges) it stays near uniform.
    """

    counts: dict[tuple[tuple[int, int], ...], np.ndarray]
    totals: np.ndarray

    @classmethod
    def fit(cls, training: Sequence[tuple[Passes, int]], routes: int) -> BayesAdversary:
        """Count each hypothesis' observations; ``routes`` is |R|."""
        counts: dict[tuple[tuple[int, int], ...], np.ndarray] = {}
        totals = np.zeros(routes)
        for seen, h in training:
            counts.setdefault(seen_key(seen), np.zeros(routes))[h] += 1
            totals[h] += 1
        return cls(counts, totals)

    def posterior(self, seen: Passes, q: float = 1.0) -> np.ndarray:
        """The posterior over R on one plan's seen passes."""
        n = len(self.totals)
        if n == 0:
            return np.zeros(0)
        hits = self.counts.get(seen_key(seen), np.zeros(n))
        share = np.divide(hits, self.totals, out=np.zeros(n), where=self.totals > 0)
        total = share.sum()
        return np.asarray(share / total) if total > 0 else np.full(n, 1.0 / n)


__all__ = [
    "ADVERSARIES",
    "FEATURES",
    "STATIC",
    "BayesAdversary",
    "LearnedAdversary",
    "Passes",
    "ambush_success",
    "check_q",
    "coverage_posterior",
    "density_posterior",
    "disclosure",
    "entropy_bits",
    "order_posterior",
    "plan_passes",
    "posteriors",
    "route_features",
    "route_rho",
    "see",
    "seen_edges",
    "seen_key",
    "static_posteriors",
    "swap_reference",
    "timing_posterior",
]
