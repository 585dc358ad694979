"""Eq. 3.1 on plain arrays: the observations of docs/formats.md §3 and the correlation score.

The *only* implementation of the score in feint: :mod:`feint.evaluation.metrics` calls
:func:`route_correlations` on a plan converted to arrays, :mod:`feint.evaluation.observers`
reads :func:`route_observations` and :func:`observed_rho`, and the generators inline
:func:`correlate` into their hot loops on buffers they own, so a candidate's score is the
metric of its plan. A move between consecutive waypoints is observed on a route when the two are
consecutive nodes of it (:func:`route_adjacency`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from feint._kernels._cache import dependency_sources, drop_stale_cache, source_fingerprint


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
SOURCES = dependency_sources()
_DEPENDENCIES = source_fingerprint(*SOURCES)


@njit(cache=True, nogil=True)
def _built_with() -> int:
    """:data:`_DEPENDENCIES` as it was when the cached code was compiled."""
    return _DEPENDENCIES


drop_stale_cache(globals(), _built_with, _DEPENDENCIES)
