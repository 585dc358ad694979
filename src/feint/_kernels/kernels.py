"""The numba kernels of feint: the random generator, plan evaluation and Algorithm 3.1.

All njit code of feint is in this one module, because numba's on-disk cache is keyed on the
source file of each function: a cached kernel that inlines or calls a function of another
module is not recompiled when that other module changes. The only values this module takes
from elsewhere are the tolerances of :mod:`feint.tolerances`, which numba freezes into the
compiled code as constants; at import, :func:`_drop_stale_cache` compares the values compiled
into the cache with the current ones and, if they differ, drops the cache of every kernel here.

Random numbers
--------------
A small, fast, reproducible random generator for the numba kernels: xoshiro256+ seeded by
splitmix64 (Blackman & Vigna). :func:`seed_state` expands a seed into four words, which the
kernel then holds in local variables and advances with :func:`step`, so a stream depends only
on its seed, never on numba's global generator or on threads.

Plan evaluation
---------------
Numba kernels for plan evaluation: temporal spacing (CONTRACT §2) and eq. 3.1 (CONTRACT §3).

These are the *only* implementations of the spacing geometry and of the correlation score in
feint. :mod:`feint.check` and :mod:`feint.metrics` call them on a plan converted to arrays, and
the randomized planner calls them on every candidate inside its hot loop, so a plan the planner
accepts is exactly a plan the checker accepts.

A plan on arrays
----------------
``node[i], x[i], y[i], arrive[i], depart[i]`` for every waypoint of every agent, agents one after
the other; ``start[a]:start[a + 1]`` are agent ``a``'s waypoints.

An agent's trajectory is a sequence of *pieces*: a *move* from waypoint ``i`` (leaving at
``depart[i]``) to ``i + 1`` (arriving at ``arrive[i + 1]``), straight and at constant speed, and
a *wait* at every waypoint strictly between the first and the last one, over
``[arrive[i], depart[i]]``. The time before the first departure and after the last arrival is
spent on the ground at the source and target, which CONTRACT §2 exempts anyway.

Algorithm 3.1
-------------
Numba kernel of Algorithm 3.1 (thesis §3.3.2): generate, test and score candidate plans.

:func:`build_problem` lays a scenario out once per search as a :class:`Problem` (a named tuple
of arrays and scalars, with the catalogue of every element a candidate can hold). One call of
:func:`run_chunk` runs ``iterations`` candidates of one seeded stream on it and keeps only the
best feasible one (memory stays flat). Per candidate, one function per step:

1–2. :func:`draw_elements`: split p_r into consecutive fragments with edge counts drawn from
     P_r (the last fragment is cut at the end of the route when the drawn count overruns it);
     select each deception route with probability p_n and fragment it the same way with P_d;
3.   :func:`assign_elements`: give every fragment and every area of interest to a uniformly
     drawn agent (P′, P_A);
4.   :func:`order_within_endurance`: agent by agent, shuffle its elements uniformly, draw each
     fragment's orientation, and add up its airborne time — straight E2 flights from the
     source to the first element, between elements and from the last one to the target, the
     fragments' street edges, the loiters — stopping as soon as the running time exceeds the
     endurance (early exit);
5.   only for candidates within endurance: lay out the timed waypoints (all agents launch at
     t = 0 from the source) and run the spacing test of CONTRACT §2, either in time order,
     piece by piece (:func:`spaced_in_time_order`, 5a), or on the whole layout
     (:func:`spaced_whole`, 5b: :func:`fill_pieces` and :func:`pieces_ok`, the body of
     :func:`spacing_ok`) — the same verdicts;
6.   only for fully feasible candidates: the eq. 3.1 score (:func:`score_candidate`, i.e.
     :func:`correlate`, the body of :func:`route_correlations`); keep the lowest.

Steps 3 and 4 draw the same law in another order. Giving each of M elements to a uniformly
drawn agent and shuffling each agent's elements uniformly makes an agent's ordered list of
k_a elements have probability N^-M / Π k_a!; drawing the counts first, (k_1, …, k_N)
multinomial (for two agents: k_1 = the set bits of M random bits), and then one uniform
permutation of all M elements (a forward Fisher–Yates, which fixes it one position at a
time), of which agent 1 flies the first k_1, agent 2 the next k_2, …, gives each such
outcome M! / Π k_a! · N^-M · 1 / M! — the same. It lets step 4 draw agent 1's positions of
the permutation, test its endurance, and only then draw the next agent's: the draws of an
agent and the rest of the permutation are made only while the candidate is still within
endurance, and since they are independent of everything else the distribution of a complete
candidate is that of drawing everything up front (which the pure-Python oracle does, agent by
agent, in the thesis's order).

Numba reference-counts every array it passes to a function or takes out of a named tuple,
inlined or not (an atomic operation each), and cannot always prove those counts redundant. The
step functions are inlined into :func:`run_chunk` and take their arrays out of the
:class:`Problem` and the chunk's :class:`Workspace` once per candidate, so :func:`run_chunk`
hands them *borrowed* copies of both (:func:`_borrowed`: the same arrays with no reference
held), on which numba's counting is a no-op the compiler removes; the hot loop then counts no
references at all, as it did when it was one function. Helpers called more often than once per
candidate take scalars, as :func:`_exempt` does.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, NamedTuple, TypeVar, cast

import numpy as np
from numba import njit, types
from numba.core.dispatcher import Dispatcher
from numba.extending import intrinsic

from feint.tolerances import EPS_M, EPS_S

_U64 = np.uint64


@njit(cache=True, nogil=True, inline="always")
def _rotl(x: np.uint64, k: int) -> np.uint64:
    return (x << _U64(k)) | (x >> _U64(64 - k))


@njit(cache=True, nogil=True)
def seed_state(seed: int) -> np.ndarray:
    """A xoshiro256+ state from any integer seed (splitmix64 expansion)."""
    state = np.empty(4, np.uint64)
    z = _U64(seed & 0xFFFFFFFFFFFFFFFF)
    for k in range(4):
        z = z + _U64(0x9E3779B97F4A7C15)
        x = z
        x = (x ^ (x >> _U64(30))) * _U64(0xBF58476D1CE4E5B9)
        x = (x ^ (x >> _U64(27))) * _U64(0x94D049BB133111EB)
        state[k] = x ^ (x >> _U64(31))
    return state


@njit(cache=True, nogil=True, inline="always")
def step(
    s0: np.uint64, s1: np.uint64, s2: np.uint64, s3: np.uint64
) -> tuple[np.uint64, np.uint64, np.uint64, np.uint64, np.uint64]:
    """One xoshiro256+ step on a state held in four scalars (which stay in registers in the
    hot loop, where an array state went through memory on every draw): ``(output, state)``."""
    result = s0 + s3
    t = s1 << _U64(17)
    s2 ^= s0
    s3 ^= s1
    s1 ^= s2
    s0 ^= s3
    s2 ^= t
    s3 = _rotl(s3, 45)
    return result, s0, s1, s2, s3


@njit(cache=True, nogil=True, inline="always")
def unit(r: np.uint64) -> float:
    """A float uniform on [0, 1) from the 53 high bits of an output."""
    return float(r >> _U64(11)) * (1.0 / 9007199254740992.0)


@njit(cache=True, nogil=True, inline="always")
def below32(r32: np.uint64, n: int) -> int:
    """An integer uniform on {0, …, n-1} from 32 random bits ``r32 < 2**32``, for
    1 <= n < 2**32 (Lemire's multiply-shift; the bias is at most n / 2**32, below 1e-8 for the
    sizes used here). An output's two halves give two independent draws."""
    return int((r32 * _U64(n)) >> _U64(32))


_LOW32 = _U64(0xFFFFFFFF)


@njit(cache=True, nogil=True, inline="always")
def popcount64(x: np.uint64) -> int:
    """The number of set bits of ``x`` (SWAR; LLVM emits one ``popcnt`` where it can)."""
    x = x - ((x >> _U64(1)) & _U64(0x5555555555555555))
    x = (x & _U64(0x3333333333333333)) + ((x >> _U64(2)) & _U64(0x3333333333333333))
    x = (x + (x >> _U64(4))) & _U64(0x0F0F0F0F0F0F0F0F)
    return int((x * _U64(0x0101010101010101)) >> _U64(56))


_INF = np.inf
#: Share of the candidates meeting T_max that also meet ΔT below which :func:`run_chunk` lays
#: a candidate out in time order, testing spacing piece by piece (cheaper when most fail ΔT).
INTERLEAVE_BELOW = 0.35


@njit(cache=True, nogil=True, inline="always")
def _exempt(px: float, py: float, ex: tuple[float, float, float, float]) -> bool:
    """True where (px, py) is within EPS_M of an exempt point: ``ex`` = (source x, y, target
    x, y). Scalars, not an array: numba reference-counts every array passed to a function,
    which cost more than the whole test in the hot loop."""
    return (abs(px - ex[0]) <= EPS_M and abs(py - ex[1]) <= EPS_M) or (
        abs(px - ex[2]) <= EPS_M and abs(py - ex[3]) <= EPS_M
    )


@njit(cache=True, nogil=True, inline="always")
def _point_on_segment(qx: float, qy: float, x0: float, y0: float, x1: float, y1: float) -> float:
    """Parameter λ ∈ [0, 1] of point q on segment (x0, y0)–(x1, y1), or -1.0 if q is off it."""
    dx = x1 - x0
    dy = y1 - y0
    ll = dx * dx + dy * dy
    lam = ((qx - x0) * dx + (qy - y0) * dy) / ll
    tol = EPS_M / math.sqrt(ll)
    if lam < -tol or lam > 1.0 + tol:
        return -1.0
    lam = min(max(lam, 0.0), 1.0)
    px = x0 + lam * dx
    py = y0 + lam * dy
    if (qx - px) ** 2 + (qy - py) ** 2 > EPS_M * EPS_M:
        return -1.0
    return lam


@njit(cache=True, nogil=True, inline="always")
def piece_offsets(
    ax0: float,
    ay0: float,
    ax1: float,
    ay1: float,
    at0: float,
    at1: float,
    bx0: float,
    by0: float,
    bx1: float,
    by1: float,
    bt0: float,
    bt1: float,
    ex: tuple[float, float, float, float],
) -> tuple[float, float, float, float, float, float]:
    """The range of ``t_a - t_b`` over the points two pieces share: the geometry of CONTRACT §2.

    A piece whose two ends coincide (within EPS_M) is a wait over [t0, t1]; otherwise a move
    from (x0, y0) at t0 to (x1, y1) at t1. Points at ``ex`` = (source x, y, target x, y) are
    exempt. Where a and b share a point p, a is there at t_a(p) (an interval for a wait) and b
    at t_b(p); the differences ``t_a - t_b`` over the whole shared set fill an interval
    [dmin, dmax]. Delaying a by d_a and b by d_b shifts it by d_a - d_b, so temporal spacing
    ΔT holds exactly when the shifted interval avoids (-ΔT, ΔT) — the disjunction of Model 2.3
    — and the smallest gap is the distance from 0 to [dmin, dmax] (:func:`piece_gap`). When two
    moves overlap along a stretch of positive length the range is taken over the closed stretch:
    removing the finitely many exempt points does not change it.

    Returns
    -------
    (dmin, dmax, x_min, y_min, x_max, y_max)
        With the points where dmin and dmax are attained; ``(nan, nan, …)`` when the pieces
        share no point that is not exempt.
    """
    nan = np.nan
    # bounding boxes first: most pairs share no point, and this rejects them in 4 comparisons
    if (
        max(ax0, ax1) < min(bx0, bx1) - EPS_M
        or max(bx0, bx1) < min(ax0, ax1) - EPS_M
        or max(ay0, ay1) < min(by0, by1) - EPS_M
        or max(by0, by1) < min(ay0, ay1) - EPS_M
    ):
        return nan, nan, nan, nan, nan, nan
    a_wait = (ax1 - ax0) ** 2 + (ay1 - ay0) ** 2 <= EPS_M * EPS_M
    b_wait = (bx1 - bx0) ** 2 + (by1 - by0) ** 2 <= EPS_M * EPS_M
    if a_wait and b_wait:
        if (ax0 - bx0) ** 2 + (ay0 - by0) ** 2 > EPS_M * EPS_M or _exempt(ax0, ay0, ex):
            return nan, nan, nan, nan, nan, nan
        return at0 - bt1, at1 - bt0, ax0, ay0, ax0, ay0
    if b_wait and not a_wait:
        lam = _point_on_segment(bx0, by0, ax0, ay0, ax1, ay1)
        if lam < 0.0 or _exempt(bx0, by0, ex):
            return nan, nan, nan, nan, nan, nan
        ta = at0 + lam * (at1 - at0)
        return ta - bt1, ta - bt0, bx0, by0, bx0, by0
    if a_wait and not b_wait:
        lam = _point_on_segment(ax0, ay0, bx0, by0, bx1, by1)
        if lam < 0.0 or _exempt(ax0, ay0, ex):
            return nan, nan, nan, nan, nan, nan
        tb = bt0 + lam * (bt1 - bt0)
        return at0 - tb, at1 - tb, ax0, ay0, ax0, ay0

    # two moves (no libm hypot and no division before a pair is known to touch: this is the
    # innermost test of the randomized planner)
    dax = ax1 - ax0
    day = ay1 - ay0
    dbx = bx1 - bx0
    dby = by1 - by0
    # most pairs whose boxes meet share no point: one segment lies wholly on one side of the
    # other's line, by more than 2 EPS_M (sqrt-free, in squares). Every pair rejected here is
    # rejected by the exact tests below, which allow EPS_M: b's ends off a's line fail the
    # collinearity test (parallel) or put b's parameter μ out of range (crossing); a's ends off
    # b's line put λ out of range, used only where the lines surely cross (twice the angle)
    laa = dax * dax + day * day
    lbb = dbx * dbx + dby * dby
    far = 4.0 * EPS_M * EPS_M
    s0 = dax * (by0 - ay0) - day * (bx0 - ax0)  # b's ends against a's line, times |a|
    s1 = dax * (by1 - ay0) - day * (bx1 - ax0)
    if (s0 > 0.0) == (s1 > 0.0) and s0 * s0 > far * laa and s1 * s1 > far * laa:
        return nan, nan, nan, nan, nan, nan
    cross = dax * dby - day * dbx
    if cross * cross > 4e-18 * laa * lbb:
        r0 = dbx * (ay0 - by0) - dby * (ax0 - bx0)  # a's ends against b's line, times |b|
        r1 = dbx * (ay1 - by0) - dby * (ax1 - bx0)
        if (r0 > 0.0) == (r1 > 0.0) and r0 * r0 > far * lbb and r1 * r1 > far * lbb:
            return nan, nan, nan, nan, nan, nan
    la = math.sqrt(laa)
    lb = math.sqrt(lbb)
    wx = bx0 - ax0
    wy = by0 - ay0
    if abs(cross) > 1e-9 * la * lb:
        ln = wx * dby - wy * dbx  # λ · cross
        mn = wx * day - wy * dax  # μ · cross
        if cross < 0.0:
            cross, ln, mn = -cross, -ln, -mn
        ta_tol = EPS_M / la * cross
        tb_tol = EPS_M / lb * cross
        if ln < -ta_tol or ln > cross + ta_tol or mn < -tb_tol or mn > cross + tb_tol:
            return nan, nan, nan, nan, nan, nan
        lam = min(max(ln / cross, 0.0), 1.0)
        mu = min(max(mn / cross, 0.0), 1.0)
        px = ax0 + lam * dax
        py = ay0 + lam * day
        if _exempt(px, py, ex):
            return nan, nan, nan, nan, nan, nan
        d = (at0 + lam * (at1 - at0)) - (bt0 + mu * (bt1 - bt0))
        return d, d, px, py, px, py
    # parallel: collinear?
    if abs(wx * day - wy * dax) / la > EPS_M:
        return nan, nan, nan, nan, nan, nan
    mu0 = (wx * dax + wy * day) / (la * la)  # b's start on a's parameter
    mu1 = ((bx1 - ax0) * dax + (by1 - ay0) * day) / (la * la)
    lo = max(0.0, min(mu0, mu1))
    hi = min(1.0, max(mu0, mu1))
    if lo > hi + EPS_M / la:
        return nan, nan, nan, nan, nan, nan
    hi = max(hi, lo)
    # t_a - t_b is linear along the overlap: its range is spanned by the two ends
    f_lo = (at0 + lo * (at1 - at0)) - (bt0 + (lo - mu0) / (mu1 - mu0) * (bt1 - bt0))
    f_hi = (at0 + hi * (at1 - at0)) - (bt0 + (hi - mu0) / (mu1 - mu0) * (bt1 - bt0))
    xl = ax0 + lo * dax
    yl = ay0 + lo * day
    if (hi - lo) * la <= EPS_M:
        # the overlap is a single point
        if _exempt(xl, yl, ex):
            return nan, nan, nan, nan, nan, nan
        return f_lo, f_lo, xl, yl, xl, yl
    xh = ax0 + hi * dax
    yh = ay0 + hi * day
    if f_lo <= f_hi:
        return f_lo, f_hi, xl, yl, xh, yh
    return f_hi, f_lo, xh, yh, xl, yl


@njit(cache=True, nogil=True, inline="always")
def gap_from_offsets(
    dmin: float, dmax: float, x0: float, y0: float, x1: float, y1: float
) -> tuple[float, float, float]:
    """The smallest |t_a - t_b| of an offset range (the distance from 0 to [dmin, dmax]) and
    where it is attained; ``(inf, nan, nan)`` for the empty range (NaN)."""
    if dmin != dmin:  # nan: nothing shared
        return _INF, np.nan, np.nan
    if dmin > 0.0:
        return dmin, x0, y0
    if dmax < 0.0:
        return -dmax, x1, y1
    # 0 lies in the range: where the difference vanishes (linear between the two ends)
    w = -dmin / (dmax - dmin) if dmax > dmin else 0.0
    return 0.0, x0 + w * (x1 - x0), y0 + w * (y1 - y0)


@njit(cache=True, nogil=True, inline="always")
def piece_gap(
    ax0: float,
    ay0: float,
    ax1: float,
    ay1: float,
    at0: float,
    at1: float,
    bx0: float,
    by0: float,
    bx1: float,
    by1: float,
    bt0: float,
    bt1: float,
    ex: tuple[float, float, float, float],
) -> tuple[float, float, float]:
    """Smallest time difference over the points two pieces share, and one point attaining it:
    the distance from 0 to the range of :func:`piece_offsets`. ``(inf, nan, nan)`` when the
    pieces share no point that is not exempt."""
    dmin, dmax, x0, y0, x1, y1 = piece_offsets(
        ax0, ay0, ax1, ay1, at0, at1, bx0, by0, bx1, by1, bt0, bt1, ex
    )
    return gap_from_offsets(dmin, dmax, x0, y0, x1, y1)


@njit(cache=True, nogil=True, inline="always")
def _piece_range(s: int, e: int) -> tuple[int, int]:
    """Piece indices of an agent with waypoints s..e-1: no wait at the first and last waypoint."""
    n = e - s
    if n <= 1:
        return 0, 0
    return 1, 2 * (n - 1)


@njit(cache=True, nogil=True, inline="always")
def _waypoint_piece(
    kind: int,
    first: bool,
    x: float,
    y: float,
    arrive: float,
    depart: float,
    x_next: float,
    y_next: float,
    arrive_next: float,
) -> tuple[bool, float, float, float, float, float, float]:
    """Piece ``kind`` of a waypoint that is not its agent's last, as (exists, x0, y0, x1, y1,
    t0, t1): kind 0 its wait (none at the first waypoint, nor where it lasts no time: a
    zero-length wait adds no point-time the moves lack), kind 1 its move to the next one.
    The one rule :func:`fill_pieces` and :func:`spaced_in_time_order` share;
    scalars only, since numba reference-counts every array passed to a function."""
    if kind == 0:
        return (not first) and depart > arrive, x, y, x, y, arrive, depart
    return True, x, y, x_next, y_next, depart, arrive_next


#: Columns of a piece row in the hot-loop spacing test: ends, times, bounding box.
_PX0, _PY0, _PX1, _PY1, _PT0, _PT1, _XMIN, _XMAX, _YMIN, _YMAX = range(10)
PIECE_COLS = 10


@njit(cache=True, nogil=True, inline="always")
def _store_piece(
    pc: np.ndarray, p: int, x0: float, y0: float, x1: float, y1: float, t0: float, t1: float
) -> tuple[float, float, float, float]:
    """Row ``p`` of ``pc``: a piece's ends, times and bounding box (returned)."""
    pc[p, _PX0] = x0
    pc[p, _PY0] = y0
    pc[p, _PX1] = x1
    pc[p, _PY1] = y1
    pc[p, _PT0] = t0
    pc[p, _PT1] = t1
    xmin, xmax, ymin, ymax = min(x0, x1), max(x0, x1), min(y0, y1), max(y0, y1)
    pc[p, _XMIN] = xmin
    pc[p, _XMAX] = xmax
    pc[p, _YMIN] = ymin
    pc[p, _YMAX] = ymax
    return xmin, xmax, ymin, ymax


@njit(cache=True, nogil=True, inline="always")
def fill_pieces(
    x: np.ndarray,
    y: np.ndarray,
    arrive: np.ndarray,
    depart: np.ndarray,
    start: np.ndarray,
    pc: np.ndarray,
    pstart: np.ndarray,
) -> None:
    """The pieces of every agent as rows of ``pc`` (``PIECE_COLS`` columns: ends, times and
    bounding box), agent ``a``'s in rows ``pstart[a]:pstart[a + 1]``, in time order.

    The same pieces as :func:`shared_offsets` numbers: the move from each waypoint to the next,
    and the wait at every waypoint strictly between the first and the last one, left out where
    it lasts no time (a zero-length wait adds no point-time the moves lack). ``pc`` needs at
    least ``2 * len(x)`` rows. A row is written by :func:`_store_piece`, shared with
    :func:`spaced_in_time_order`'s piece-by-piece test."""
    n_agents = start.shape[0] - 1
    m = 0
    for a in range(n_agents):
        pstart[a] = m
        s = start[a]
        for j in range(s, start[a + 1] - 1):
            for kind in range(2):
                has, x0, y0, x1, y1, t0, t1 = _waypoint_piece(
                    kind, j == s, x[j], y[j], arrive[j], depart[j], x[j + 1], y[j + 1],
                    arrive[j + 1],
                )  # fmt: skip
                if not has:
                    continue
                _store_piece(pc, m, x0, y0, x1, y1, t0, t1)
                m += 1
    pstart[n_agents] = m


@njit(cache=True, nogil=True, inline="always")
def pieces_ok(
    pc: np.ndarray,
    pstart: np.ndarray,
    cursor: np.ndarray,
    spacing: float,
    exs: tuple[float, float, float, float],
) -> bool:
    """The verdict of :func:`spacing_ok` on pieces laid out by :func:`fill_pieces`.

    Every piece k of every agent b is tested against the agents a < b. Each agent's pieces are
    in time order: ``cursor[a]`` is the first piece of agent a that does not end before piece
    k's start minus ``spacing`` (those, too early for k, are too early for all later pieces of
    b), and the scan stops at the first piece that starts after k's end plus ``spacing``. Of
    the pieces between, only those whose bounding boxes meet (the box test of
    :func:`piece_offsets`, on precomputed boxes) get the exact test."""
    if spacing <= 0.0:
        return True
    for b in range(1, pstart.shape[0] - 1):
        for a in range(b):
            cursor[a] = pstart[a]
        for k in range(pstart[b], pstart[b + 1]):
            bt0 = pc[k, _PT0]
            bt1 = pc[k, _PT1]
            lo_t = bt0 - spacing
            hi_t = bt1 + spacing
            xmin = pc[k, _XMIN] - EPS_M
            xmax = pc[k, _XMAX] + EPS_M
            ymin = pc[k, _YMIN] - EPS_M
            ymax = pc[k, _YMAX] + EPS_M
            for a in range(b):
                i = cursor[a]
                a_hi = pstart[a + 1]
                while i < a_hi and pc[i, _PT1] < lo_t:
                    i += 1
                cursor[a] = i
                while i < a_hi and pc[i, _PT0] <= hi_t:
                    if not (
                        pc[i, _XMIN] > xmax
                        or pc[i, _XMAX] < xmin
                        or pc[i, _YMIN] > ymax
                        or pc[i, _YMAX] < ymin
                    ):
                        # the earlier agent's piece first, as the checker orders every pair
                        g, _, _ = piece_gap(
                            pc[i, _PX0], pc[i, _PY0], pc[i, _PX1], pc[i, _PY1],
                            pc[i, _PT0], pc[i, _PT1],
                            pc[k, _PX0], pc[k, _PY0], pc[k, _PX1], pc[k, _PY1], bt0, bt1, exs,
                        )  # fmt: skip
                        if g < spacing - EPS_S:
                            return False
                    i += 1
    return True


@njit(cache=True, nogil=True)
def spacing_ok(
    x: np.ndarray,
    y: np.ndarray,
    arrive: np.ndarray,
    depart: np.ndarray,
    start: np.ndarray,
    spacing: float,
    ex: np.ndarray,
) -> bool:
    """True when every two agents keep ``spacing`` seconds apart at every shared point.

    The hot-loop form of :func:`spacing_conflicts`, for plans whose times never decrease along
    an agent (``arrive[i] <= depart[i] <= arrive[i + 1]``, as every method lays them out). Two
    pieces whose time spans are more than ``spacing`` apart cannot conflict, and an agent's
    pieces come in time order, so a sweep over time tests only the pieces of agent a that
    overlap each piece of agent b widened by ``spacing``, and of those only the ones whose
    bounding boxes meet: the same verdict as testing all pairs, at a fraction of the cost.
    Stops at the first conflict. The randomized planner calls :func:`fill_pieces` and
    :func:`pieces_ok` itself, on buffers it keeps.
    """
    if spacing <= 0.0:
        return True
    pc = np.empty((2 * x.shape[0] + 1, PIECE_COLS))
    pstart = np.empty(start.shape[0], np.int64)
    cursor = np.empty(start.shape[0], np.int64)
    fill_pieces(x, y, arrive, depart, start, pc, pstart)
    return pieces_ok(pc, pstart, cursor, spacing, (ex[0, 0], ex[0, 1], ex[1, 0], ex[1, 1]))


@njit(cache=True, nogil=True)
def shared_offsets(
    x: np.ndarray,
    y: np.ndarray,
    arrive: np.ndarray,
    depart: np.ndarray,
    start: np.ndarray,
    ex: np.ndarray,
) -> list[tuple[int, int, int, int, float, float, float, float, float, float]]:
    """Every pair of pieces of two agents that share a point, with the range [dmin, dmax] of
    ``t_a - t_b`` over the shared set (:func:`piece_offsets`) and where its ends are attained:
    the conflicts of Model 2.3, and the checker's spacing test (:func:`spacing_conflicts`).

    Tests every pair (no time pruning), so it also serves plans whose times are not ordered.
    Each entry is ``(agent_a, piece_a, agent_b, piece_b, dmin, dmax, x_min, y_min, x_max,
    y_max)``; a piece index, relative to the agent's first waypoint, is ``2 j`` for the wait at
    waypoint j and ``2 j + 1`` for the move from j to j + 1.
    """
    exs = (ex[0, 0], ex[0, 1], ex[1, 0], ex[1, 1])
    n_agents = start.shape[0] - 1
    out = [(0, 0, 0, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)]
    out.pop()
    for a in range(n_agents):
        sa = start[a]
        a_lo, a_hi = _piece_range(sa, start[a + 1])
        for b in range(a + 1, n_agents):
            sb = start[b]
            b_lo, b_hi = _piece_range(sb, start[b + 1])
            for i in range(a_lo, a_hi):
                j = sa + (i >> 1)
                j2 = j + (i & 1)
                at0 = depart[j] if i & 1 else arrive[j]
                at1 = arrive[j2] if i & 1 else depart[j]
                if at1 <= at0 and not i & 1:
                    continue  # a zero-length wait adds no point-time the moves lack
                for k in range(b_lo, b_hi):
                    jb = sb + (k >> 1)
                    jb2 = jb + (k & 1)
                    bt0 = depart[jb] if k & 1 else arrive[jb]
                    bt1 = arrive[jb2] if k & 1 else depart[jb]
                    if bt1 <= bt0 and not k & 1:
                        continue
                    dmin, dmax, x0, y0, x1, y1 = piece_offsets(
                        x[j], y[j], x[j2], y[j2], at0, at1,
                        x[jb], y[jb], x[jb2], y[jb2], bt0, bt1, exs,
                    )  # fmt: skip
                    if dmin == dmin:
                        out.append((a, i, b, k, dmin, dmax, x0, y0, x1, y1))
    return out


@njit(cache=True, nogil=True)
def spacing_conflicts(
    x: np.ndarray,
    y: np.ndarray,
    arrive: np.ndarray,
    depart: np.ndarray,
    start: np.ndarray,
    spacing: float,
    ex: np.ndarray,
) -> tuple[float, list[tuple[int, int, int, int, float, float, float]]]:
    """Smallest gap over all shared points of all agent pairs, and every piece pair below
    spacing, each ``(agent_a, piece_a, agent_b, piece_b, gap, x, y)`` (pieces numbered as in
    :func:`shared_offsets`)."""
    out = [(0, 0, 0, 0, 0.0, 0.0, 0.0)]
    out.pop()
    best = _INF
    for a, i, b, k, dmin, dmax, x0, y0, x1, y1 in shared_offsets(x, y, arrive, depart, start, ex):
        g, px, py = gap_from_offsets(dmin, dmax, x0, y0, x1, y1)
        best = min(best, g)
        if g < spacing - EPS_S:
            out.append((a, i, b, k, g, px, py))
    return best, out


@njit(cache=True, nogil=True)
def route_adjacency(
    route_pos: np.ndarray, route_s: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Each node's neighbours along the routes, for :func:`correlate`: entries
    ``ptr[u]:ptr[u + 1]`` are ``(nb, r, s_u, s_nb)`` — node ``nb`` follows or precedes ``u``
    on route ``r``, at distances ``s_u`` and ``s_nb`` along it — in increasing ``r``.

    A move u → v is observed on route r exactly when some entry of u has ``nb == v`` and that
    ``r`` (CONTRACT §3: consecutive waypoints that are consecutive nodes of the route); a node
    lies on few routes, so the scan is short where a test of every route was not.
    """
    n_routes, n_nodes = route_pos.shape
    inv = np.full((n_routes, route_s.shape[1] + 1), -1, np.int64)
    deg = np.zeros(n_nodes + 1, np.int64)
    for r in range(n_routes):
        for u in range(n_nodes):
            p = route_pos[r, u]
            if p >= 0:
                inv[r, p] = u
    for r in range(n_routes):
        for u in range(n_nodes):
            p = route_pos[r, u]
            if p >= 0:
                deg[u + 1] += (p > 0) + (inv[r, p + 1] >= 0)
    ptr = np.cumsum(deg)
    fill = ptr[:-1].copy()
    nb = np.empty(ptr[-1], np.int64)
    rr = np.empty(ptr[-1], np.int64)
    su = np.empty(ptr[-1])
    sv = np.empty(ptr[-1])
    for u in range(n_nodes):
        for r in range(n_routes):
            p = route_pos[r, u]
            if p < 0:
                continue
            for q in (p - 1, p + 1):
                if q < 0 or inv[r, q] < 0:
                    continue
                k = fill[u]
                nb[k] = inv[r, q]
                rr[k] = r
                su[k] = route_s[r, p]
                sv[k] = route_s[r, q]
                fill[u] += 1
    return ptr, nb, rr, su, sv


@njit(cache=True, nogil=True, inline="always")
def correlate(
    node: np.ndarray,
    arrive: np.ndarray,
    depart: np.ndarray,
    start: np.ndarray,
    ptr: np.ndarray,
    nb: np.ndarray,
    rr: np.ndarray,
    su: np.ndarray,
    sv: np.ndarray,
    route_len: np.ndarray,
    obs_s: np.ndarray,
    obs_t: np.ndarray,
    cnt: np.ndarray,
    rho: np.ndarray,
) -> float:
    """Eq. 3.1 on buffers the caller owns (the planner's hot loop allocates nothing): the
    routes from :func:`route_adjacency`; ``obs_s``, ``obs_t`` (R, ≥ 2 × waypoints) and ``cnt``
    (R,) receive each route's observations in order; ``rho`` receives ρ_r. Returns the total of
    :func:`route_correlations`.

    Observations are first sorted into their routes, then each route's sums run in local
    variables, shifted by the route's first observation (which keeps the variance exact when
    all values are equal)."""
    n_routes = route_len.shape[0]
    for r in range(n_routes):
        cnt[r] = 0
    n_agents = start.shape[0] - 1
    for a in range(n_agents):
        for i in range(start[a], start[a + 1] - 1):
            u = node[i]
            v = node[i + 1]
            for q in range(ptr[u], ptr[u + 1]):
                if nb[q] != v:
                    continue
                r = rr[q]
                c = cnt[r]
                obs_s[r, c] = su[q]
                obs_t[r, c] = depart[i]
                obs_s[r, c + 1] = sv[q]
                obs_t[r, c + 1] = arrive[i + 1]
                cnt[r] = c + 2
    num = 0.0
    den = 0.0
    for r in range(n_routes):
        rho[r] = np.nan
        m = cnt[r]
        if m < 2:
            continue
        ks = obs_s[r, 0]
        kt = obs_t[r, 0]
        ss = 0.0
        st = 0.0
        sss = 0.0
        stt = 0.0
        sst = 0.0
        for c in range(m):
            ds = obs_s[r, c] - ks
            dt = obs_t[r, c] - kt
            ss += ds
            st += dt
            sss += ds * ds
            stt += dt * dt
            sst += ds * dt
        vs = sss - ss * ss / m
        vt = stt - st * st / m
        # relative thresholds: cancellation leaves ~1e-16 of the raw sums when values coincide
        if vs <= 1e-12 * (sss + 1e-300) or vt <= 1e-12 * (stt + 1e-300):
            continue
        value = (sst - ss * st / m) / math.sqrt(vs * vt)
        value = min(1.0, max(-1.0, value))
        rho[r] = value
        num += route_len[r] * abs(value)
        den += route_len[r]
    if den == 0.0:
        return 1.0
    return num / den


@njit(cache=True, nogil=True)
def route_correlations(
    node: np.ndarray,
    arrive: np.ndarray,
    depart: np.ndarray,
    start: np.ndarray,
    route_pos: np.ndarray,
    route_s: np.ndarray,
    route_len: np.ndarray,
) -> tuple[float, np.ndarray]:
    """Eq. 3.1 per route and the length-weighted total of CONTRACT §3.

    Parameters
    ----------
    route_pos : (R, n_nodes) int64
        Position of each node on each route, -1 off the route.
    route_s : (R, max_nodes) float64
        Distance along the route of its k-th node.
    route_len : (R,) float64
        Route lengths L_r.

    Returns
    -------
    total, rho
        ``total`` = Σ L_r |ρ_r| / Σ L_r over qualifying routes (1.0 when none qualifies);
        ``rho[r]`` is ρ_r, NaN where the route does not qualify.
    """
    ptr, nb, rr, su, sv = route_adjacency(route_pos, route_s)
    n_routes = route_len.shape[0]
    rho = np.empty(n_routes)
    obs_s = np.empty((n_routes, 2 * node.shape[0] + 2))
    obs_t = np.empty((n_routes, 2 * node.shape[0] + 2))
    cnt = np.empty(n_routes, np.int64)
    total = correlate(
        node, arrive, depart, start, ptr, nb, rr, su, sv, route_len, obs_s, obs_t, cnt, rho
    )
    return total, rho


@njit(cache=True, nogil=True)
def route_observations(
    node: np.ndarray,
    arrive: np.ndarray,
    depart: np.ndarray,
    start: np.ndarray,
    route_pos: np.ndarray,
    route_s: np.ndarray,
) -> list[tuple[int, int, float, float]]:
    """The observations of CONTRACT §3 as a list ``(route, agent, s, t)``, for plots: the same
    rule and the same order as :func:`correlate` (through :func:`route_adjacency`), which only
    sorts them into buffers, to stay allocation-free in the planner's hot loop; a test checks
    that the two agree."""
    ptr, nb, rr, su, sv = route_adjacency(route_pos, route_s)
    out = [(0, 0, 0.0, 0.0)]
    out.pop()
    for a in range(start.shape[0] - 1):
        for i in range(start[a], start[a + 1] - 1):
            v = node[i + 1]
            for q in range(ptr[node[i]], ptr[node[i] + 1]):
                if nb[q] == v:
                    out.append((rr[q], a, su[q], depart[i]))
                    out.append((rr[q], a, sv[q], arrive[i + 1]))
    return out


# ---------------------------------------------------------------------------------------------
# Algorithm 3.1

#: The random generator's state, four words held in registers through the hot loop.
Rng = tuple[np.uint64, np.uint64, np.uint64, np.uint64]


class Problem(NamedTuple):
    """A scenario and Algorithm 3.1's parameters on arrays: what :func:`run_chunk` reads.

    Built once per search by :func:`build_problem` and never written by the kernel, so chunks
    running on several threads share it. Nodes are numbered *locally*: only those a candidate
    can visit (the routes', the areas of interest, the source and the target), 0..n-1.

    Every element a candidate can hold — an area of interest or a fragment — has an id in a
    catalogue fixed per problem: the areas 0..n_aoi-1, then, for each route r, start edge k
    and length index i, the fragment ``cat_base[r] + k * n_len + i`` (cut at the route's end).
    Element e passes the nodes ``seq[cat_g0[e] .. cat_g1[e]]`` (forward); ``cat_io[2 o]`` and
    ``cat_io[2 o + 1]``, o = 2 e + f, are its entry and exit nodes flown forward (f = 0) or
    reversed (f = 1), ``cat_len[e]`` its internal length and ``cat_wait[e]`` its loiter.
    Drawing an element then costs one store, and laying it out needs no branch on its kind.
    """

    # the local graph
    dist: np.ndarray  # (n, n) straight-line metres
    xy: np.ndarray  # (n, 2) metres
    source: int
    target: int
    exempt: tuple[float, float, float, float]  # source x, y, target x, y (CONTRACT §2)
    # the agents and ΔT
    speed: np.ndarray  # (N,) m/s
    endurance: np.ndarray  # (N,) T_max, s
    spacing: float  # ΔT, s
    # steps 1-2: the routes (0 = the reference when has_reference) and P_r, P_d, p_n
    has_reference: bool
    p_n: float
    route_off: np.ndarray  # (R + 1,) route r's nodes are seq[route_off[r]:route_off[r + 1]]
    n_len: int
    thresholds: np.ndarray  # (2, ≥ 4) int64: row 0 P_r's CDF, row 1 P_d's, times 2^32
    lengths: np.ndarray  # (2, n_len) int64: the fragment lengths, in edges
    # the catalogue
    n_aoi: int
    seq: np.ndarray  # (n_rn + n_aoi + 1,) the routes' nodes, the areas', the target
    seq_wait: np.ndarray  # per seq index: loiter, s (0 on a route)
    cat_base: np.ndarray  # (R + 1,)
    cat_g0: np.ndarray
    cat_g1: np.ndarray
    cat_io: np.ndarray  # (4 n_cat,) flat: a row length the compiler cannot know costs time
    cat_len: np.ndarray
    cat_wait: np.ndarray
    max_wp: int  # waypoints of one agent, at most
    # step 6: the routes' adjacency (route_adjacency) and lengths L_r
    ptr: np.ndarray
    nb: np.ndarray
    rr: np.ndarray
    su: np.ndarray
    sv: np.ndarray
    route_len: np.ndarray


class Workspace(NamedTuple):
    """The buffers of one :func:`run_chunk` call: one candidate at a time, reused.

    Allocated inside :func:`run_chunk` (:func:`_workspace` is inlined), where the compiler sees
    their shapes: a row length it cannot know (``PIECE_COLS`` of the pieces) costs a multiply
    on every access, measurably in the spacing test.
    """

    perm: np.ndarray  # the elements; agent ag flies perm[a_start[ag]:a_start[ag + 1]]
    e_flip: np.ndarray  # per catalogue element: flown reversed
    a_len: np.ndarray  # (N,) elements per agent
    a_start: np.ndarray  # (N + 1,)
    # timed waypoints: in time order agent ag lays out into ag * max_wp.., then they are moved
    # down to be contiguous; agent ag's are w_*[w_start[ag]:w_start[ag + 1]]
    w_node: np.ndarray
    w_x: np.ndarray
    w_y: np.ndarray
    w_arr: np.ndarray
    w_dep: np.ndarray
    w_start: np.ndarray
    # pieces (PIECE_COLS columns); in time order agent ag's start at ag * p_cap
    pc: np.ndarray
    pstart: np.ndarray
    p_cap: int
    # the time-ordered layout's state per agent: next free waypoint slot, time after the
    # elements laid out so far, next element (a_len: the flight to the target), next free piece
    st_m: np.ndarray
    st_t: np.ndarray
    st_q: np.ndarray
    st_p: np.ndarray
    # in time order [ag * N + a2], the first piece of a2 to test for ag's next piece; whole,
    # the pieces_ok cursor
    cursor: np.ndarray
    # eq. 3.1: each route's observations, their count, ρ_r
    obs_s: np.ndarray
    obs_t: np.ndarray
    cnt: np.ndarray
    rho: np.ndarray


@njit(cache=True, nogil=True)
def _catalogue(
    route_off: np.ndarray,
    lengths: np.ndarray,
    has_reference: bool,
    seq: np.ndarray,
    seq_cum: np.ndarray,
    seq_wait: np.ndarray,
    n_aoi: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The element catalogue of :class:`Problem`: ``(cat_base, cat_g0, cat_g1, cat_io,
    cat_len, cat_wait)``; ``seq_cum`` is each seq index's distance along its route."""
    n_routes = route_off.shape[0] - 1
    n_rn = route_off[n_routes]
    n_len = lengths.shape[1]
    cat_base = np.zeros(n_routes + 1, np.int64)
    cat_base[0] = n_aoi
    for r in range(n_routes):
        cat_base[r + 1] = cat_base[r] + (route_off[r + 1] - route_off[r] - 1) * n_len
    n_cat = cat_base[n_routes]
    cat_g0 = np.zeros(n_cat, np.int64)
    cat_g1 = np.zeros(n_cat, np.int64)
    for v in range(n_aoi):
        cat_g0[v] = n_rn + v
        cat_g1[v] = n_rn + v
    for r in range(n_routes):
        kind = 0 if has_reference and r == 0 else 1
        n_edges = route_off[r + 1] - route_off[r] - 1
        for k in range(n_edges):
            for i in range(n_len):
                e = cat_base[r] + k * n_len + i
                cat_g0[e] = route_off[r] + k
                cat_g1[e] = route_off[r] + min(k + lengths[kind, i], n_edges)
    cat_io = np.zeros(4 * n_cat, np.int64)
    cat_len = np.zeros(n_cat)
    cat_wait = np.zeros(n_cat)
    for e in range(n_cat):
        g0 = cat_g0[e]
        g1 = cat_g1[e]
        cat_io[4 * e] = seq[g0]
        cat_io[4 * e + 1] = seq[g1]
        cat_io[4 * e + 2] = seq[g1]
        cat_io[4 * e + 3] = seq[g0]
        cat_len[e] = seq_cum[g1] - seq_cum[g0]
        cat_wait[e] = seq_wait[g0]
    return cat_base, cat_g0, cat_g1, cat_io, cat_len, cat_wait


def build_problem(
    *,
    dist: np.ndarray,
    xy: np.ndarray,
    route_nodes: np.ndarray,
    route_off: np.ndarray,
    route_cum: np.ndarray,
    has_reference: bool,
    reference_lengths: tuple[np.ndarray, np.ndarray],
    deception_lengths: tuple[np.ndarray, np.ndarray],
    p_n: float,
    aoi_nodes: np.ndarray,
    aoi_loiter: np.ndarray,
    speed: np.ndarray,
    endurance: np.ndarray,
    source: int,
    target: int,
    spacing: float,
    exempt: np.ndarray,
) -> Problem:
    """The :class:`Problem` of a scenario laid out on local nodes.

    Parameters
    ----------
    dist, xy : (n, n), (n, 2) float64
        Distances between and coordinates of the local nodes.
    route_nodes, route_off, route_cum
        The routes stored flat: route r (0 = the reference when ``has_reference``, then the
        deception routes) has the local nodes ``route_nodes[route_off[r]:route_off[r + 1]]``
        at distances ``route_cum[...]`` along it.
    reference_lengths, deception_lengths : (lengths, cdf)
        P_r and P_d: fragment lengths in edges and their cumulative probabilities (last 1.0).
    p_n : float
        Probability of selecting each deception route.
    aoi_nodes, aoi_loiter
        The areas of interest (local nodes) and their loiter times.
    speed, endurance : (N,) float64
        Per agent.
    source, target : int
        Local nodes.
    spacing : float
        ΔT, seconds.
    exempt : (2, 2) float64
        Source and target coordinates (CONTRACT §2).
    """
    i64, f64 = np.int64, np.float64
    route_nodes = np.ascontiguousarray(route_nodes, i64)
    route_off = np.ascontiguousarray(route_off, i64)
    route_cum = np.ascontiguousarray(route_cum, f64)
    aoi_nodes = np.ascontiguousarray(aoi_nodes, i64)
    n_routes = route_off.shape[0] - 1
    n_rn = route_nodes.shape[0]
    n_aoi = aoi_nodes.shape[0]
    # the nodes an element passes: its route's nodes for a fragment, one node for an area
    # (after the routes) and for the target (last); per seq index its distance along its
    # route (0 for an area) and loiter (0 on a route)
    seq = np.concatenate([route_nodes, aoi_nodes, np.array([target], i64)])
    seq_cum = np.zeros(n_rn + n_aoi + 1)
    seq_cum[:n_rn] = route_cum
    seq_wait = np.zeros(n_rn + n_aoi + 1)
    seq_wait[n_rn : n_rn + n_aoi] = aoi_loiter
    # fragment lengths are drawn by comparing 32 random bits with the CDF scaled to 2^32; row 0
    # the reference's, row 1 the deception routes' (padded: a threshold of 2^32 is never met)
    (ref_vals, ref_cdf), (dec_vals, dec_cdf) = reference_lengths, deception_lengths
    n_len = max(ref_vals.shape[0], dec_vals.shape[0])
    thresholds = np.full((2, max(n_len - 1, 4)), i64(4294967296))
    thresholds[0, : ref_vals.shape[0] - 1] = np.ceil(ref_cdf[:-1] * 4294967296.0).astype(i64)
    thresholds[1, : dec_vals.shape[0] - 1] = np.ceil(dec_cdf[:-1] * 4294967296.0).astype(i64)
    lengths = np.zeros((2, n_len), i64)
    lengths[0, : ref_vals.shape[0]] = ref_vals
    lengths[1, : dec_vals.shape[0]] = dec_vals
    cat = _catalogue(route_off, lengths, has_reference, seq, seq_cum, seq_wait, n_aoi)
    n_agents = speed.shape[0]
    max_elems = n_rn - n_routes + n_aoi + 1
    # eq. 3.1's routes: each local node's position on each route (-1 off it), the distance
    # along the route of its k-th node, its length
    n = xy.shape[0]
    longest = max((int(route_off[r + 1] - route_off[r]) for r in range(n_routes)), default=1)
    route_pos = np.full((n_routes, n), -1, i64)
    route_s = np.zeros((n_routes, longest))
    route_len = np.zeros(n_routes)
    for r in range(n_routes):
        lo, hi = int(route_off[r]), int(route_off[r + 1])
        route_pos[r, route_nodes[lo:hi]] = np.arange(hi - lo)
        route_s[r, : hi - lo] = route_cum[lo:hi]
        route_len[r] = route_cum[hi - 1]
    ptr, nb, rr, su, sv = route_adjacency(route_pos, route_s)
    ex = np.ascontiguousarray(exempt, f64)
    return Problem(
        dist=np.ascontiguousarray(dist, f64),
        xy=np.ascontiguousarray(xy, f64),
        source=int(source),
        target=int(target),
        exempt=(float(ex[0, 0]), float(ex[0, 1]), float(ex[1, 0]), float(ex[1, 1])),
        speed=np.ascontiguousarray(speed, f64),
        endurance=np.ascontiguousarray(endurance, f64),
        spacing=float(spacing),
        has_reference=bool(has_reference),
        p_n=float(p_n),
        route_off=route_off,
        n_len=int(n_len),
        thresholds=thresholds,
        lengths=lengths,
        n_aoi=int(n_aoi),
        seq=seq,
        seq_wait=seq_wait,
        cat_base=cat[0],
        cat_g0=cat[1],
        cat_g1=cat[2],
        cat_io=cat[3],
        cat_len=cat[4],
        cat_wait=cat[5],
        max_wp=int(n_rn + 2 * max_elems + 2 * n_agents + 2),
        ptr=ptr,
        nb=nb,
        rr=rr,
        su=su,
        sv=sv,
        route_len=route_len,
    )


@njit(cache=True, nogil=True, inline="always")
def _workspace(pb: Problem) -> Workspace:
    """Buffers for one chunk, sized for the largest candidate of ``pb`` (:class:`Workspace`)."""
    n_agents = pb.speed.shape[0]
    n_routes = pb.route_len.shape[0]
    max_wp = pb.max_wp
    p_cap = 2 * max_wp
    n_w = n_agents * max_wp
    return Workspace(
        perm=np.zeros(pb.route_off[n_routes] - n_routes + pb.n_aoi + 1, np.int64),
        e_flip=np.zeros(pb.cat_len.shape[0], np.bool_),
        a_len=np.zeros(n_agents, np.int64),
        a_start=np.zeros(n_agents + 1, np.int64),
        w_node=np.zeros(n_w, np.int64),
        w_x=np.zeros(n_w),
        w_y=np.zeros(n_w),
        w_arr=np.zeros(n_w),
        w_dep=np.zeros(n_w),
        w_start=np.zeros(n_agents + 1, np.int64),
        pc=np.zeros((n_agents * p_cap + 1, PIECE_COLS)),
        pstart=np.zeros(n_agents + 1, np.int64),
        p_cap=p_cap,
        st_m=np.zeros(n_agents, np.int64),
        st_t=np.zeros(n_agents),
        st_q=np.zeros(n_agents, np.int64),
        st_p=np.zeros(n_agents, np.int64),
        cursor=np.zeros(max(n_agents * n_agents, n_agents + 1), np.int64),
        obs_s=np.zeros((n_routes, 2 * max_wp)),
        obs_t=np.zeros((n_routes, 2 * max_wp)),
        cnt=np.zeros(n_routes, np.int64),
        rho=np.zeros(n_routes),
    )


def _borrowed_typing(typingctx: Any, tup: Any) -> Any:
    if not isinstance(tup, types.BaseTuple):
        return None
    members: Any = tup  # its member types
    arrays = [i for i, ty in enumerate(members) if isinstance(ty, types.Array)]

    def codegen(context: Any, builder: Any, sig: Any, args: Any) -> Any:
        out = args[0]
        for i in arrays:
            ary = context.make_array(members[i])(context, builder, builder.extract_value(out, i))
            ary.meminfo = ary.meminfo.type(None)  # the null pointer
            out = builder.insert_value(out, ary._getvalue(), i)
        return out

    return tup(tup), codegen


def _keep_alive_typing(typingctx: Any, obj: Any) -> Any:
    def codegen(context: Any, builder: Any, sig: Any, args: Any) -> Any:
        return context.get_dummy_value()

    return types.none(obj), codegen


_T = TypeVar("_T")

#: ``_borrowed(tup)``: ``tup`` (a tuple) with each of its arrays replaced by the same array
#: holding no reference (a null meminfo), for code that would otherwise count references on
#: every use. Valid only while the arrays it borrows from live: :func:`run_chunk` borrows from
#: its argument (which its caller holds) and from its workspace (kept to the end by
#: :func:`_keep_alive`).
_borrowed = cast(Callable[[_T], _T], intrinsic(_borrowed_typing))
#: ``_keep_alive(obj)``: a use of ``obj`` that does nothing: numba releases a value after its
#: last use, and the arrays of a :func:`_borrowed` copy must outlive the copy.
_keep_alive = cast(Callable[[object], None], intrinsic(_keep_alive_typing))


@njit(cache=True, nogil=True, inline="always")
def draw_elements(pb: Problem, ws: Workspace, rng: Rng) -> tuple[int, Rng]:
    """Steps 1–2 of Algorithm 3.1 (thesis §3.3.2): the candidate's elements into ``ws.perm``.

    The areas of interest, then the fragments of p_r — consecutive, disjoint, their edge
    counts drawn from P_r, the last cut at the end of the route when the drawn count overruns
    it — then those of each deception route selected with probability p_n, drawn from P_d.
    One random output per fragment, its length from the high half. Returns the number of
    elements and the generator's state.
    """
    s0, s1, s2, s3 = rng
    perm = ws.perm
    route_off = pb.route_off
    cat_base = pb.cat_base
    thr = pb.thresholds
    vals = pb.lengths
    n_len = pb.n_len
    n_aoi = pb.n_aoi
    for v in range(n_aoi):
        perm[v] = v
    n_el = n_aoi
    for r in range(route_off.shape[0] - 1):
        kind = 0
        if not (pb.has_reference and r == 0):
            kind = 1
            x_, s0, s1, s2, s3 = step(s0, s1, s2, s3)
            if unit(x_) >= pb.p_n:
                continue
        cb = cat_base[r]
        n_edges = route_off[r + 1] - route_off[r] - 1
        k = 0
        while k < n_edges:
            x_, s0, s1, s2, s3 = step(s0, s1, s2, s3)
            hi32 = np.int64(x_ >> _U64(32))
            # branch-free: a data-dependent branch here mispredicts half the time; up to five
            # lengths in four fixed comparisons (unused thresholds are never met)
            idx = (
                (hi32 >= thr[kind, 0])
                + (hi32 >= thr[kind, 1])
                + (hi32 >= thr[kind, 2])
                + (hi32 >= thr[kind, 3])
            )
            for c in range(4, n_len - 1):
                idx += hi32 >= thr[kind, c]
            perm[n_el] = cb + k * n_len + idx
            n_el += 1
            k = min(k + vals[kind, idx], n_edges)
    return n_el, (s0, s1, s2, s3)


@njit(cache=True, nogil=True, inline="always")
def assign_elements(pb: Problem, ws: Workspace, n_el: int, rng: Rng) -> Rng:
    """Step 3 of Algorithm 3.1 (thesis §3.3.2, P′ and P_A uniform): how many of the ``n_el``
    elements each agent gets, into ``ws.a_len`` and ``ws.a_start``.

    Every element goes to a uniformly drawn agent; only the counts are drawn here (for two
    agents the set bits of n_el random bits, otherwise one draw per element, two per output).
    Which elements, and in which order, :func:`order_within_endurance` draws as one uniform
    shuffle of all of them, agent 0 taking its count first, then agent 1, …: the same law as
    shuffling each agent's own (module docstring).
    """
    s0, s1, s2, s3 = rng
    a_len = ws.a_len
    a_start = ws.a_start
    n_agents = a_len.shape[0]
    if n_agents == 2:
        c0 = 0
        for b in range(0, n_el, 64):
            x_, s0, s1, s2, s3 = step(s0, s1, s2, s3)
            if n_el - b < 64:
                x_ &= (_U64(1) << _U64(n_el - b)) - _U64(1)
            c0 += popcount64(x_)
        a_len[0] = c0
        a_len[1] = n_el - c0
    else:
        for q in range(n_agents):
            a_len[q] = 0
        for e in range(0, n_el, 2):
            x_, s0, s1, s2, s3 = step(s0, s1, s2, s3)
            a_len[below32(x_ >> _U64(32), n_agents)] += 1
            if e + 1 < n_el:
                a_len[below32(x_ & _LOW32, n_agents)] += 1
    for q in range(n_agents):
        a_start[q + 1] = a_start[q] + a_len[q]
    return (s0, s1, s2, s3)


@njit(cache=True, nogil=True, inline="always")
def order_within_endurance(pb: Problem, ws: Workspace, n_el: int, rng: Rng) -> tuple[bool, Rng]:
    """Step 4 of Algorithm 3.1 (thesis §3.3.2, S_i = shuffle(E_i, V_i) and the T_max test):
    agent by agent, its elements in uniform order and each fragment's orientation, and the
    agent's airborne time against its endurance.

    Agent ag's positions of a forward Fisher–Yates over all elements (each draw among those
    not yet taken) and each element's orientation (bit 31 of the same output, into
    ``ws.e_flip``). The airborne distance adds up straight E2 flights from the source to the
    first element, between elements and from the last one to the target, the fragments'
    street edges and the loiters (scaled by speed), and the candidate is dropped as soon as an
    agent is over its endurance, before the next agent's draws. Returns whether every agent
    is within endurance, and the generator's state.
    """
    s0, s1, s2, s3 = rng
    perm = ws.perm
    e_flip = ws.e_flip
    a_start = ws.a_start
    dist = pb.dist
    cat_io = pb.cat_io
    cat_len = pb.cat_len
    cat_wait = pb.cat_wait
    speed = pb.speed
    endurance = pb.endurance
    source = pb.source
    target = pb.target
    ok = True
    for ag in range(speed.shape[0]):
        pos = source
        sp = speed[ag]
        limit = endurance[ag] * sp
        d_acc = 0.0
        for q in range(a_start[ag], a_start[ag + 1]):
            x_, s0, s1, s2, s3 = step(s0, s1, s2, s3)
            j = q + below32(x_ >> _U64(32), n_el - q)
            e = perm[j]
            perm[j] = perm[q]
            perm[q] = e
            f = np.int64((x_ >> _U64(31)) & _U64(1))
            e_flip[e] = f == 1
            o = 2 * e + f
            d_acc += dist[pos, cat_io[2 * o]] + cat_len[e] + cat_wait[e] * sp
            pos = cat_io[2 * o + 1]
            if d_acc > limit:
                break
        # stricter than the checker by its 1e-6 s slack
        if d_acc > limit or (d_acc + dist[pos, target]) / sp > endurance[ag]:
            ok = False
            break
    return ok, (s0, s1, s2, s3)


@njit(cache=True, nogil=True, inline="always")
def spaced_in_time_order(pb: Problem, ws: Workspace) -> tuple[bool, int]:
    """Steps 5a of Algorithm 3.1 (thesis §3.3.2, the ΔT test), for when most candidates fail
    it: the timed waypoints (every agent launching at t = 0 from the source) laid out in time
    order, each piece tested as soon as it is final.

    The agent furthest behind lays out its next element, and every piece (CONTRACT §2) is
    tested against the other agents' pieces laid out so far, so a candidate is dropped at its
    first conflict in time instead of after its full layout. Every pair of pieces is tested
    once, when the later of the two is laid out; each agent lays out into its own region of
    the waypoint and piece buffers, and the waypoints of a candidate that passes are then
    moved down to be contiguous. The same verdicts as :func:`spaced_whole`. Returns (no
    conflict, number of waypoints).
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
    pc = ws.pc
    st_m = ws.st_m
    st_t = ws.st_t
    st_q = ws.st_q
    st_p = ws.st_p
    cursor = ws.cursor
    p_cap = ws.p_cap
    dist = pb.dist
    xy = pb.xy
    seq = pb.seq
    seq_wait = pb.seq_wait
    cat_g0 = pb.cat_g0
    cat_g1 = pb.cat_g1
    speed = pb.speed
    source = pb.source
    spacing = pb.spacing
    exs = pb.exempt
    max_wp = pb.max_wp
    n_agents = speed.shape[0]
    to_target = seq.shape[0] - 1
    test_spacing = spacing > 0.0 and n_agents > 1
    for ag in range(n_agents):
        m0 = ag * max_wp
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
        if q == a_len[ag]:  # the flight to the target
            p0, dp, count, wait = to_target, 1, 1, 0.0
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
                # the other agents' pieces within spacing in time (each agent's are in time
                # order; the cursor skips those ending too early for this piece, so too early
                # for the later ones), bounding boxes first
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
                            # the lower-numbered agent's piece first, as the checker orders
                            # every pair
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
                                clash = True
                                break
                        i += 1
                    if clash:
                        break
                if clash:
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
    # the agents' waypoints, contiguous (moved down in place: the regions are in order)
    m = 0
    for ag in range(n_agents):
        w_start[ag] = m
        for i in range(ag * max_wp, st_m[ag]):
            w_node[m] = w_node[i]
            w_arr[m] = w_arr[i]
            w_dep[m] = w_dep[i]
            m += 1
    w_start[n_agents] = m
    return True, m


@njit(cache=True, nogil=True, inline="always")
def spaced_whole(pb: Problem, ws: Workspace) -> tuple[bool, int]:
    """Step 5b of Algorithm 3.1 (thesis §3.3.2, the ΔT test), for when most candidates pass
    it: the timed waypoints (every agent launching at t = 0 from the source) laid out one
    agent after the other, then the spacing test of CONTRACT §2 on the whole candidate
    (:func:`fill_pieces` and :func:`pieces_ok`, the body of :func:`spacing_ok`).

    A loop of its own: laying whole candidates out through :func:`spaced_in_time_order`'s,
    without its tests, measured slower. The same verdicts as it. Returns (no conflict, number of
    waypoints).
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
    source = pb.source
    n_agents = speed.shape[0]
    to_target = seq.shape[0] - 1
    m = 0
    for ag in range(n_agents):
        w_start[ag] = m
        sp = speed[ag]
        w_node[m] = source
        w_x[m] = xy[source, 0]
        w_y[m] = xy[source, 1]
        w_arr[m] = 0.0
        w_dep[m] = 0.0
        m += 1
        t = 0.0
        for q in range(a_len[ag] + 1):
            if q == a_len[ag]:  # the flight to the target
                p0, dp, count, wait = to_target, 1, 1, 0.0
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
                t += dist[prev, node] / sp
                w_node[m] = node
                w_x[m] = xy[node, 0]
                w_y[m] = xy[node, 1]
                w_arr[m] = t
                w_dep[m] = t
                m += 1
            t += wait
            w_dep[m - 1] = t
    w_start[n_agents] = m
    if pb.spacing > 0.0:
        fill_pieces(w_x, w_y, w_arr, w_dep, w_start, ws.pc, ws.pstart)
        if not pieces_ok(ws.pc, ws.pstart, ws.cursor, pb.spacing, pb.exempt):
            return False, m
    return True, m


@njit(cache=True, nogil=True, inline="always")
def score_candidate(pb: Problem, ws: Workspace) -> float:
    """Step 6, eq. 3.1 (thesis §3.3.3): the score of a laid-out candidate (:func:`correlate`,
    the body of :func:`route_correlations`)."""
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
) -> tuple[int, int, int, int, int, float, int]:
    """Run one seeded stream of Algorithm 3.1 (thesis §3.3.2) on ``pb``: ``iterations``
    candidates, each drawn, tested against T_max and ΔT and scored by eq. 3.1.

    The best feasible candidate of this call is written to ``best_*`` (node, arrive, depart:
    at least ``pb.max_wp`` per agent; start: N + 1) when its score is below ``copy_below``
    (the caller's best so far). ``records`` receives the successive improvements of this
    call's own best, starting from +inf (at most ``records.size``; later ones overwrite the
    last slot).

    A candidate is laid out in time order (:func:`spaced_in_time_order`) unless more than
    ``INTERLEAVE_BELOW`` of those that met T_max so far (``prior_*``: in earlier chunks of the
    same worker) also met ΔT, where whole layouts tested once (:func:`spaced_whole`) are
    cheaper; both give the same verdicts and draw nothing at random.

    Returns
    -------
    (candidates, met_endurance, met_spacing, first_feasible, n_records, best_score, best_len)
        ``first_feasible`` is the 0-based index of the first feasible candidate, -1 if none;
        ``best_len`` the number of waypoints written (0 if nothing was copied).
    """
    st = seed_state(seed)
    rng = (st[0], st[1], st[2], st[3])
    buffers = _workspace(pb)
    # borrowed copies: the step functions count no references on them (module docstring)
    prob = _borrowed(pb)
    ws = _borrowed(buffers)
    met_end = 0
    met_spc = 0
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
        if met_spc + prior_spacing <= INTERLEAVE_BELOW * (met_end + prior_endurance):
            ok, m = spaced_in_time_order(prob, ws)
        else:
            ok, m = spaced_whole(prob, ws)
        if not ok:
            continue
        met_spc += 1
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
    _keep_alive(buffers)  # ws borrows its arrays
    return iterations, met_end, met_spc, first, n_rec, chunk_best, best_len


# ---------------------------------------------------------------------------------------------
# The cache and the tolerances


@njit(cache=True, nogil=True)
def _frozen_tolerances() -> tuple[float, float]:
    """The tolerances compiled into this module's cached code."""
    return EPS_M, EPS_S


def _drop_stale_cache() -> None:
    """Drop the on-disk cache of every kernel of this module when it was compiled with other
    tolerances than :mod:`feint.tolerances` holds now.

    numba freezes global values into the compiled code and checks a cached kernel against its
    own source file only, so a change of :mod:`feint.tolerances` alone would otherwise leave
    every cached kernel with the old values. ``Dispatcher.recompile`` empties a kernel's cache
    index (and compiles what is loaded); kernels then compile afresh when first called.
    """
    if _frozen_tolerances() == (EPS_M, EPS_S):
        return
    for obj in list(globals().values()):
        if isinstance(obj, Dispatcher):
            obj.recompile()


_drop_stale_cache()
