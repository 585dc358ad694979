"""Numba kernel of Algorithm 3.1 (thesis §3.3.2): generate, test and score candidate plans.

:func:`~feint._kernels.problem.build_problem` lays a scenario out once per search as a
:class:`~feint._kernels.problem.Problem` (a named tuple of arrays and scalars, with the catalogue
of every element a candidate can hold). One call of :func:`run_chunk` runs ``iterations``
candidates of one seeded stream on it and keeps only the best feasible one (memory stays flat).
Per candidate, one function per step, each inlined here:

1–2. :func:`~feint._kernels.draw.draw_elements`: split p_r into consecutive fragments with edge
     counts drawn from P_r (the last fragment is cut at the end of the route when the drawn
     count overruns it); select each deception route with probability p_n and fragment it the
     same way with P_d;
3.   :func:`~feint._kernels.draw.assign_elements`: give every fragment and every area of
     interest to a uniformly drawn agent (P′, P_A);
4.   :func:`~feint._kernels.draw.order_within_endurance`: agent by agent, shuffle its elements
     uniformly, draw each fragment's orientation, and add up its airborne time — straight E2
     flights from the source to the first element, between elements and from the last one to
     the target, the fragments' street edges, the loiters — stopping as soon as the running
     time exceeds the endurance (early exit);
5.   only for candidates within endurance: lay out the timed waypoints (all agents launch at
     t = 0 from the source) and run the spacing test of docs/formats.md §2, either in time
     order, piece by piece (:func:`~feint._kernels.layout.spaced_in_time_order`, 5a), or on the
     whole layout (:func:`~feint._kernels.layout.spaced_whole`, 5b) — the same verdicts;
6.   only for fully feasible candidates: the eq. 3.1 score (:func:`score_candidate`, i.e.
     :func:`~feint._kernels.correlation.correlate`, the body of
     :func:`~feint._kernels.correlation.route_correlations`); keep the lowest.

The random stream (:mod:`~feint._kernels.stream`), the spacing test
(:mod:`~feint._kernels.spacing`) and the score (:mod:`~feint._kernels.correlation`) are the one
implementation of each, which the checker and the metric use too. The module drops its own numba
cache when a source it inlines differs from the one it was compiled with
(:mod:`feint._kernels._cache`).

Numba reference-counts every array it passes to a function or takes out of a named tuple,
inlined or not (an atomic operation each), and cannot always prove those counts redundant. The
step functions are inlined into :func:`run_chunk` and take their arrays out of the
:class:`~feint._kernels.problem.Problem` and the chunk's
:class:`~feint._kernels.problem.Workspace` once per candidate, so :func:`run_chunk` hands them
*borrowed* copies of both (:func:`borrowed`: the same arrays with no reference held), on which
numba's counting is a no-op the compiler removes: the hot loop counts no references at all.
Helpers called more often than once per candidate take scalars, as
:func:`~feint._kernels.spacing.piece_gap` does, or borrowed arrays.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from feint._kernels import _borrow, correlation, draw, layout, problem, stream
from feint._kernels._borrow import borrowed, keep_alive
from feint._kernels._cache import dependency_sources, drop_stale_cache, source_fingerprint
from feint._kernels.correlation import correlate
from feint._kernels.draw import assign_elements, draw_elements, order_within_endurance
from feint._kernels.layout import spaced_in_time_order, spaced_whole
from feint._kernels.problem import Problem, Workspace, make_workspace
from feint._kernels.stream import seed_state

#: Share of the candidates meeting T_max that also meet ΔT below which :func:`run_chunk` lays
#: a candidate out in time order, testing spacing piece by piece (cheaper when most fail ΔT).
INTERLEAVE_BELOW = 0.35


@njit(cache=True, nogil=True, inline="always")
def score_candidate(pb: Problem, ws: Workspace) -> float:
    """Step 6, eq. 3.1 (thesis §3.3.3): the score of a laid-out candidate (:func:`correlate`,
    the body of :func:`~feint._kernels.correlation.route_correlations`)."""
    return correlate(
        ws.w_node, ws.w_arr, ws.w_dep, ws.w_start, pb.ptr, pb.nb, pb.rr, pb.su, pb.sv,
        pb.route_len, ws.obs_s, ws.obs_t, ws.cnt, ws.rho,
    )  # fmt: skip


@njit(cache=True, nogil=True)
def run_chunk(
    seed: int,
    iterations: int,
    pb: Problem,
    copy_below: float,
    prior_endurance: int,
    prior_spacing: int,
    best_node: np.ndarray,
    best_arrive: np.ndarray,
    best_depart: np.ndarray,
    best_start: np.ndarray,
    records: np.ndarray,
) -> tuple[int, int, int, int, int, int, float, int]:
    """Run one seeded stream of Algorithm 3.1 (thesis §3.3.2) on ``pb``: ``iterations``
    candidates, each drawn, tested against T_max and ΔT and scored by eq. 3.1.

    The best feasible candidate of this call is written to ``best_*`` (node, arrive, depart:
    at least ``pb.max_wp``; start: N + 1) when its score is below ``copy_below``
    (the caller's best so far). ``records`` receives the successive improvements of this
    call's own best, starting from +inf (at most ``records.size``; later ones overwrite the
    last slot).

    A candidate is laid out in time order (:func:`~feint._kernels.layout.spaced_in_time_order`)
    unless more than ``INTERLEAVE_BELOW`` of those that met T_max so far (``prior_*``: in
    earlier chunks of the same worker) also met ΔT, where whole layouts tested once
    (:func:`~feint._kernels.layout.spaced_whole`) are cheaper; both give the same verdicts and
    draw nothing at random. With ``pb.delay`` every candidate within T_max is laid out whole
    and kept by launch delays where it breaks ΔT (:mod:`~feint._kernels.delays`), and so is
    every candidate of a fleet with a vehicle (``pb.timed``: its leg times are the whole
    layout's).

    Returns
    -------
    (candidates, met_endurance, met_spacing, delayed, first_feasible, n_records, best_score,
    best_len)
        ``met_spacing`` counts the candidates that keep ΔT, ``delayed`` those of them that keep
        it by launch delays; ``first_feasible`` is the 0-based index of the first feasible
        candidate, -1 if none; ``best_len`` the number of waypoints written (0 if nothing was
        copied).
    """
    st = seed_state(seed)
    rng = (st[0], st[1], st[2], st[3])
    buffers = make_workspace(pb)
    # borrowed copies: the step functions count no references on them (module docstring)
    prob = borrowed(pb)
    ws = borrowed(buffers)
    met_end = 0
    met_spc = 0
    delayed = 0
    first = -1
    n_rec = 0
    chunk_best = np.inf
    best_len = 0
    for it in range(iterations):
        n_el, rng = draw_elements(prob, ws, rng)
        rng = assign_elements(prob, ws, n_el, rng)
        ok, rng = order_within_endurance(prob, ws, n_el, rng)
        if not ok:
            continue
        met_end += 1
        if (not prob.delay and not prob.timed) and (
            met_spc + prior_spacing <= INTERLEAVE_BELOW * (met_end + prior_endurance)
        ):
            ok, m = spaced_in_time_order(prob, ws)
            was_delayed = False
        else:
            ok, m, was_delayed = spaced_whole(prob, ws)
        if not ok:
            continue
        met_spc += 1
        if was_delayed:
            delayed += 1
        if first < 0:
            first = it
        score = score_candidate(prob, ws)
        if score < chunk_best:
            chunk_best = score
            records[min(n_rec, records.shape[0] - 1)] = score
            n_rec += 1
            if score < copy_below:
                best_node[:m] = ws.w_node[:m]
                best_arrive[:m] = ws.w_arr[:m]
                best_depart[:m] = ws.w_dep[:m]
                best_start[:] = ws.w_start
                best_len = m
    keep_alive(buffers)  # ws borrows its arrays
    return iterations, met_end, met_spc, delayed, first, n_rec, chunk_best, best_len


# ---------------------------------------------------------------------------------------------
# The cache

#: The sources this module's compiled code depends on besides its own.
SOURCES = dependency_sources(_borrow, correlation, draw, layout, problem, stream)
_DEPENDENCIES = source_fingerprint(*SOURCES)


@njit(cache=True, nogil=True)
def _built_with() -> int:
    """:data:`_DEPENDENCIES` as it was when the cached code was compiled."""
    return _DEPENDENCIES


drop_stale_cache(globals(), _built_with, _DEPENDENCIES)
