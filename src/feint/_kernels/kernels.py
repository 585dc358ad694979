"""The numba kernels of feint's plan evaluation, and the random generator.

The kernel of the randomized planner, Algorithm 3.1, is :mod:`feint._kernels.randomized`; it
inlines the functions of this module. numba's on-disk cache is keyed on each function's own
source file, so a cached kernel is not recompiled when a module it inlines or reads constants
from changes: each kernel module therefore fingerprints the sources it depends on and drops its
own cache when they differ from those it was compiled with (:mod:`feint._kernels._cache`). This
module depends on :mod:`feint.core.tolerances`, whose values numba freezes into the compiled code.

Random numbers
--------------
A small, fast, reproducible random generator for the numba kernels: xoshiro256+ seeded by
splitmix64 (Blackman & Vigna). :func:`seed_state` expands a seed into four words, which the
kernel then holds in local variables and advances with :func:`step`, so a stream depends only
on its seed, never on numba's global generator or on threads.

Plan evaluation
---------------
Numba kernels for plan evaluation: temporal spacing (docs/formats.md §2) and eq. 3.1
(docs/formats.md §3).

These are the *only* implementations of the spacing geometry and of the correlation score in feint.
:mod:`feint.evaluation.check` and :mod:`feint.evaluation.metrics` call them on a plan converted to
arrays, and the randomized planner calls them on every candidate inside its hot loop, so a plan the
planner accepts is exactly a plan the checker accepts.

A plan on arrays
----------------
``node[i], x[i], y[i], arrive[i], depart[i]`` for every waypoint of every agent, agents one after
the other; ``start[a]:start[a + 1]`` are agent ``a``'s waypoints.

An agent's trajectory is a sequence of *pieces*: a *move* from waypoint ``i`` (leaving at
``depart[i]``) to ``i + 1`` (arriving at ``arrive[i + 1]``), straight and at constant speed, and
a *wait* at every waypoint strictly between the first and the last one, over
``[arrive[i], depart[i]]``. The time before the first departure and after the last arrival is
spent on the ground at the source and target, which docs/formats.md §2 exempts anyway.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from feint._kernels._cache import drop_stale_cache, source_fingerprint
from feint.core import tolerances
from feint.core.tolerances import EPS_M, EPS_S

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
    """The range of ``t_a - t_b`` over the points two pieces share: the geometry of
    docs/formats.md §2.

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
    The one rule :func:`fill_pieces` and the randomized planner's piece-by-piece test
    (:func:`feint._kernels.randomized.spaced_in_time_order`) share;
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
    least ``2 * len(x)`` rows. A row is written by :func:`_store_piece`, shared with the
    randomized planner's piece-by-piece test."""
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
    ``r`` (docs/formats.md §3: consecutive waypoints that are consecutive nodes of the route);
    a node lies on few routes, so the scan is short where a test of every route would not be.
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

    Observations are first sorted into their routes, then :func:`route_rho` computes eq. 3.1
    from them."""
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
    return route_rho(obs_s, obs_t, cnt, route_len, rho)


@njit(cache=True, nogil=True, inline="always")
def route_rho(
    obs_s: np.ndarray, obs_t: np.ndarray, cnt: np.ndarray, route_len: np.ndarray, rho: np.ndarray
) -> float:
    """Eq. 3.1 from each route's observations: ``obs_s[r, :cnt[r]]``, ``obs_t[r, :cnt[r]]``.
    Writes ρ_r to ``rho`` (NaN where the route does not qualify: fewer than two observations or
    no spread in s or t) and returns Σ L_r |ρ_r| / Σ L_r over the routes that qualify (1.0 when
    none does).

    Each route's sums run in local variables, shifted by its first observation (which keeps the
    variance exact when all values are equal)."""
    n_routes = route_len.shape[0]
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
def observed_rho(obs_s: np.ndarray, obs_t: np.ndarray, cnt: np.ndarray) -> np.ndarray:
    """ρ_r of :func:`route_rho` for observations the caller sorted into routes (a subset of a
    plan's, as the observers of :mod:`feint.evaluation.observers` see them)."""
    rho = np.empty(cnt.shape[0])
    route_rho(obs_s, obs_t, cnt, np.ones(cnt.shape[0]), rho)
    return rho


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
    """Eq. 3.1 per route and the length-weighted total of docs/formats.md §3.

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
    """The observations of docs/formats.md §3 as a list ``(route, agent, s, t)``, for plots:
    the same rule and the same order as :func:`correlate` (through :func:`route_adjacency`),
    which only sorts them into buffers, to stay allocation-free in the planner's hot loop; a
    test checks that the two agree."""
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
# The cache

#: The sources this module's compiled code depends on besides its own.
_DEPENDENCIES = source_fingerprint(tolerances.__file__)


@njit(cache=True, nogil=True)
def _built_with() -> int:
    """:data:`_DEPENDENCIES` as it was when the cached code was compiled."""
    return _DEPENDENCIES


drop_stale_cache(globals(), _built_with, _DEPENDENCIES)
