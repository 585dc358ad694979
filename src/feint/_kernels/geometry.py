"""Numba kernels for plan evaluation: temporal spacing (CONTRACT §2) and eq. 3.1 (CONTRACT §3).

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
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: Geometric tolerance in metres: points closer than this are the same point.
EPS_M = 1e-6
#: Temporal tolerance in seconds for every comparison of times.
EPS_S = 1e-6

_INF = np.inf


@njit(cache=True, nogil=True)
def _exempt(px: float, py: float, ex: np.ndarray) -> bool:
    """True where (px, py) is within EPS_M of one of the exempt points (source, target)."""
    for k in range(ex.shape[0]):
        if abs(px - ex[k, 0]) <= EPS_M and abs(py - ex[k, 1]) <= EPS_M:
            return True
    return False


@njit(cache=True, nogil=True)
def _interval_distance(a: float, b0: float, b1: float) -> float:
    """Distance from the time ``a`` to the interval [b0, b1]."""
    if a < b0:
        return b0 - a
    if a > b1:
        return a - b1
    return 0.0


@njit(cache=True, nogil=True)
def _point_on_segment(
    qx: float, qy: float, x0: float, y0: float, x1: float, y1: float
) -> float:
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
    if math.hypot(qx - px, qy - py) > EPS_M:
        return -1.0
    return lam


@njit(cache=True, nogil=True)
def piece_gap(
    ax0: float, ay0: float, ax1: float, ay1: float, at0: float, at1: float,
    bx0: float, by0: float, bx1: float, by1: float, bt0: float, bt1: float,
    ex: np.ndarray,
) -> tuple[float, float, float]:
    """Smallest time difference over the points two pieces share, and one point attaining it.

    A piece whose two ends coincide (within EPS_M) is a wait over [t0, t1]; otherwise a move
    from (x0, y0) at t0 to (x1, y1) at t1. Points in ``ex`` (source, target) are exempt. When
    two moves overlap along a stretch of positive length, the minimum is taken over the whole
    closed stretch: removing the finitely many exempt points does not change the infimum.

    Returns ``(inf, nan, nan)`` when the pieces share no point that is not exempt.
    """
    a_wait = math.hypot(ax1 - ax0, ay1 - ay0) <= EPS_M
    b_wait = math.hypot(bx1 - bx0, by1 - by0) <= EPS_M
    if a_wait and b_wait:
        if math.hypot(ax0 - bx0, ay0 - by0) > EPS_M or _exempt(ax0, ay0, ex):
            return _INF, np.nan, np.nan
        gap = max(0.0, max(at0, bt0) - min(at1, bt1))
        return gap, ax0, ay0
    if b_wait and not a_wait:
        lam = _point_on_segment(bx0, by0, ax0, ay0, ax1, ay1)
        if lam < 0.0 or _exempt(bx0, by0, ex):
            return _INF, np.nan, np.nan
        ta = at0 + lam * (at1 - at0)
        return _interval_distance(ta, bt0, bt1), bx0, by0
    if a_wait and not b_wait:
        lam = _point_on_segment(ax0, ay0, bx0, by0, bx1, by1)
        if lam < 0.0 or _exempt(ax0, ay0, ex):
            return _INF, np.nan, np.nan
        tb = bt0 + lam * (bt1 - bt0)
        return _interval_distance(tb, at0, at1), ax0, ay0

    # two moves
    dax = ax1 - ax0
    day = ay1 - ay0
    dbx = bx1 - bx0
    dby = by1 - by0
    la = math.hypot(dax, day)
    lb = math.hypot(dbx, dby)
    # quick reject on bounding boxes
    if (
        max(ax0, ax1) < min(bx0, bx1) - EPS_M
        or max(bx0, bx1) < min(ax0, ax1) - EPS_M
        or max(ay0, ay1) < min(by0, by1) - EPS_M
        or max(by0, by1) < min(ay0, ay1) - EPS_M
    ):
        return _INF, np.nan, np.nan
    cross = dax * dby - day * dbx
    wx = bx0 - ax0
    wy = by0 - ay0
    if abs(cross) > 1e-9 * la * lb:
        lam = (wx * dby - wy * dbx) / cross
        mu = (wx * day - wy * dax) / cross
        ta_tol = EPS_M / la
        tb_tol = EPS_M / lb
        if lam < -ta_tol or lam > 1.0 + ta_tol or mu < -tb_tol or mu > 1.0 + tb_tol:
            return _INF, np.nan, np.nan
        lam = min(max(lam, 0.0), 1.0)
        mu = min(max(mu, 0.0), 1.0)
        px = ax0 + lam * dax
        py = ay0 + lam * day
        if _exempt(px, py, ex):
            return _INF, np.nan, np.nan
        ta = at0 + lam * (at1 - at0)
        tb = bt0 + mu * (bt1 - bt0)
        return abs(ta - tb), px, py
    # parallel: collinear?
    if abs(wx * day - wy * dax) / la > EPS_M:
        return _INF, np.nan, np.nan
    mu0 = (wx * dax + wy * day) / (la * la)  # b's start on a's parameter
    mu1 = ((bx1 - ax0) * dax + (by1 - ay0) * day) / (la * la)
    lo = max(0.0, min(mu0, mu1))
    hi = min(1.0, max(mu0, mu1))
    tol = EPS_M / la
    if lo > hi + tol:
        return _INF, np.nan, np.nan
    # time of a and of b at a's parameter l
    ta_lo = at0 + lo * (at1 - at0)
    ta_hi = at0 + hi * (at1 - at0)
    tb_lo = bt0 + (lo - mu0) / (mu1 - mu0) * (bt1 - bt0)
    tb_hi = bt0 + (hi - mu0) / (mu1 - mu0) * (bt1 - bt0)
    f_lo = ta_lo - tb_lo
    f_hi = ta_hi - tb_hi
    if (hi - lo) * la <= EPS_M:
        # the overlap is a single point
        px = ax0 + lo * dax
        py = ay0 + lo * day
        if _exempt(px, py, ex):
            return _INF, np.nan, np.nan
        return abs(f_lo), px, py
    if f_lo == 0.0 or f_hi == 0.0 or (f_lo < 0.0) != (f_hi < 0.0):
        lz = lo + (hi - lo) * (abs(f_lo) / (abs(f_lo) + abs(f_hi)) if f_lo != f_hi else 0.0)
        return 0.0, ax0 + lz * dax, ay0 + lz * day
    if abs(f_lo) <= abs(f_hi):
        return abs(f_lo), ax0 + lo * dax, ay0 + lo * day
    return abs(f_hi), ax0 + hi * dax, ay0 + hi * day


@njit(cache=True, nogil=True)
def _piece(
    i: int, first: int, x: np.ndarray, y: np.ndarray, arrive: np.ndarray, depart: np.ndarray
) -> tuple[float, float, float, float, float, float]:
    """Piece k of an agent: even k = 2j is the wait at waypoint first + j, odd is the move after."""
    j = first + i // 2
    if i % 2 == 0:
        return x[j], y[j], x[j], y[j], arrive[j], depart[j]
    return x[j], y[j], x[j + 1], y[j + 1], depart[j], arrive[j + 1]


@njit(cache=True, nogil=True)
def _piece_range(s: int, e: int) -> tuple[int, int]:
    """Piece indices of an agent with waypoints s..e-1: no wait at the first and last waypoint."""
    n = e - s
    if n <= 1:
        return 0, 0
    return 1, 2 * (n - 1)


@njit(cache=True, nogil=True)
def spacing_ok(
    x: np.ndarray, y: np.ndarray, arrive: np.ndarray, depart: np.ndarray,
    start: np.ndarray, spacing: float, ex: np.ndarray,
) -> bool:
    """True when every two agents keep ``spacing`` seconds apart at every shared point."""
    if spacing <= 0.0:
        return True
    n_agents = start.shape[0] - 1
    for a in range(n_agents):
        sa = start[a]
        a_lo, a_hi = _piece_range(sa, start[a + 1])
        for b in range(a + 1, n_agents):
            sb = start[b]
            b_lo, b_hi = _piece_range(sb, start[b + 1])
            for i in range(a_lo, a_hi):
                ax0, ay0, ax1, ay1, at0, at1 = _piece(i, sa, x, y, arrive, depart)
                if i % 2 == 0 and at1 <= at0:
                    continue  # a zero-length wait adds no point-time the moves lack
                for k in range(b_lo, b_hi):
                    bx0, by0, bx1, by1, bt0, bt1 = _piece(k, sb, x, y, arrive, depart)
                    if k % 2 == 0 and bt1 <= bt0:
                        continue
                    g, _, _ = piece_gap(
                        ax0, ay0, ax1, ay1, at0, at1, bx0, by0, bx1, by1, bt0, bt1, ex
                    )
                    if g < spacing - EPS_S:
                        return False
    return True


@njit(cache=True, nogil=True)
def spacing_conflicts(
    x: np.ndarray, y: np.ndarray, arrive: np.ndarray, depart: np.ndarray,
    start: np.ndarray, spacing: float, ex: np.ndarray,
) -> tuple[float, list[tuple[int, int, int, int, float, float, float]]]:
    """Smallest gap over all shared points of all agent pairs, and every piece pair below spacing.

    Each conflict is ``(agent_a, piece_a, agent_b, piece_b, gap, x, y)``; a piece index is
    ``2 j`` for the wait at the agent's waypoint j and ``2 j + 1`` for the move from j to j + 1.
    """
    n_agents = start.shape[0] - 1
    out = [(0, 0, 0, 0, 0.0, 0.0, 0.0)]
    out.pop()
    best = _INF
    for a in range(n_agents):
        sa = start[a]
        a_lo, a_hi = _piece_range(sa, start[a + 1])
        for b in range(a + 1, n_agents):
            sb = start[b]
            b_lo, b_hi = _piece_range(sb, start[b + 1])
            for i in range(a_lo, a_hi):
                ax0, ay0, ax1, ay1, at0, at1 = _piece(i, sa, x, y, arrive, depart)
                if i % 2 == 0 and at1 <= at0:
                    continue
                for k in range(b_lo, b_hi):
                    bx0, by0, bx1, by1, bt0, bt1 = _piece(k, sb, x, y, arrive, depart)
                    if k % 2 == 0 and bt1 <= bt0:
                        continue
                    g, px, py = piece_gap(
                        ax0, ay0, ax1, ay1, at0, at1, bx0, by0, bx1, by1, bt0, bt1, ex
                    )
                    best = min(best, g)
                    if g < spacing - EPS_S:
                        out.append((a, i, b, k, g, px, py))
    return best, out


@njit(cache=True, nogil=True)
def route_correlations(
    node: np.ndarray, arrive: np.ndarray, depart: np.ndarray, start: np.ndarray,
    route_pos: np.ndarray, route_s: np.ndarray, route_len: np.ndarray,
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
    n_routes = route_pos.shape[0]
    # shifted sums (shift = first observation) keep the variance exact when values are equal
    cnt = np.zeros(n_routes, np.int64)
    ks = np.zeros(n_routes)
    kt = np.zeros(n_routes)
    ss = np.zeros(n_routes)
    st = np.zeros(n_routes)
    sss = np.zeros(n_routes)
    stt = np.zeros(n_routes)
    sst = np.zeros(n_routes)
    n_agents = start.shape[0] - 1
    for a in range(n_agents):
        for i in range(start[a], start[a + 1] - 1):
            u = node[i]
            v = node[i + 1]
            for r in range(n_routes):
                pu = route_pos[r, u]
                pv = route_pos[r, v]
                if pu < 0 or pv < 0 or abs(pu - pv) != 1:
                    continue
                for obs in range(2):
                    if obs == 0:
                        s_val = route_s[r, pu]
                        t_val = depart[i]
                    else:
                        s_val = route_s[r, pv]
                        t_val = arrive[i + 1]
                    if cnt[r] == 0:
                        ks[r] = s_val
                        kt[r] = t_val
                    ds = s_val - ks[r]
                    dt = t_val - kt[r]
                    cnt[r] += 1
                    ss[r] += ds
                    st[r] += dt
                    sss[r] += ds * ds
                    stt[r] += dt * dt
                    sst[r] += ds * dt
    rho = np.full(n_routes, np.nan)
    num = 0.0
    den = 0.0
    for r in range(n_routes):
        m = cnt[r]
        if m < 2:
            continue
        vs = sss[r] - ss[r] * ss[r] / m
        vt = stt[r] - st[r] * st[r] / m
        # relative thresholds: cancellation leaves ~1e-16 of the raw sums when values coincide
        if vs <= 1e-12 * (sss[r] + 1e-300) or vt <= 1e-12 * (stt[r] + 1e-300):
            continue
        c = sst[r] - ss[r] * st[r] / m
        value = c / math.sqrt(vs * vt)
        value = min(1.0, max(-1.0, value))
        rho[r] = value
        num += route_len[r] * abs(value)
        den += route_len[r]
    if den == 0.0:
        return 1.0, rho
    return num / den, rho
