"""Spacing by timing: the launch delays of Model 2.3 (thesis §2.4) inside the generators.

Thesis Fig 2-18 restores temporal spacing ΔT after the exact methods by delaying launches
(Model 2.3, :mod:`feint.planning.spacing`); Algorithm 3.1 (§3.3.2, step 5) instead throws a
candidate away when it breaks ΔT. On a corridor — every agent on the one street — nearly every
candidate breaks it, and a reject-only generator finds no plan at all, while a launch delay of
ΔT would do. :func:`delay_launches` gives a laid-out candidate the launch delays that keep ΔT,
so that a candidate within T_max is never lost to spacing (a launch delay is spent on the
ground: it costs no endurance).

The delays are chosen agent by agent, in index order: agent 0 launches at t = 0, and agent b
at the smallest delay d_b ≥ 0 that keeps ΔT with every agent before it, delays already fixed.
Where pieces of a and b share a point, t_a − t_b ranges over [dmin, dmax] at zero delay of b
(:func:`~feint._kernels.spacing.piece_offsets`, the one geometry of docs/formats.md §2), so ΔT
holds unless d_b lies in the open interval (dmin − ΔT, dmax + ΔT) — the disjunction of Model
2.3 for one conflict. The smallest d_b outside every interval is one sweep over the intervals
sorted by their lower end: a longest-path pass over the delay graph, acyclic in index order.
It is exact for each agent given the earlier ones, not Model 2.3's min–max over all orders;
the exact methods keep their MILP (:func:`feint.planning.spacing.solve.space_plan`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from feint._kernels import spacing as _spacing
from feint._kernels._cache import dependency_sources, drop_stale_cache, source_fingerprint
from feint._kernels.spacing import (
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
    exempt_tuple,
    fill_pieces,
    piece_offsets,
    pieces_ok,
)
from feint.core import tolerances
from feint.core.tolerances import EPS_M


@njit(cache=True, nogil=True, inline="always")
def _smallest_free(lo: np.ndarray, hi: np.ndarray, n: int) -> float:
    """The smallest d ≥ 0 in none of the open intervals (lo[q], hi[q]), q < n."""
    order = np.argsort(lo[:n])
    d = 0.0
    for q in order:
        if lo[q] >= d:
            break  # every later interval starts at or after d too: d is free
        if hi[q] > d:
            d = hi[q]
    return d


@njit(cache=True, nogil=True, inline="always")
def _delay_of(
    pc: np.ndarray,
    pstart: np.ndarray,
    b: int,
    delay: np.ndarray,
    spacing: float,
    exs: tuple[float, ...],
    iv_lo: np.ndarray,
    iv_hi: np.ndarray,
) -> float:
    """Agent b's launch delay given the delays of agents 0..b-1 (module docstring). When the
    interval buffers are too small for b's conflicts, b launches ``spacing`` after the last
    of the earlier agents lands, which keeps ΔT at every shared point."""
    cap = iv_lo.shape[0]
    n = 0
    latest = 0.0
    for a in range(b):
        da = delay[a]
        if pstart[a + 1] > pstart[a]:
            latest = max(latest, pc[pstart[a + 1] - 1, _PT1] + da)
        for k in range(pstart[b], pstart[b + 1]):
            xmin = pc[k, _XMIN] - EPS_M
            xmax = pc[k, _XMAX] + EPS_M
            ymin = pc[k, _YMIN] - EPS_M
            ymax = pc[k, _YMAX] + EPS_M
            for i in range(pstart[a], pstart[a + 1]):
                if (
                    pc[i, _XMIN] > xmax
                    or pc[i, _XMAX] < xmin
                    or pc[i, _YMIN] > ymax
                    or pc[i, _YMAX] < ymin
                ):
                    continue
                dmin, dmax, _, _, _, _ = piece_offsets(
                    pc[i, _PX0], pc[i, _PY0], pc[i, _PX1], pc[i, _PY1],
                    pc[i, _PT0] + da, pc[i, _PT1] + da,
                    pc[k, _PX0], pc[k, _PY0], pc[k, _PX1], pc[k, _PY1], pc[k, _PT0], pc[k, _PT1],
                    exs,
                )  # fmt: skip
                if dmin != dmin or dmax + spacing <= 0.0:
                    continue  # nothing shared, or no delay d >= 0 breaks ΔT there
                if n == cap:
                    return latest + spacing
                iv_lo[n] = dmin - spacing
                iv_hi[n] = dmax + spacing
                n += 1
    return _smallest_free(iv_lo, iv_hi, n)


@njit(cache=True, nogil=True)
def launch_delays(
    pc: np.ndarray,
    pstart: np.ndarray,
    spacing: float,
    exs: tuple[float, ...],
    delay: np.ndarray,
    iv_lo: np.ndarray,
    iv_hi: np.ndarray,
) -> float:
    """Every agent's launch delay (``delay``, one per agent) for pieces laid out at zero delay
    by :func:`~feint._kernels.spacing.fill_pieces`; returns the largest. A call, not inlined:
    the generators need it for few candidates, and inlined its body weighs on their loops."""
    n_agents = pstart.shape[0] - 1
    most = 0.0
    delay[0] = 0.0
    for b in range(1, n_agents):
        delay[b] = _delay_of(pc, pstart, b, delay, spacing, exs, iv_lo, iv_hi)
        most = max(most, delay[b])
    return most


@njit(cache=True, nogil=True, inline="always")
def shift_agents(
    arrive: np.ndarray, depart: np.ndarray, start: np.ndarray, delay: np.ndarray
) -> None:
    """Every waypoint of agent a, its launch too, ``delay[a]`` seconds later."""
    for a in range(start.shape[0] - 1):
        d = delay[a]
        if d == 0.0:
            continue
        for i in range(start[a], start[a + 1]):
            arrive[i] += d
            depart[i] += d


@njit(cache=True, nogil=True)
def delay_launches(
    x: np.ndarray,
    y: np.ndarray,
    arrive: np.ndarray,
    depart: np.ndarray,
    start: np.ndarray,
    spacing: float,
    ex: np.ndarray,
    delay: np.ndarray,
) -> bool:
    """Give a layout whose agents all launch at t = 0 the launch delays that keep ``spacing``
    (module docstring), shifting ``arrive`` and ``depart`` in place; ``delay`` receives them.
    Returns whether any agent was delayed (False: the layout kept ΔT as it was).

    The test first, as :func:`~feint._kernels.spacing.spacing_ok` makes it: most layouts
    need no delay, and the test prunes by time where the delays cannot.
    """
    n_agents = start.shape[0] - 1
    delay[:] = 0.0
    if spacing <= 0.0 or n_agents < 2:
        return False
    pc = np.empty((2 * x.shape[0] + 1, _spacing.PIECE_COLS))
    pstart = np.empty(start.shape[0], np.int64)
    cursor = np.empty(start.shape[0], np.int64)
    fill_pieces(x, y, arrive, depart, start, pc, pstart)
    exs = exempt_tuple(ex)
    if pieces_ok(pc, pstart, cursor, spacing, exs):
        return False
    cap = 4 * x.shape[0] + 16
    most = launch_delays(pc, pstart, spacing, exs, delay, np.empty(cap), np.empty(cap))
    shift_agents(arrive, depart, start, delay)
    return most > 0.0


# ---------------------------------------------------------------------------------------------
# The cache

#: The sources this module's compiled code depends on besides its own.
SOURCES = dependency_sources(_spacing, tolerances)
_DEPENDENCIES = source_fingerprint(*SOURCES)


@njit(cache=True, nogil=True)
def _built_with() -> int:
    """:data:`_DEPENDENCIES` as it was when the cached code was compiled."""
    return _DEPENDENCIES


drop_stale_cache(globals(), _built_with, _DEPENDENCIES)
