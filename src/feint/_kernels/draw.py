"""Steps 1–4 of Algorithm 3.1 (thesis §3.3.2): draw a candidate's elements, give them to the
agents, order them and test each agent's airborne time against its endurance.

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

Every function here is inlined into :func:`~feint._kernels.randomized.run_chunk`, on the
borrowed :class:`~feint._kernels.problem.Problem` and
:class:`~feint._kernels.problem.Workspace` it hands them.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from feint._kernels import problem, stream
from feint._kernels._cache import dependency_sources, drop_stale_cache, source_fingerprint
from feint._kernels.problem import Problem, Workspace
from feint._kernels.stream import _LOW32, _U64, Rng, below32, popcount64, step, unit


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
    ``ws.e_flip``). The airborne distance adds up straight E2 flights from the agent's launch
    site to the first element, between elements and from the last one to its recovery site,
    the fragments' street edges and the loiters (scaled by speed), and the candidate is dropped
    as soon as an agent is over its endurance, or holds an element whose sensor it does not
    carry (``pb.allowed``, thesis §5.2's mixed fleet), before the next agent's draws. Returns
    whether every agent is within endurance and carries what its elements need, and the
    generator's state.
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
    allowed = pb.allowed
    restricted = pb.restricted
    ok = True
    for ag in range(speed.shape[0]):
        pos = pb.launch[ag]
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
            if restricted and not allowed[e, ag]:
                return False, (s0, s1, s2, s3)
            o = 2 * e + f
            d_acc += dist[pos, cat_io[2 * o]] + cat_len[e] + cat_wait[e] * sp
            pos = cat_io[2 * o + 1]
            if d_acc > limit:
                break
        # stricter than the checker by its 1e-6 s slack
        if d_acc > limit or (d_acc + dist[pos, pb.recovery[ag]]) / sp > endurance[ag]:
            ok = False
            break
    return ok, (s0, s1, s2, s3)


# ---------------------------------------------------------------------------------------------
# The cache

#: The sources this module's compiled code depends on besides its own.
SOURCES = dependency_sources(problem, stream)
_DEPENDENCIES = source_fingerprint(*SOURCES)


@njit(cache=True, nogil=True)
def _built_with() -> int:
    """:data:`_DEPENDENCIES` as it was when the cached code was compiled."""
    return _DEPENDENCIES


drop_stale_cache(globals(), _built_with, _DEPENDENCIES)
