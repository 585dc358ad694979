"""The kinematic vehicle of the flight check (thesis §4.2) on plain arrays: the one integrator
that :func:`feint.evaluation.fly.fly_agent` flies a plan with and that
:mod:`feint.evaluation.timing` flies its canonical turns with, so that the planners' leg times
and the flown ones come from the same kinematics.

A unicycle at the agent's speed, pushed by a constant wind, turns its heading toward the next
waypoint at most at ``rate`` (rad/s; pure-pursuit guidance on the waypoint) and reaches it within
``accept`` metres; at a wait a ``circles`` vehicle (a fixed wing) flies a circle at its turn
rate, any other (a multirotor) holds its position. One step is ``dt`` seconds; a waypoint not
reached within ``patience`` times its straight leg plus a minute is missed. A waypoint straight
behind (within :data:`TIE`) is turned to on the left.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from feint._kernels._cache import drop_stale_cache, source_fingerprint

#: A waypoint this close to straight behind (rad) is reached by turning left: which way the
#: vehicle turns at a reversal is then set by the geometry, not by round-off, and so is
#: known to the planners' turn table (:mod:`feint._kernels.turns`).
TIE = 1e-9


@njit(cache=True, nogil=True)
def _cross_track(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> float:
    """Distance of (px, py) from the line through a and b (from a where they coincide)."""
    dx = bx - ax
    dy = by - ay
    n = math.hypot(dx, dy)
    if n < 1e-12:
        return math.hypot(px - ax, py - ay)
    return abs((px - ax) * dy - (py - ay) * dx) / n


@njit(cache=True, nogil=True)
def _recorded(track: np.ndarray, n: int, t: float, px: float, py: float) -> np.ndarray:
    """``track`` with row ``n`` set to (t, x, y), grown where it has no room for it."""
    if n >= track.shape[0]:
        out = np.empty((2 * track.shape[0] + 16, 3))
        out[:n] = track[:n]
        track = out
    track[n, 0] = t
    track[n, 1] = px
    track[n, 2] = py
    return track


@njit(cache=True, nogil=True, inline="always")
def pursue(
    px: float,
    py: float,
    heading: float,
    t: float,
    ax: float,
    ay: float,
    bx: float,
    by: float,
    speed: float,
    rate: float,
    accept: float,
    wind_x: float,
    wind_y: float,
    dt: float,
    give_up: float,
    settle: bool,
    record: bool,
    track: np.ndarray,
    n: int,
    max_cross: float,
    sum_cross: float,
    steps: int,
) -> tuple[float, float, float, float, bool, np.ndarray, int, float, float, int]:
    """One leg of :func:`fly_waypoints`: from (px, py) at ``heading`` and time ``t`` toward
    waypoint b (the leg from a), step by step, until within ``accept`` of b, or missed once
    ``t`` passes ``give_up``.

    With ``settle`` (no wind), once the heading points at b within round-off the rest of the
    leg is straight and is flown in one jump of the whole steps it takes, without recording:
    the same arrival, for the canonical flights of :mod:`feint.evaluation.timing`.

    Returns (x, y, heading, t, reached, track, rows, max_cross, sum_cross, steps).
    """
    step = rate * dt
    while math.hypot(bx - px, by - py) > accept:
        want = math.atan2(by - py, bx - px)
        turn = (want - heading + math.pi) % (2 * math.pi) - math.pi
        if turn < TIE - math.pi:  # a reversal turns left, whatever the round-off
            turn += 2 * math.pi
        if settle and abs(turn) < 1e-12:
            left = math.hypot(bx - px, by - py) - accept
            jumps = max(math.floor(left / (speed * dt)) - 1, 0)
            if jumps > 0:
                px += speed * math.cos(heading) * dt * jumps
                py += speed * math.sin(heading) * dt * jumps
                t += dt * jumps
                steps += jumps
                continue
        heading += max(-step, min(step, turn))
        px += (speed * math.cos(heading) + wind_x) * dt
        py += (speed * math.sin(heading) + wind_y) * dt
        t += dt
        if record:
            track = _recorded(track, n, t, px, py)
            n += 1
        e = _cross_track(px, py, ax, ay, bx, by)
        max_cross = max(max_cross, e)
        sum_cross += e
        steps += 1
        if t > give_up:
            return px, py, heading, t, False, track, n, max_cross, sum_cross, steps
    return px, py, heading, t, True, track, n, max_cross, sum_cross, steps


@njit(cache=True, nogil=True, inline="always")
def hold(
    px: float,
    py: float,
    heading: float,
    t: float,
    wait: float,
    speed: float,
    rate: float,
    wind_x: float,
    wind_y: float,
    circles: bool,
    dt: float,
    record: bool,
    track: np.ndarray,
    n: int,
) -> tuple[float, float, float, float, np.ndarray, int]:
    """A wait of :func:`fly_waypoints`: ``wait`` seconds from ``t``, in place, or circling at
    the turn rate for a ``circles`` vehicle. Returns (x, y, heading, t, track, rows)."""
    end = t + wait
    while t < end - 1e-12:
        h = min(dt, end - t)
        if circles:  # cannot stop: circle at the turn rate
            heading += rate * h
            px += (speed * math.cos(heading) + wind_x) * h
            py += (speed * math.sin(heading) + wind_y) * h
        t += h
        if record:
            track = _recorded(track, n, t, px, py)
            n += 1
    return px, py, heading, t, track, n


@njit(cache=True, nogil=True)
def fly_waypoints(
    x: np.ndarray,
    y: np.ndarray,
    arrive0: float,
    launch: float,
    waits: np.ndarray,
    speed: float,
    rate: float,
    accept: float,
    wind_x: float,
    wind_y: float,
    circles: bool,
    dt: float,
    patience: float,
    record: bool,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, float, float, int]:
    """Fly the waypoints ``(x[k], y[k])`` from the first, leaving it at ``launch`` headed for
    the second, holding ``waits[k]`` seconds from the flown arrival at each later one.

    Returns
    -------
    (track, arrive, depart, reached, max_cross, sum_cross, steps)
        The track's rows (t, x, y) (only the first one unless ``record``), the flown arrival and
        departure at the waypoints reached (``arrive0`` and ``launch`` at the first), how many
        were reached (all of them, or the index of the one missed), and the largest and summed
        cross-track error (m, from the planned leg) over the ``steps`` moving steps.
    """
    n_wp = x.shape[0]
    arrive = np.zeros(n_wp)
    depart = np.zeros(n_wp)
    track = np.empty((256 if record else 1, 3))
    track[0, 0] = arrive0
    track[0, 1] = x[0]
    track[0, 2] = y[0]
    n = 1
    arrive[0] = arrive0
    depart[0] = launch
    px = x[0]
    py = y[0]
    t = launch
    heading = math.atan2(y[1] - py, x[1] - px) if n_wp > 1 else 0.0
    max_cross = 0.0
    sum_cross = 0.0
    steps = 0
    for k in range(1, n_wp):
        ax, ay, bx, by = x[k - 1], y[k - 1], x[k], y[k]
        give_up = t + patience * math.hypot(bx - ax, by - ay) / speed + 60.0
        px, py, heading, t, ok, track, n, max_cross, sum_cross, steps = pursue(
            px, py, heading, t, ax, ay, bx, by, speed, rate, accept, wind_x, wind_y, dt,
            give_up, False, record, track, n, max_cross, sum_cross, steps,
        )  # fmt: skip
        if not ok:
            return track[:n], arrive, depart, k, max_cross, sum_cross, steps
        arrive[k] = t
        px, py, heading, t, track, n = hold(
            px, py, heading, t, waits[k], speed, rate, wind_x, wind_y, circles, dt, record,
            track, n,
        )  # fmt: skip
        depart[k] = t
    return track[:n], arrive, depart, n_wp, max_cross, sum_cross, steps


# ---------------------------------------------------------------------------------------------
# The cache

#: The sources this module's compiled code depends on besides its own.
SOURCES: tuple[str, ...] = ()
_DEPENDENCIES = source_fingerprint(*SOURCES)


@njit(cache=True, nogil=True)
def _built_with() -> int:
    """:data:`_DEPENDENCIES` as it was when the cached code was compiled."""
    return _DEPENDENCIES


drop_stale_cache(globals(), _built_with, _DEPENDENCIES)
