"""Numba kernel of the deceptive generator: plans that fly every route, found by annealing.

Thesis §3.3.1: "ideally, the agent paths need to be chosen such that … each edge e ∈ Em is
traversed in a random direction with uniform distribution to reduce certainty c. This is
feasible, if Tmax … or N … is sufficiently large." Algorithm 3.1 draws its candidates blindly,
and with every route selected almost none of them meet T_max (their joining flights are far
too long). This kernel searches instead: one call of :func:`anneal` is one seeded run of
simulated annealing over

* the *fragmenting*, drawn once per run: every route is cut into at least
  ``min_fragments`` (at most its edge count) consecutive fragments, their number set by the
  route's length alone (``ceil(edges / mean_edges)``), the cut points uniform;
* the *assignment and sequence*: one array of tokens, the elements (fragments and areas of
  interest), N − 1 agent separators and a last *park* separator; agent a flies the elements
  between separators a − 1 and a, and the elements after the park separator are not flown;
* the *orientation* of every fragment.

Moves: flip one fragment, swap two tokens, reverse a stretch of tokens (2-opt, flipping the
fragments in it) or move one token elsewhere; Metropolis acceptance under a geometric cooling.
The energy is the eq. 3.1 score over every route (:func:`~feint._kernels.correlation.correlate`,
the one implementation of the metric), plus

* ``w_max`` times the largest |ρ_r|;
* ``w_time`` times how far each route's mean observation time lies from the middle of the
  mission, |2 t̄_r / T_end − 1|, weighted by L_r as in eq. 3.1 (a route watched early or late
  stands out to an observer of timing, thesis Assumption 5);
* ``w_over`` times the agents' excess over T_max as a share of it, and per mandatory element
  parked (an area of interest; with ``strict``, a fragment of the reference too);
* ``w_drop`` times the length share of the routes with a parked fragment, each such route also
  scored at its worst (|ρ_r| = 1, skew 1). Leaving a route out can lower eq. 3.1 by at most its
  length share, so parking costs more than it can gain and pays only when T_max forces it.

With a single route — the reference and no deception route — there is nothing to hide: the
observer knows the route, and disorder would only lengthen the flights. The eq. 3.1 and timing
terms are then replaced by the longest flight as a share of the longest endurance, Problem 1's
min–max airborne time (thesis §2.2).

Accepted states within endurance that improve on the run's best and are plans — every route
flown, or with ``strict`` the reference and every area — are laid out and tested for ΔT spacing
(:func:`~feint._kernels.spacing.spacing_ok`, the checker's rule). With ``pb.delay`` a state
that breaks ΔT gets the launch delays that keep it (:func:`~feint._kernels.delays.delay_launches`)
and is scored again with them; without, it is passed over. The best such plan is the run's.

Without ``strict``, the fragmenting, the moves, the energy and the test of a plan treat every
route alike, so the plans a run returns have the same law whichever route is the reference
(thesis §3.2: "it is imperative to make no distinction between the deception routes and the
reference trajectory"). ``strict`` is for a fleet that cannot fly every route: the reference,
the mission, must then be told apart from the routes that may be given away.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from feint._kernels import _borrow, correlation, delays, problem, spacing, stream, turns
from feint._kernels._borrow import borrowed
from feint._kernels._cache import dependency_sources, drop_stale_cache, source_fingerprint
from feint._kernels.correlation import correlate
from feint._kernels.delays import delay_launches
from feint._kernels.problem import Problem
from feint._kernels.spacing import exempt_rows, spacing_ok
from feint._kernels.stream import Rng, below32, seed_state, step, unit
from feint._kernels.turns import leg_times


@njit(cache=True, nogil=True, inline="always")
def _next(rng: Rng) -> tuple[np.uint64, Rng]:
    """64 random bits and the next state of the generator of :mod:`feint._kernels.stream`."""
    r, s0, s1, s2, s3 = step(rng[0], rng[1], rng[2], rng[3])
    return r, (s0, s1, s2, s3)


@njit(cache=True, nogil=True, inline="always")
def _below(rng: Rng, n: int) -> tuple[int, Rng]:
    """An integer uniform on 0 .. n - 1, and the next state."""
    r, rng = _next(rng)
    # int64, not below32's uint64: numba would unify the two to a float where they meet
    return int(np.int64(below32(r >> np.uint64(32), n))), rng


@njit(cache=True, nogil=True)
def _fragment(
    pb: Problem,
    min_fragments: int,
    mean_edges: float,
    el_g0: np.ndarray,
    el_g1: np.ndarray,
    el_route: np.ndarray,
    cuts: np.ndarray,
    rng: Rng,
) -> tuple[int, Rng]:
    """Cut every route into fragments (elements ``n_aoi..``); the areas of interest are
    elements ``0..n_aoi - 1`` (route -1). Returns (number of elements, rng)."""
    route_off = pb.route_off
    n_rn = route_off[route_off.shape[0] - 1]
    n_aoi = pb.n_aoi
    for v in range(n_aoi):
        el_g0[v] = n_rn + v
        el_g1[v] = n_rn + v
        el_route[v] = -1
    m = n_aoi
    for r in range(route_off.shape[0] - 1):
        n_edges = route_off[r + 1] - route_off[r] - 1
        k = max(min(min_fragments, n_edges), math.ceil(n_edges / mean_edges))
        k = min(k, n_edges)
        # k - 1 distinct cut points among 1 .. n_edges - 1: a partial Fisher-Yates shuffle
        for c in range(n_edges - 1):
            cuts[c] = c + 1
        for c in range(k - 1):
            j, rng = _below(rng, n_edges - 1 - c)
            j += c
            tmp = cuts[c]
            cuts[c] = cuts[j]
            cuts[j] = tmp
        sel = np.sort(cuts[: k - 1])
        lo = 0
        for c in range(k):
            hi = sel[c] if c < k - 1 else n_edges
            el_g0[m] = route_off[r] + lo
            el_g1[m] = route_off[r] + hi
            el_route[m] = r
            m += 1
            lo = hi
    return m, rng


@njit(cache=True, nogil=True)
def lay_out(
    pb: Problem,
    tok: np.ndarray,
    n_el: int,
    flip: np.ndarray,
    el_g0: np.ndarray,
    el_g1: np.ndarray,
    el_route: np.ndarray,
    parked: np.ndarray,
    w_node: np.ndarray,
    w_arr: np.ndarray,
    w_dep: np.ndarray,
    w_start: np.ndarray,
) -> tuple[int, float]:
    """The timed waypoints of a state (every agent launching from its launch site at t = 0 and
    flying straight between consecutive waypoints to its recovery site, in its vehicle's time
    where it has one: :func:`~feint._kernels.turns.leg_times`), and the agents' excess over
    T_max summed as shares of it, plus one for every element an agent holds without the sensor
    it requires (``pb.allowed``; ``el_route[e]`` is element e's route, -1 for an area). Tokens
    ``>= n_el`` are separators; the last one, ``n_el + N - 1``, parks the elements after it
    (``parked[e]`` is set for them). Returns (waypoints, excess)."""
    dist = pb.dist
    xy = pb.xy
    seq = pb.seq
    seq_wait = pb.seq_wait
    speed = pb.speed
    endurance = pb.endurance
    n_agents = speed.shape[0]
    to_target = seq.shape[0] - n_agents  # agent ag's recovery: seq[to_target + ag]
    n_tok = tok.shape[0]
    park = n_el + n_agents - 1
    m = 0
    excess = 0.0
    q = 0
    is_parked = False
    for e in range(n_el):
        parked[e] = False
    for ag in range(n_agents):
        w_start[ag] = m
        sp = speed[ag]
        w_node[m] = pb.launch[ag]
        w_arr[m] = 0.0
        w_dep[m] = 0.0
        m += 1
        t = 0.0
        ti = pb.turn_of[ag]
        tau = 0.0
        psi = 0.0
        w_last = 0
        while True:
            closing = q >= n_tok or (tok[q] >= n_el and tok[q] != park)
            if not closing and tok[q] == park:
                is_parked = True
                q += 1
                continue
            if not closing and is_parked:
                parked[tok[q]] = True
                q += 1
                continue
            if closing:  # an agent's separator or the end: fly to its recovery site
                p0, dp, count, wait = to_target + ag, 1, 1, 0.0
            else:
                e = tok[q]
                if pb.restricted:
                    r = el_route[e]
                    if not pb.allowed[e if r < 0 else pb.cat_base[r], ag]:
                        excess += 1.0
                g0 = el_g0[e]
                g1 = el_g1[e]
                count, wait = g1 - g0 + 1, seq_wait[g0]
                p0, dp = (g1, -1) if flip[e] else (g0, 1)
            for c in range(count):
                node = seq[p0 + c * dp]
                prev = w_node[m - 1]
                if node == prev:
                    continue
                if ti < 0:
                    t += dist[prev, node] / sp
                else:  # the vehicle's time (feint._kernels.turns)
                    first = m - 1 == w_start[ag]
                    before = w_node[m - 2] if not first else prev
                    t, tau, psi = leg_times(
                        pb.turn_tab, pb.turn_grid, ti, w_last, first, t, tau, psi,
                        xy[prev, 0] - xy[before, 0], xy[prev, 1] - xy[before, 1],
                        xy[node, 0] - xy[prev, 0], xy[node, 1] - xy[prev, 1], dist[prev, node],
                        sp,
                    )  # fmt: skip
                    w_last = 0
                w_node[m] = node
                w_arr[m] = t
                w_dep[m] = t
                m += 1
            t += wait
            w_dep[m - 1] = t
            if ti >= 0:
                tau += wait
                if wait > 0.0:
                    w_last = pb.seq_turn_w[p0]
            q += 1
            if closing:
                break
        if t > endurance[ag]:
            excess += (t - endurance[ag]) / endurance[ag]
    w_start[n_agents] = m
    return m, excess


@njit(cache=True, nogil=True, inline="always")
def _initial_order(
    n_el: int, n_agents: int, n_aoi: int, rng: Rng
) -> tuple[np.ndarray, np.ndarray, Rng]:
    """A run's first state: the elements and N - 1 agent separators in a uniform order, then
    the park separator (tokens), and every fragment's orientation uniform (flips)."""
    n_tok = n_el + n_agents
    tok = np.arange(n_tok)
    for i in range(n_tok - 2, 0, -1):
        j, rng = _below(rng, i + 1)
        tmp = tok[i]
        tok[i] = tok[j]
        tok[j] = tmp
    flip = np.zeros(n_el, np.bool_)
    for e in range(n_aoi, n_el):
        r, rng = _next(rng)
        flip[e] = (r >> np.uint64(63)) == np.uint64(1)
    return tok, flip, rng


@njit(cache=True, nogil=True, inline="always")
def _move(
    tok: np.ndarray, flip: np.ndarray, kind: int, i: int, j: int, n_aoi: int, n_el: int
) -> None:
    """One move on the state, in place, at token positions ``i`` and ``j``: ``kind`` 0 flips
    the fragment at i (a swap where i holds an area or a separator, which have no
    orientation), 1 swaps two tokens, 2 reverses the stretch between them (2-opt), flipping its
    fragments, 3 moves the token at i to j."""
    if kind == 0:  # flip one fragment (an area or a separator has no orientation: swap)
        e = tok[i]
        if n_aoi <= e < n_el:
            flip[e] = not flip[e]
        else:
            kind = 1
    if kind == 1:  # swap two tokens
        tmp = tok[i]
        tok[i] = tok[j]
        tok[j] = tmp
    elif kind == 2:  # reverse a stretch (2-opt), flipping its fragments
        lo, hi = min(i, j), max(i, j)
        while lo < hi:
            tmp = tok[lo]
            tok[lo] = tok[hi]
            tok[hi] = tmp
            lo += 1
            hi -= 1
        for c in range(min(i, j), max(i, j) + 1):
            e = tok[c]
            if n_aoi <= e < n_el:
                flip[e] = not flip[e]
    elif kind == 3:  # move one token from i to j
        moved = tok[i]
        if i < j:
            for c in range(i, j):
                tok[c] = tok[c + 1]
        else:
            for c in range(i, j, -1):
                tok[c] = tok[c - 1]
        tok[j] = moved


@njit(cache=True, nogil=True, inline="always")
def _layout_buffers(
    pb: Problem,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Buffers for a run's layouts (:func:`lay_out`): nodes, arrivals, departures, the agents'
    starts, and the waypoints' coordinates for the spacing test; a state may pass every node of
    every route besides what a candidate of Algorithm 3.1 passes."""
    n_agents = pb.speed.shape[0]
    cap = pb.max_wp + 2 * pb.route_off[pb.route_len.shape[0]]
    return (
        np.empty(cap, np.int64), np.empty(cap), np.empty(cap), np.empty(n_agents + 1, np.int64),
        np.empty(cap), np.empty(cap),
    )  # fmt: skip


@njit(cache=True, nogil=True, inline="always")
def _score_buffers(pb: Problem) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Buffers for a run's eq. 3.1 (:func:`~feint._kernels.correlation.correlate`): each
    route's observations, their count and ρ_r."""
    n_routes = pb.route_len.shape[0]
    cap = pb.max_wp + 2 * pb.route_off[n_routes]
    return (
        np.empty((n_routes, 2 * cap + 2)), np.empty((n_routes, 2 * cap + 2)),
        np.empty(n_routes, np.int64), np.empty(n_routes),
    )  # fmt: skip


@njit(cache=True, nogil=True, inline="always")
def _route_terms(
    pb: Problem,
    dropped: np.ndarray,
    rho: np.ndarray,
    cnt: np.ndarray,
    obs_t: np.ndarray,
    w_arr: np.ndarray,
    w_start: np.ndarray,
) -> tuple[float, float, float]:
    """The energy's route terms of a scored layout (module docstring): the largest |ρ_r|, the
    length of the routes with a parked fragment, and the L_r-weighted timing skew, a route
    with a parked fragment counted at its worst in both, so that parking never pays."""
    mission_end = 1e-300
    for ag in range(w_start.shape[0] - 1):
        mission_end = max(mission_end, w_arr[w_start[ag + 1] - 1])
    worst = 0.0
    lost = 0.0
    skew = 0.0
    for r in range(pb.route_len.shape[0]):
        if dropped[r]:
            lost += pb.route_len[r]
            worst = 1.0
            skew += pb.route_len[r]
            continue
        worst = max(worst, 1.0 if math.isnan(rho[r]) else abs(rho[r]))
        c = cnt[r]
        if c > 0:
            mean_t = 0.0
            for k in range(c):
                mean_t += obs_t[r, k]
            skew += pb.route_len[r] * abs(2.0 * mean_t / (c * mission_end) - 1.0)
    return worst, lost, skew


@njit(cache=True, nogil=True, inline="always")
def _keeps_spacing(
    pb: Problem,
    m: int,
    w_node: np.ndarray,
    w_x: np.ndarray,
    w_y: np.ndarray,
    w_arr: np.ndarray,
    w_dep: np.ndarray,
    w_start: np.ndarray,
    ex: np.ndarray,
    delay: np.ndarray,
) -> tuple[bool, bool]:
    """(keeps ΔT, by launch delays) of a laid-out plan of ``m`` waypoints: with ``pb.delay``
    always kept, the delays shifting its times in place; else the checker's test."""
    for c in range(m):
        w_x[c] = pb.xy[w_node[c], 0]
        w_y[c] = pb.xy[w_node[c], 1]
    x, y, arr, dep = w_x[:m], w_y[:m], w_arr[:m], w_dep[:m]
    if pb.delay:
        return True, delay_launches(x, y, arr, dep, w_start, pb.spacing, ex, delay)
    return spacing_ok(x, y, arr, dep, w_start, pb.spacing, ex), False


@njit(cache=True, nogil=True)
def anneal(
    seed: int,
    pb: Problem,
    min_fragments: int,
    mean_edges: float,
    moves: int,
    t_start: float,
    t_end: float,
    w_over: float,
    w_max: float,
    w_drop: float,
    w_time: float,
    strict: bool,
    copy_below: float,
    best_node: np.ndarray,
    best_arrive: np.ndarray,
    best_depart: np.ndarray,
    best_start: np.ndarray,
) -> tuple[float, int, int, int, int, int]:
    """One seeded annealing run (module docstring) on ``pb``.

    The run's best plan within T_max and ΔT is written to ``best_*`` (graph-local nodes, times)
    when its energy is below ``copy_below``.

    Returns
    -------
    (energy, waypoints, within_endurance, spacing_tests, spacing_passes, delayed)
        ``energy`` of the best feasible state (+inf if none), the number of waypoints written
        (0 if nothing was copied), how many accepted states were feasible but for ΔT, how many
        improving ones were tested for ΔT, how many passed and how many of those passed by
        launch delays.
    """
    st = seed_state(seed)
    rng = (st[0], st[1], st[2], st[3])
    # a borrowed copy (feint._kernels._borrow): lay_out takes it on every move, which would
    # otherwise count references on each of its arrays
    pb = borrowed(pb)
    n_agents = pb.speed.shape[0]
    n_routes = pb.route_len.shape[0]
    n_rn = pb.route_off[n_routes]
    n_aoi = pb.n_aoi
    cap_el = n_rn + n_aoi
    el_g0 = np.empty(cap_el, np.int64)
    el_g1 = np.empty(cap_el, np.int64)
    el_route = np.empty(cap_el, np.int64)
    cuts = np.empty(n_rn + 1, np.int64)
    n_el, rng = _fragment(pb, min_fragments, mean_edges, el_g0, el_g1, el_route, cuts, rng)
    tok, flip, rng = _initial_order(n_el, n_agents, n_aoi, rng)
    n_tok = tok.shape[0]
    old_tok = tok.copy()
    old_flip = flip.copy()
    parked = np.zeros(n_el, np.bool_)
    dropped = np.zeros(n_routes, np.bool_)
    total_len = max(float(pb.route_len.sum()), 1e-300)

    w_node, w_arr, w_dep, w_start, w_x, w_y = _layout_buffers(pb)
    obs_s, obs_t, cnt, rho = _score_buffers(pb)
    ex = exempt_rows(pb.exempt)
    delay = np.zeros(n_agents)
    longest_endurance = max(float(pb.endurance.max()), 1e-300)

    def energy_of(lay: bool, m: int, over: float) -> tuple[float, bool, int, float]:
        """(energy, within T_max with nothing mandatory parked, waypoints, excess over T_max)
        of the state, laid out anew (``lay``) or as the buffers hold it with ``m`` waypoints
        and ``over`` (a closure over the buffers)."""
        if lay:
            m, over = lay_out(
                pb, tok, n_el, flip, el_g0, el_g1, el_route, parked, w_node, w_arr, w_dep, w_start
            )
        total = correlate(
            w_node, w_arr, w_dep, w_start, pb.ptr, pb.nb, pb.rr, pb.su, pb.sv,
            pb.route_len, obs_s, obs_t, cnt, rho,
        )  # fmt: skip
        for r in range(n_routes):
            dropped[r] = False
        # symmetric (not strict): the same cost for parking any route's fragments and a plan
        # only when nothing is parked; strict: the reference's fragments are mandatory like
        # the areas, and a plan may leave deception routes out
        mandatory = 0
        for e in range(n_el):
            if parked[e]:
                r = el_route[e]
                if r < 0 or (strict and r == 0 and pb.has_reference):
                    mandatory += 1
                else:
                    dropped[r] = True
        worst, lost, skew = _route_terms(pb, dropped, rho, cnt, obs_t, w_arr, w_start)
        if n_routes == 1:  # nothing to hide (module docstring): the longest flight
            longest = 0.0
            for ag in range(n_agents):
                longest = max(longest, w_arr[w_start[ag + 1] - 1] - w_dep[w_start[ag]])
            deceive = longest / longest_endurance
        else:
            deceive = total + w_max * worst + w_time * skew / total_len
        value = deceive + w_over * (over + mandatory) + w_drop * lost / total_len
        feasible = over == 0.0 and mandatory == 0 and (strict or lost == 0.0)
        return value, feasible, m, over

    energy, ok, m, over = energy_of(True, 0, 0.0)
    best = np.inf
    best_len = 0
    within = 0
    tests = 0
    passes = 0
    delayed = 0
    ratio = (t_end / t_start) ** (1.0 / max(moves - 1, 1))
    temp = t_start
    for _ in range(moves):
        old_tok[:] = tok
        old_flip[:] = flip
        r, rng = _next(rng)
        kind = int(r >> np.uint64(62))
        i, rng = _below(rng, n_tok)
        j, rng = _below(rng, n_tok)
        _move(tok, flip, kind, i, j, n_aoi, n_el)
        new_e, new_ok, m, over = energy_of(True, 0, 0.0)
        delta = new_e - energy
        r, rng = _next(rng)
        if delta <= 0.0 or unit(r) < math.exp(-delta / temp):
            energy, ok = new_e, new_ok
            if ok:
                within += 1
                if energy < best:
                    tests += 1
                    kept, moved = _keeps_spacing(
                        pb, m, w_node, w_x, w_y, w_arr, w_dep, w_start, ex, delay
                    )
                    value = energy
                    if moved:
                        delayed += 1
                        value = energy_of(False, m, over)[0]  # scored with its delays
                    if kept:
                        passes += 1
                    if kept and value < best:
                        best = value
                        if value < copy_below:
                            best_node[:m] = w_node[:m]
                            best_arrive[:m] = w_arr[:m]
                            best_depart[:m] = w_dep[:m]
                            best_start[:] = w_start
                            best_len = m
        else:
            tok[:] = old_tok
            flip[:] = old_flip
        temp *= ratio
    return best, best_len, within, tests, passes, delayed


# ---------------------------------------------------------------------------------------------
# The cache

#: The sources this module's compiled code depends on besides its own.
SOURCES = dependency_sources(_borrow, correlation, delays, problem, spacing, stream, turns)
_DEPENDENCIES = source_fingerprint(*SOURCES)


@njit(cache=True, nogil=True)
def _built_with() -> int:
    """:data:`_DEPENDENCIES` as it was when the cached code was compiled."""
    return _DEPENDENCIES


drop_stale_cache(globals(), _built_with, _DEPENDENCIES)
