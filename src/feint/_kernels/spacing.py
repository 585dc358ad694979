"""The spacing geometry of docs/formats.md §2 on plain arrays: where and when two agents' pieces
meet, and whether a plan keeps temporal spacing ΔT.

These are the *only* implementations of the spacing rule in feint: :mod:`feint.evaluation.check`
calls :func:`spacing_conflicts` on a plan converted to arrays, the spacing model of
:mod:`feint.planning.spacing` reads :func:`shared_offsets`, and the generators inline
:func:`piece_gap`, :func:`fill_pieces` and :func:`pieces_ok` into their hot loops, so a plan a
generator accepts is exactly a plan the checker accepts. The values of
:mod:`feint.core.tolerances` are frozen into the compiled code (:mod:`feint._kernels._cache`).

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

from feint._kernels._cache import dependency_sources, drop_stale_cache, source_fingerprint
from feint._kernels._jit import njit
from feint.core import tolerances
from feint.core.tolerances import EPS_M, EPS_S, MAX_SITES

_INF = np.inf


#: The length of the exempt tuple: MAX_SITES (x, y) pairs, the unused ones NaN.
EXEMPT_LEN = 2 * MAX_SITES
assert EXEMPT_LEN == 16, "exempt_tuple spells out 16 elements"


@njit(cache=True, nogil=True)
def exempt_tuple(ex: np.ndarray) -> tuple[float, ...]:
    """The exempt points of docs/formats.md §2 (every launch and recovery site), rows (x, y)
    of ``ex``, as the one flat tuple the kernels take: :data:`EXEMPT_LEN` floats, the pairs
    past the last site NaN. Scalars, not an array: numba reference-counts every array passed
    to a function, which cost more than the whole test in the hot loop; one size for every
    scenario, so that the kernels compile once. Rows that are NaN (:func:`exempt_rows`'s
    padding) end the sites. The tuple is spelt out element by element, which both numba and
    the pure twin (:mod:`feint._kernels._jit`) execute as it stands."""
    if ex.shape[0] > MAX_SITES:
        raise ValueError("more exempt points than MAX_SITES")
    f = np.full(EXEMPT_LEN, np.nan)
    for k in range(ex.shape[0]):
        f[2 * k] = ex[k, 0]
        f[2 * k + 1] = ex[k, 1]
    return (
        f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7],
        f[8], f[9], f[10], f[11], f[12], f[13], f[14], f[15],
    )  # fmt: skip


@njit(cache=True, nogil=True)
def exempt_rows(exs: tuple[float, ...]) -> np.ndarray:
    """The rows (x, y) of an exempt tuple (:func:`exempt_tuple`), NaN past the last site: the
    array form :func:`spacing_ok` and :func:`shared_offsets` take."""
    ex = np.empty((MAX_SITES, 2))
    for k in range(MAX_SITES):
        ex[k, 0] = exs[2 * k]
        ex[k, 1] = exs[2 * k + 1]
    return ex


@njit(cache=True, nogil=True, inline="always")
def _at(px: float, py: float, sx: float, sy: float) -> bool:
    """(px, py) within EPS_M of (sx, sy); never at a NaN site."""
    return abs(px - sx) <= EPS_M and abs(py - sy) <= EPS_M


@njit(cache=True, nogil=True, inline="always")
def _exempt(px: float, py: float, ex: tuple[float, ...]) -> bool:
    """True where (px, py) is within EPS_M of an exempt point of ``ex`` (:func:`exempt_tuple`).
    Spelt out with constant indices: a tuple indexed by a loop variable is copied to memory on
    every call, and this runs at every point two pieces share; a NaN pair is never met, and the
    test stops after two sites where the third is NaN (one launch and one recovery site)."""
    if _at(px, py, ex[0], ex[1]) or _at(px, py, ex[2], ex[3]):
        return True
    if ex[4] != ex[4]:
        return False
    return (
        _at(px, py, ex[4], ex[5]) or _at(px, py, ex[6], ex[7]) or _at(px, py, ex[8], ex[9])
        or _at(px, py, ex[10], ex[11]) or _at(px, py, ex[12], ex[13])
        or _at(px, py, ex[14], ex[15])
    )  # fmt: skip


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
    ex: tuple[float, ...],
) -> tuple[float, float, float, float, float, float]:
    """The range of ``t_a - t_b`` over the points two pieces share: the geometry of
    docs/formats.md §2.

    A piece whose two ends coincide (within EPS_M) is a wait over [t0, t1]; otherwise a move
    from (x0, y0) at t0 to (x1, y1) at t1. Points at ``ex`` (the sites, :func:`exempt_tuple`) are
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
    ex: tuple[float, ...],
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
    (:func:`feint._kernels.layout.spaced_in_time_order`) share;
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
    exs: tuple[float, ...],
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
    return pieces_ok(pc, pstart, cursor, spacing, exempt_tuple(ex))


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
    exs = exempt_tuple(ex)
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


# ---------------------------------------------------------------------------------------------
# The cache

#: The sources this module's compiled code depends on besides its own.
SOURCES = dependency_sources(tolerances)
_DEPENDENCIES = source_fingerprint(*SOURCES)


@njit(cache=True, nogil=True)
def _built_with() -> int:
    """:data:`_DEPENDENCIES` as it was when the cached code was compiled."""
    return _DEPENDENCIES


drop_stale_cache(globals(), _built_with, _DEPENDENCIES)
