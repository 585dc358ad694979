"""Step 5 of Algorithm 3.1 (thesis §3.3.2): a candidate within endurance laid out as timed
waypoints — every agent launching at t = 0 from the source and flying at full speed — and tested
for temporal spacing ΔT (docs/formats.md §2), in one of two ways with the same verdicts.

:func:`spaced_in_time_order` (5a) lays the agents out together, in time, and tests each piece as
soon as it is final, so that a candidate is dropped at its first conflict: cheaper when most
candidates fail ΔT. :func:`spaced_whole` (5b) lays them out one after the other and tests the
whole layout once (:func:`~feint._kernels.spacing.fill_pieces` and
:func:`~feint._kernels.spacing.pieces_ok`, the body of :func:`~feint._kernels.spacing.spacing_ok`):
cheaper when most pass. Both are inlined into :func:`~feint._kernels.randomized.run_chunk`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from feint._kernels import delays, problem, turns
from feint._kernels import spacing as _spacing
from feint._kernels._cache import dependency_sources, drop_stale_cache, source_fingerprint
from feint._kernels.delays import launch_delays, shift_agents
from feint._kernels.problem import Problem, Workspace
from feint._kernels.spacing import (
    _INF,
    _PT0,
    _PT1,
    _PX0,
    _PX1,
    _PY0,
    _PY1,
    _XMAX,
    _XMIN,
    _YMAX,
    _YMIN,
    _store_piece,
    _waypoint_piece,
    fill_pieces,
    piece_gap,
    pieces_ok,
)
from feint._kernels.turns import leg_times
from feint.core import tolerances
from feint.core.tolerances import EPS_M, EPS_S


@njit(cache=True, nogil=True, inline="always")
def _launch(pb: Problem, ws: Workspace) -> None:
    """Every agent at the source at t = 0, each in its own region of the waypoint and piece
    buffers (agent ag's from ``ag * max_wp`` and ``ag * p_cap``), its cursors at the other
    agents' first pieces: the start of :func:`spaced_in_time_order`."""
    w_node = ws.w_node
    w_x = ws.w_x
    w_y = ws.w_y
    w_arr = ws.w_arr
    w_dep = ws.w_dep
    st_m = ws.st_m
    st_t = ws.st_t
    st_q = ws.st_q
    st_p = ws.st_p
    cursor = ws.cursor
    p_cap = ws.p_cap
    xy = pb.xy
    max_wp = pb.max_wp
    n_agents = pb.speed.shape[0]
    for ag in range(n_agents):
        m0 = ag * max_wp
        source = pb.launch[ag]
        w_node[m0] = source
        w_x[m0] = xy[source, 0]
        w_y[m0] = xy[source, 1]
        w_arr[m0] = 0.0
        w_dep[m0] = 0.0
        st_m[ag] = m0 + 1
        st_t[ag] = 0.0
        st_q[ag] = 0
        st_p[ag] = ag * p_cap
        for a2 in range(n_agents):
            cursor[ag * n_agents + a2] = a2 * p_cap


@njit(cache=True, nogil=True, inline="always")
def _piece_clashes(
    pc: np.ndarray,
    cursor: np.ndarray,
    st_p: np.ndarray,
    ag: int,
    x0: float,
    y0: float,
    x1: float,
    y1: float,
    t0: float,
    t1: float,
    xmin: float,
    xmax: float,
    ymin: float,
    ymax: float,
    spacing: float,
    exs: tuple[float, ...],
) -> bool:
    """Whether agent ``ag``'s new piece (ends, times and bounding box) comes within ``spacing``
    of a piece another agent has laid out so far (``pc``, agent a2's up to ``st_p[a2]``).

    Only the other agents' pieces within spacing in time are tested: each agent's are in time
    order, and ``cursor[ag * N + a2]`` skips those ending too early for this piece, so too early
    for ag's later ones; of those, only the ones whose bounding boxes meet get the exact test.
    """
    n_agents = st_p.shape[0]
    lo_t = t0 - spacing
    hi_t = t1 + spacing
    xmin -= EPS_M
    xmax += EPS_M
    ymin -= EPS_M
    ymax += EPS_M
    for a2 in range(n_agents):
        if a2 == ag:
            continue
        i = cursor[ag * n_agents + a2]
        i_hi = st_p[a2]
        while i < i_hi and pc[i, _PT1] < lo_t:
            i += 1
        cursor[ag * n_agents + a2] = i
        while i < i_hi and pc[i, _PT0] <= hi_t:
            if not (
                pc[i, _XMIN] > xmax
                or pc[i, _XMAX] < xmin
                or pc[i, _YMIN] > ymax
                or pc[i, _YMAX] < ymin
            ):
                # the lower-numbered agent's piece first, as the checker orders every pair
                if a2 < ag:
                    g, _, _ = piece_gap(
                        pc[i, _PX0], pc[i, _PY0], pc[i, _PX1], pc[i, _PY1],
                        pc[i, _PT0], pc[i, _PT1], x0, y0, x1, y1, t0, t1, exs,
                    )  # fmt: skip
                else:
                    g, _, _ = piece_gap(
                        x0, y0, x1, y1, t0, t1, pc[i, _PX0], pc[i, _PY0],
                        pc[i, _PX1], pc[i, _PY1], pc[i, _PT0], pc[i, _PT1], exs,
                    )  # fmt: skip
                if g < spacing - EPS_S:
                    return True
            i += 1
    return False


@njit(cache=True, nogil=True, inline="always")
def _close_up(ws: Workspace, n_agents: int, max_wp: int) -> int:
    """The agents' waypoints laid out by :func:`spaced_in_time_order`, moved down in place to
    be contiguous (the regions are in order), with ``w_start``; returns their number."""
    w_node = ws.w_node
    w_arr = ws.w_arr
    w_dep = ws.w_dep
    w_start = ws.w_start
    st_m = ws.st_m
    m = 0
    for ag in range(n_agents):
        w_start[ag] = m
        for i in range(ag * max_wp, st_m[ag]):
            w_node[m] = w_node[i]
            w_arr[m] = w_arr[i]
            w_dep[m] = w_dep[i]
            m += 1
    w_start[n_agents] = m
    return m


@njit(cache=True, nogil=True, inline="always")
def spaced_in_time_order(pb: Problem, ws: Workspace) -> tuple[bool, int]:
    """Step 5a of Algorithm 3.1 (thesis §3.3.2, the ΔT test), for when most candidates fail
    it: the timed waypoints (every agent launching at t = 0 from the source) laid out in time
    order, each piece tested as soon as it is final.

    The agent furthest behind lays out its next element, and every piece (docs/formats.md §2) is
    tested against the other agents' pieces laid out so far, so a candidate is dropped at its
    first conflict in time instead of after its full layout. Every pair of pieces is tested
    once, when the later of the two is laid out; each agent lays out into its own region of
    the waypoint and piece buffers, and the waypoints of a candidate that passes are then
    moved down to be contiguous. The same verdicts as :func:`spaced_whole`. Point masses only
    (``not pb.timed``): a vehicle's leg times are :func:`spaced_whole`'s, and leaving them out
    keeps this loop, the hot one when most candidates fail ΔT, as tight as the thesis's timing
    allows. Returns (no conflict, number of waypoints).
    """
    perm = ws.perm
    e_flip = ws.e_flip
    a_len = ws.a_len
    a_start = ws.a_start
    w_node = ws.w_node
    w_x = ws.w_x
    w_y = ws.w_y
    w_arr = ws.w_arr
    w_dep = ws.w_dep
    pc = ws.pc
    st_m = ws.st_m
    st_t = ws.st_t
    st_q = ws.st_q
    st_p = ws.st_p
    cursor = ws.cursor
    dist = pb.dist
    xy = pb.xy
    seq = pb.seq
    seq_wait = pb.seq_wait
    cat_g0 = pb.cat_g0
    cat_g1 = pb.cat_g1
    speed = pb.speed
    spacing = pb.spacing
    exs = pb.exempt
    max_wp = pb.max_wp
    n_agents = speed.shape[0]
    to_target = seq.shape[0] - n_agents  # agent ag's recovery: seq[to_target + ag]
    test_spacing = spacing > 0.0 and n_agents > 1
    _launch(pb, ws)
    left = n_agents
    clash = False
    while left > 0 and not clash:
        ag = 0
        t_lo = _INF
        for a2 in range(n_agents):
            if st_q[a2] <= a_len[a2] and st_t[a2] < t_lo:
                t_lo = st_t[a2]
                ag = a2
        q = st_q[ag]
        if q == a_len[ag]:  # the flight to its recovery site
            p0, dp, count, wait = to_target + ag, 1, 1, 0.0
            left -= 1
        else:
            e = perm[a_start[ag] + q]
            g0 = cat_g0[e]
            g1 = cat_g1[e]
            count, wait = g1 - g0 + 1, seq_wait[g0]
            p0, dp = (g1, -1) if e_flip[e] else (g0, 1)
        st_q[ag] = q + 1
        sp = speed[ag]
        m = st_m[ag]
        t = st_t[ag]
        p = st_p[ag]
        m_first = ag * max_wp
        for c in range(count):
            node = seq[p0 + c * dp]
            prev = w_node[m - 1]
            if node == prev:
                continue
            t += dist[prev, node] / sp
            w_node[m] = node
            w_x[m] = xy[node, 0]
            w_y[m] = xy[node, 1]
            w_arr[m] = t
            w_dep[m] = t
            m += 1
            if not test_spacing:
                continue
            # waypoint j's pieces are final now (the last waypoint has none)
            j = m - 2
            for kind in range(2):
                has, x0, y0, x1, y1, t0, t1 = _waypoint_piece(
                    kind, j == m_first, w_x[j], w_y[j], w_arr[j], w_dep[j],
                    w_x[j + 1], w_y[j + 1], w_arr[j + 1],
                )  # fmt: skip
                if not has:
                    continue
                xmin, xmax, ymin, ymax = _store_piece(pc, p, x0, y0, x1, y1, t0, t1)
                p += 1
                if _piece_clashes(
                    pc, cursor, st_p, ag, x0, y0, x1, y1, t0, t1,
                    xmin, xmax, ymin, ymax, spacing, exs,
                ):  # fmt: skip
                    clash = True
                    break
            if clash:
                break
        t += wait
        w_dep[m - 1] = t
        st_m[ag] = m
        st_t[ag] = t
        st_p[ag] = p
    if clash:
        return False, 0
    return True, _close_up(ws, n_agents, max_wp)


@njit(cache=True, nogil=True, inline="always")
def spaced_whole(pb: Problem, ws: Workspace) -> tuple[bool, int, bool]:
    """Step 5b of Algorithm 3.1 (thesis §3.3.2, the ΔT test), for when most candidates pass
    it or when ΔT is kept by timing: the timed waypoints (every agent launching at t = 0 from
    the source) laid out one agent after the other, then the spacing test of docs/formats.md
    §2 on the whole candidate (:func:`fill_pieces` and :func:`pieces_ok`, the body of
    :func:`~feint._kernels.spacing.spacing_ok`). With ``pb.delay`` a candidate that breaks ΔT
    gets the launch delays that keep it (:func:`~feint._kernels.delays.launch_delays`, in
    ``ws.delay``) instead of being rejected.

    A loop of its own, lighter than :func:`spaced_in_time_order`'s without its tests. The same
    verdicts as it when ``pb.delay`` is off. Returns (keeps ΔT, number of waypoints, delayed).
    """
    perm = ws.perm
    e_flip = ws.e_flip
    a_len = ws.a_len
    a_start = ws.a_start
    w_node = ws.w_node
    w_x = ws.w_x
    w_y = ws.w_y
    w_arr = ws.w_arr
    w_dep = ws.w_dep
    w_start = ws.w_start
    dist = pb.dist
    xy = pb.xy
    seq = pb.seq
    seq_wait = pb.seq_wait
    cat_g0 = pb.cat_g0
    cat_g1 = pb.cat_g1
    speed = pb.speed
    n_agents = speed.shape[0]
    to_target = seq.shape[0] - n_agents  # agent ag's recovery: seq[to_target + ag]
    m = 0
    for ag in range(n_agents):
        w_start[ag] = m
        sp = speed[ag]
        source = pb.launch[ag]
        w_node[m] = source
        w_x[m] = xy[source, 0]
        w_y[m] = xy[source, 1]
        w_arr[m] = 0.0
        w_dep[m] = 0.0
        m += 1
        m_first = m - 1
        t = 0.0
        ti = pb.turn_of[ag]
        tau = 0.0
        psi = 0.0
        w_last = 0
        for q in range(a_len[ag] + 1):
            if q == a_len[ag]:  # the flight to its recovery site
                p0, dp, count, wait = to_target + ag, 1, 1, 0.0
            else:
                e = perm[a_start[ag] + q]
                g0 = cat_g0[e]
                g1 = cat_g1[e]
                count, wait = g1 - g0 + 1, seq_wait[g0]
                p0, dp = (g1, -1) if e_flip[e] else (g0, 1)
            for c in range(count):
                node = seq[p0 + c * dp]
                prev = w_node[m - 1]
                if node == prev:
                    continue
                if ti < 0:
                    t += dist[prev, node] / sp
                else:  # the vehicle's time (feint._kernels.turns)
                    first = m - 1 == m_first
                    t, tau, psi = leg_times(
                        pb.turn_tab, pb.turn_grid, ti, w_last, first, t, tau, psi,
                        0.0 if first else w_x[m - 1] - w_x[m - 2],
                        0.0 if first else w_y[m - 1] - w_y[m - 2],
                        xy[node, 0] - w_x[m - 1], xy[node, 1] - w_y[m - 1], dist[prev, node],
                        sp,
                    )  # fmt: skip
                    w_last = 0
                w_node[m] = node
                w_x[m] = xy[node, 0]
                w_y[m] = xy[node, 1]
                w_arr[m] = t
                w_dep[m] = t
                m += 1
            t += wait
            w_dep[m - 1] = t
            if ti >= 0:
                tau += wait
                if wait > 0.0:
                    w_last = pb.seq_turn_w[p0]
        # the vehicle's turns may take it over the endurance that step 4 met in straight flights
        if ti >= 0 and t > pb.endurance[ag]:
            return False, m, False
    w_start[n_agents] = m
    if pb.spacing > 0.0:
        fill_pieces(w_x, w_y, w_arr, w_dep, w_start, ws.pc, ws.pstart)
        if not pieces_ok(ws.pc, ws.pstart, ws.cursor, pb.spacing, pb.exempt):
            if not pb.delay:
                return False, m, False
            launch_delays(ws.pc, ws.pstart, pb.spacing, pb.exempt, ws.delay, ws.iv_lo, ws.iv_hi)
            shift_agents(w_arr, w_dep, w_start, ws.delay)
            return True, m, True
    return True, m, False


# ---------------------------------------------------------------------------------------------
# The cache

#: The sources this module's compiled code depends on besides its own.
SOURCES = dependency_sources(delays, problem, _spacing, tolerances, turns)
_DEPENDENCIES = source_fingerprint(*SOURCES)


@njit(cache=True, nogil=True)
def _built_with() -> int:
    """:data:`_DEPENDENCIES` as it was when the cached code was compiled."""
    return _DEPENDENCIES


drop_stale_cache(globals(), _built_with, _DEPENDENCIES)
