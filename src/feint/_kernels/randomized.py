"""Numba kernel of Algorithm 3.1 (thesis §3.3.2): generate, test and score candidate plans.

It inlines the random generator, the spacing test and the eq. 3.1 score of
:mod:`feint._kernels.kernels` — the one implementation of each, which the checker uses too —
and drops its own numba cache when that module's or :mod:`feint.core.tolerances`' source differs
from the one it was compiled with (:mod:`feint._kernels._cache`).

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
     t = 0 from the source) and run the spacing test of docs/formats.md §2, either in time order,
     piece by piece (:func:`spaced_in_time_order`, 5a), or on the whole layout
     (:func:`spaced_whole`, 5b: :func:`~feint._kernels.kernels.fill_pieces` and
     :func:`~feint._kernels.kernels.pieces_ok`, the body of
     :func:`~feint._kernels.kernels.spacing_ok`) — the same verdicts;
6.   only for fully feasible candidates: the eq. 3.1 score (:func:`score_candidate`, i.e.
     :func:`~feint._kernels.kernels.correlate`, the body of
     :func:`~feint._kernels.kernels.route_correlations`); keep the lowest.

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
held), on which numba's counting is a no-op the compiler removes: the hot loop counts no
references at all. Helpers called more often than once per candidate take scalars, as
:func:`~feint._kernels.kernels.piece_gap` does, or borrowed arrays.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple, TypeVar, cast

import numpy as np
from numba import njit, types
from numba.extending import intrinsic

from feint._kernels import kernels
from feint._kernels._cache import drop_stale_cache, source_fingerprint
from feint._kernels.kernels import (
    _INF,
    _LOW32,
    _PT0,
    _PT1,
    _PX0,
    _PX1,
    _PY0,
    _PY1,
    _U64,
    _XMAX,
    _XMIN,
    _YMAX,
    _YMIN,
    PIECE_COLS,
    _store_piece,
    _waypoint_piece,
    below32,
    correlate,
    fill_pieces,
    piece_gap,
    pieces_ok,
    popcount64,
    route_adjacency,
    seed_state,
    step,
    unit,
)
from feint.core import tolerances
from feint.core.tolerances import EPS_M, EPS_S

#: Share of the candidates meeting T_max that also meet ΔT below which :func:`run_chunk` lays
#: a candidate out in time order, testing spacing piece by piece (cheaper when most fail ΔT).
INTERLEAVE_BELOW = 0.35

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
    exempt: tuple[float, float, float, float]  # source x, y, target x, y (docs/formats.md §2)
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
    max_wp: int  # waypoints of a candidate, at most (so of one agent too)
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
        Source and target coordinates (docs/formats.md §2).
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
        for p in range(hi - lo):  # in order, as route_arrays: a node met twice keeps its last
            route_pos[r, route_nodes[lo + p]] = p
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
    """Step 5a of Algorithm 3.1 (thesis §3.3.2, the ΔT test), for when most candidates fail
    it: the timed waypoints (every agent launching at t = 0 from the source) laid out in time
    order, each piece tested as soon as it is final.

    The agent furthest behind lays out its next element, and every piece (docs/formats.md §2) is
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
    agent after the other, then the spacing test of docs/formats.md §2 on the whole candidate
    (:func:`fill_pieces` and :func:`pieces_ok`, the body of
    :func:`~feint._kernels.kernels.spacing_ok`).

    A loop of its own, lighter than :func:`spaced_in_time_order`'s without its tests. The same
    verdicts as it. Returns (no conflict, number of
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
    the body of :func:`~feint._kernels.kernels.route_correlations`)."""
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
    at least ``pb.max_wp``; start: N + 1) when its score is below ``copy_below``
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
# The cache

#: The sources this module's compiled code depends on besides its own.
_DEPENDENCIES = source_fingerprint(kernels.__file__, tolerances.__file__)


@njit(cache=True, nogil=True)
def _built_with() -> int:
    """:data:`_DEPENDENCIES` as it was when the cached code was compiled."""
    return _DEPENDENCIES


drop_stale_cache(globals(), _built_with, _DEPENDENCIES)
