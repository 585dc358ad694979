"""A scenario on the generators' arrays: the :class:`Problem` that Algorithm 3.1
(:mod:`feint._kernels.randomized`) and the annealer (:mod:`feint._kernels.deceptive`) read, and
the :class:`Workspace` of one Algorithm 3.1 chunk.

:func:`build_problem` lays a scenario out once per search, over its *local* nodes (those a
candidate can visit), with the catalogue of every element a candidate can hold; the kernels never
write it, so chunks running on several threads share it.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from feint._kernels import correlation
from feint._kernels import spacing as _spacing
from feint._kernels._cache import dependency_sources, drop_stale_cache, source_fingerprint
from feint._kernels.correlation import route_adjacency
from feint._kernels.spacing import PIECE_COLS, exempt_tuple


class Problem(NamedTuple):
    """A scenario and Algorithm 3.1's parameters on arrays: what
    :func:`~feint._kernels.randomized.run_chunk` and :func:`~feint._kernels.deceptive.anneal`
    read.

    Built once per search by :func:`build_problem` and never written by the kernel, so chunks
    running on several threads share it. Nodes are numbered *locally*: only those a candidate
    can visit (the routes', the areas of interest, the agents' launch and recovery sites),
    0..n-1.

    Every element a candidate can hold — an area of interest or a fragment — has an id in a
    catalogue fixed per problem: the areas 0..n_aoi-1, then, for each route r, start edge k
    and length index i, the fragment ``cat_base[r] + k * n_len + i`` (cut at the route's end).
    Element e passes the nodes ``seq[cat_g0[e] .. cat_g1[e]]`` (forward), and agent a's flight
    to its recovery site the node ``seq[seq.shape[0] - N + a]``; ``cat_io[2 o]`` and
    ``cat_io[2 o + 1]``, o = 2 e + f, are its entry and exit nodes flown forward (f = 0) or
    reversed (f = 1), ``cat_len[e]`` its internal length and ``cat_wait[e]`` its loiter.
    Drawing an element then costs one store, and laying it out needs no branch on its kind.
    """

    # the local graph
    dist: np.ndarray  # (n, n) straight-line metres
    xy: np.ndarray  # (n, 2) metres
    exempt: tuple[float, ...]  # every launch and recovery site (spacing.exempt_tuple)
    # the agents and ΔT
    launch: np.ndarray  # (N,) each agent's launch site (local node)
    recovery: np.ndarray  # (N,) each agent's recovery site (local node)
    speed: np.ndarray  # (N,) m/s
    endurance: np.ndarray  # (N,) T_max, s
    allowed: np.ndarray  # (n_cat, N) bool: agent a carries the sensor element e requires
    restricted: bool  # some element is not allowed to some agent (else no test of allowed)
    spacing: float  # ΔT, s
    delay: bool  # ΔT kept by launch delays (:mod:`~feint._kernels.delays`), else by rejection
    # steps 1-2: the routes (0 = the reference when has_reference) and P_r, P_d, p_n
    has_reference: bool
    p_n: float
    route_off: np.ndarray  # (R + 1,) route r's nodes are seq[route_off[r]:route_off[r + 1]]
    n_len: int
    thresholds: np.ndarray  # (2, ≥ 4) int64: row 0 P_r's CDF, row 1 P_d's, times 2^32
    lengths: np.ndarray  # (2, n_len) int64: the fragment lengths, in edges
    # the catalogue
    n_aoi: int
    seq: np.ndarray  # (n_rn + n_aoi + N,) the routes' nodes, the areas', each agent's recovery
    seq_wait: np.ndarray  # per seq index: loiter, s (0 on a route)
    cat_base: np.ndarray  # (R + 1,)
    cat_g0: np.ndarray
    cat_g1: np.ndarray
    cat_io: np.ndarray  # (4 n_cat,) flat: a row length the compiler cannot know costs time
    cat_len: np.ndarray
    cat_wait: np.ndarray
    max_wp: int  # waypoints of a candidate, at most (so of one agent too)
    # step 6: the routes' adjacency (route_adjacency) and lengths L_r
    ptr: np.ndarray
    nb: np.ndarray
    rr: np.ndarray
    su: np.ndarray
    sv: np.ndarray
    route_len: np.ndarray
    # the vehicles' leg times (feint._kernels.turns): agent ag flies turn table turn_of[ag],
    # -1 for a point mass at full speed; the wait at seq index g reads wait table seq_turn_w[g]
    # of a table that has it (a circling vehicle's), else 0
    turn_tab: np.ndarray  # (T, waits, psi, alpha, z, 2)
    turn_grid: np.ndarray  # (T, 4)
    turn_of: np.ndarray  # (N,) int64
    seq_turn_w: np.ndarray  # per seq index, int64
    timed: bool  # some agent flies a turn table (else every agent a point mass)


class Workspace(NamedTuple):
    """The buffers of one :func:`~feint._kernels.randomized.run_chunk` call: one candidate at a
    time, reused.

    Allocated inside ``run_chunk`` (:func:`make_workspace` is inlined), where the compiler sees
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
    # spacing by timing (:func:`~feint._kernels.delays.launch_delays`): each agent's launch
    # delay, and the intervals of delay that would break ΔT
    delay: np.ndarray
    iv_lo: np.ndarray
    iv_hi: np.ndarray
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


def _sequence(
    route_nodes: np.ndarray,
    route_cum: np.ndarray,
    aoi_nodes: np.ndarray,
    aoi_loiter: np.ndarray,
    recovery: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The nodes an element passes, ``seq`` of :class:`Problem`: the routes' nodes (a
    fragment's), one node per area of interest after them, and each agent's recovery site
    last; with, per seq index, its distance along its route (0 for an area) and its loiter (0
    on a route)."""
    n_rn = route_nodes.shape[0]
    n_aoi = aoi_nodes.shape[0]
    n = n_rn + n_aoi + recovery.shape[0]
    seq = np.concatenate([route_nodes, aoi_nodes, recovery.astype(np.int64)])
    seq_cum = np.zeros(n)
    seq_cum[:n_rn] = route_cum
    seq_wait = np.zeros(n)
    seq_wait[n_rn : n_rn + n_aoi] = aoi_loiter
    return seq, seq_cum, seq_wait


def _allowed(
    cat_base: np.ndarray,
    n_aoi: int,
    n_agents: int,
    route_allowed: np.ndarray | None,
    aoi_allowed: np.ndarray | None,
) -> np.ndarray:
    """``allowed`` of :class:`Problem`: per catalogue element, the agents that carry the
    sensor it requires — an area's own, a fragment's its route's."""
    allowed = np.ones((int(cat_base[-1]), n_agents), np.bool_)
    if aoi_allowed is not None:
        allowed[:n_aoi] = aoi_allowed
    if route_allowed is not None:
        for r in range(cat_base.shape[0] - 1):
            allowed[cat_base[r] : cat_base[r + 1]] = route_allowed[r]
    return allowed


def _length_tables(
    reference_lengths: tuple[np.ndarray, np.ndarray],
    deception_lengths: tuple[np.ndarray, np.ndarray],
) -> tuple[np.ndarray, np.ndarray]:
    """P_r and P_d as the kernel draws them: ``(thresholds, lengths)`` of :class:`Problem`.

    A fragment length is drawn by comparing 32 random bits with the CDF scaled to 2^32; row 0
    is the reference's, row 1 the deception routes' (padded: a threshold of 2^32 is never met).
    """
    i64 = np.int64
    (ref_vals, ref_cdf), (dec_vals, dec_cdf) = reference_lengths, deception_lengths
    n_len = max(ref_vals.shape[0], dec_vals.shape[0])
    thresholds = np.full((2, max(n_len - 1, 4)), i64(4294967296))
    thresholds[0, : ref_vals.shape[0] - 1] = np.ceil(ref_cdf[:-1] * 4294967296.0).astype(i64)
    thresholds[1, : dec_vals.shape[0] - 1] = np.ceil(dec_cdf[:-1] * 4294967296.0).astype(i64)
    lengths = np.zeros((2, n_len), i64)
    lengths[0, : ref_vals.shape[0]] = ref_vals
    lengths[1, : dec_vals.shape[0]] = dec_vals
    return thresholds, lengths


def _route_tables(
    route_nodes: np.ndarray, route_off: np.ndarray, route_cum: np.ndarray, n: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eq. 3.1's routes over ``n`` local nodes: each node's position on each route (-1 off it),
    the distance along the route of its k-th node, and its length (``route_pos``, ``route_s``,
    ``route_len`` of :func:`~feint._kernels.correlation.route_correlations`)."""
    n_routes = route_off.shape[0] - 1
    longest = max((int(route_off[r + 1] - route_off[r]) for r in range(n_routes)), default=1)
    route_pos = np.full((n_routes, n), -1, np.int64)
    route_s = np.zeros((n_routes, longest))
    route_len = np.zeros(n_routes)
    for r in range(n_routes):
        lo, hi = int(route_off[r]), int(route_off[r + 1])
        for p in range(hi - lo):  # in order, as route_arrays: a node met twice keeps its last
            route_pos[r, route_nodes[lo + p]] = p
        route_s[r, : hi - lo] = route_cum[lo:hi]
        route_len[r] = route_cum[hi - 1]
    return route_pos, route_s, route_len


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
    launch: np.ndarray,
    recovery: np.ndarray,
    spacing: float,
    exempt: np.ndarray,
    route_allowed: np.ndarray | None = None,
    aoi_allowed: np.ndarray | None = None,
    delay: bool = True,
    turns: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None,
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
    p_n, spacing : float
        Probability of selecting each deception route; ΔT, seconds.
    aoi_nodes, aoi_loiter
        The areas of interest (local nodes) and their loiter times.
    speed, endurance, launch, recovery : (N,) float64, float64, int64, int64
        Per agent: m/s, s, and its launch and recovery site (local nodes).
    exempt : (k, 2) float64
        The coordinates of every launch and recovery site (docs/formats.md §2), k at most
        ``MAX_SITES``.
    route_allowed, aoi_allowed : (R, N), (n_aoi, N) bool, optional
        The agents carrying the sensor each route and area requires (default: all; §5.2).
    delay, turns : bool, (turn_tab, turn_grid, turn_of, aoi_turn_w) or None
        Keep ΔT by launch delays (:mod:`~feint._kernels.delays`), else by rejection (step 5);
        the vehicles' leg times (:func:`_turn_fields`; none: every agent a point mass).
    """
    i64, f64 = np.int64, np.float64
    route_nodes = np.ascontiguousarray(route_nodes, i64)
    route_off = np.ascontiguousarray(route_off, i64)
    route_cum = np.ascontiguousarray(route_cum, f64)
    aoi_nodes = np.ascontiguousarray(aoi_nodes, i64)
    n_routes = route_off.shape[0] - 1
    n_rn = route_nodes.shape[0]
    n_aoi = aoi_nodes.shape[0]
    n_agents = speed.shape[0]
    seq, seq_cum, seq_wait = _sequence(route_nodes, route_cum, aoi_nodes, aoi_loiter, recovery)
    thresholds, lengths = _length_tables(reference_lengths, deception_lengths)
    n_len = lengths.shape[1]
    cat = _catalogue(route_off, lengths, has_reference, seq, seq_cum, seq_wait, n_aoi)
    allowed = _allowed(cat[0], n_aoi, n_agents, route_allowed, aoi_allowed)
    max_elems = n_rn - n_routes + n_aoi + 1
    route_pos, route_s, route_len = _route_tables(route_nodes, route_off, route_cum, xy.shape[0])
    adjacency = route_adjacency(route_pos, route_s)
    tf = _turn_fields(turns, n_agents, seq.shape[0], n_rn)
    return Problem(
        dist=np.ascontiguousarray(dist, f64),
        xy=np.ascontiguousarray(xy, f64),
        exempt=tuple(float(v) for v in exempt_tuple(np.ascontiguousarray(exempt, f64))),
        launch=np.ascontiguousarray(launch, i64),
        recovery=np.ascontiguousarray(recovery, i64),
        allowed=allowed,
        restricted=not bool(allowed.all()),
        speed=np.ascontiguousarray(speed, f64),
        endurance=np.ascontiguousarray(endurance, f64),
        spacing=float(spacing),
        delay=bool(delay),
        has_reference=bool(has_reference),
        p_n=float(p_n),
        route_off=route_off,
        n_len=int(n_len),
        thresholds=thresholds,
        lengths=lengths,
        n_aoi=int(n_aoi),
        seq=seq,
        seq_wait=seq_wait,
        **dict(zip(CAT_FIELDS, cat, strict=True)),
        max_wp=int(n_rn + 2 * max_elems + 2 * n_agents + 2),
        **dict(zip(ADJACENCY_FIELDS, adjacency, strict=True)),
        route_len=route_len,
        **dict(zip(TURN_FIELDS, tf, strict=True)),
        timed=bool((tf[2] >= 0).any()),
    )


#: The catalogue fields of :class:`Problem`, in :func:`_catalogue`'s order.
CAT_FIELDS = ("cat_base", "cat_g0", "cat_g1", "cat_io", "cat_len", "cat_wait")
#: The route-adjacency fields of :class:`Problem`, in
#: :func:`~feint._kernels.correlation.route_adjacency`'s order.
ADJACENCY_FIELDS = ("ptr", "nb", "rr", "su", "sv")
#: The leg-time fields of :class:`Problem`, in :func:`_turn_fields`'s order.
TURN_FIELDS = ("turn_tab", "turn_grid", "turn_of", "seq_turn_w")


def _turn_fields(
    turns: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None,
    n_agents: int,
    n_seq: int,
    n_rn: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The leg-time fields of :class:`Problem` from ``turns`` = (the vehicles' turn tables
    and grid rows of :mod:`feint._kernels.turns`, each agent's table, -1 for a point mass, and
    each area's wait table), or, without it, every agent a point mass (a dummy table); each
    area's wait table goes to its seq index."""
    if turns is None:
        turn_tab, turn_grid = np.zeros((1, 1, 2, 2, 2, 2)), np.zeros((1, 4))
        turn_of = np.full(n_agents, -1, np.int64)
        aoi_turn_w = np.zeros(0, np.int64)
    else:
        turn_tab, turn_grid, turn_of, aoi_turn_w = turns
    seq_turn_w = np.zeros(n_seq, np.int64)
    seq_turn_w[n_rn : n_rn + aoi_turn_w.shape[0]] = aoi_turn_w
    return (
        np.ascontiguousarray(turn_tab, np.float64),
        np.ascontiguousarray(turn_grid, np.float64),
        np.ascontiguousarray(turn_of, np.int64),
        seq_turn_w,
    )


@njit(cache=True, nogil=True, inline="always")
def make_workspace(pb: Problem) -> Workspace:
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
        delay=np.zeros(n_agents),
        iv_lo=np.zeros(4 * n_w + 16),
        iv_hi=np.zeros(4 * n_w + 16),
        obs_s=np.zeros((n_routes, 2 * max_wp)),
        obs_t=np.zeros((n_routes, 2 * max_wp)),
        cnt=np.zeros(n_routes, np.int64),
        rho=np.zeros(n_routes),
    )


# ---------------------------------------------------------------------------------------------
# The cache

#: The sources this module's compiled code depends on besides its own.
SOURCES = dependency_sources(correlation, _spacing)
_DEPENDENCIES = source_fingerprint(*SOURCES)


@njit(cache=True, nogil=True)
def _built_with() -> int:
    """:data:`_DEPENDENCIES` as it was when the cached code was compiled."""
    return _DEPENDENCIES


drop_stale_cache(globals(), _built_with, _DEPENDENCIES)
