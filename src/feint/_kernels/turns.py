"""Leg times of the kinematic vehicle (thesis §4.2, §5.2's "dynamic realizability") on plain
arrays: the turn table that :mod:`feint.evaluation.timing` builds once per speed and vehicle by
flying canonical turns with the flight check's own integrator
(:func:`~feint._kernels.flight.pursue`), and its lookup, inlined into the generators' layouts and
run by :func:`time_path` for every other planner.

The state
---------
A leg is flown from the acceptance circle of one waypoint b to that of the next, c. Where the
vehicle enters b's circle it is headed at ``psi`` from the direction of the leg it flew (a → b;
0 after a straight approach). The leg b → c then takes ``L / speed + delta`` seconds and the
vehicle enters c's circle headed at ``psi'`` from b → c, both read from the table at

* ``psi``, clamped to ±``psi_max``, on a uniform grid;
* ``alpha``, the turn the heading needs, the angle from the heading to b → c in (-π, π];
* ``z = l_min / L`` in [0, 1], on a uniform grid (0: a leg long enough for any turn; legs
  shorter than ``l_min`` are read at ``l_min``);

by trilinear interpolation. A leg the vehicle cannot fly (c inside its turning circle: it
orbits) reads :data:`UNREACHABLE`. At a wait a vehicle that holds keeps its state; one that
circles leaves it with the state of the wait's own table (``w``): one table per wait length.

The first leg starts at the source headed at the first waypoint: ``(L - accept) / speed``,
entering its circle straight.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from feint._kernels import flight
from feint._kernels._cache import dependency_sources, drop_stale_cache, source_fingerprint
from feint._kernels.flight import TIE, hold, pursue

#: Δ of a leg the vehicle cannot fly (it orbits the waypoint): far beyond any endurance.
UNREACHABLE = 1e9
#: Columns of a table grid row: psi_max (rad), l_min (m), accept (m), speed (m/s).
_PSI_MAX, _L_MIN, _ACCEPT, _SPEED = range(4)


@njit(cache=True, nogil=True)
def _entered(
    psi: float,
    wait: float,
    phase: float,
    speed: float,
    rate: float,
    accept: float,
    circles: bool,
    dt: float,
) -> tuple[float, float, float, float]:
    """The canonical vehicle after it enters the circle of b (the origin; the leg before it
    along +x) headed at ``psi``, ``phase`` of a step from its edge, and waits ``wait``:
    (x, y, heading, t) with t = 0 at the end of the wait."""
    s = accept + phase * speed * dt
    px = -s * math.cos(psi)
    py = -s * math.sin(psi)
    track = np.empty((1, 3))
    px, py, heading, t, _, track, n, _, _, _ = pursue(
        px, py, psi, 0.0, px, py, 0.0, 0.0, speed, rate, accept, 0.0, 0.0, dt, math.inf,
        True, False, track, 1, 0.0, 0.0, 0,
    )  # fmt: skip
    px, py, heading, t, track, n = hold(
        px, py, heading, 0.0, wait, speed, rate, 0.0, 0.0, circles, dt, False, track, n
    )
    return px, py, heading, t - wait


@njit(cache=True, nogil=True)
def _canonical(
    px: float,
    py: float,
    heading: float,
    theta: float,
    length: float,
    speed: float,
    rate: float,
    accept: float,
    dt: float,
) -> tuple[float, float, float, bool]:
    """The canonical leg from :func:`_entered`'s state to c, at ``length`` from b in the
    direction ``theta``. Returns (Δ, psi', largest cross-track error, reached)."""
    cx = length * math.cos(theta)
    cy = length * math.sin(theta)
    track = np.empty((1, 3))
    # c inside the turning circle is orbited forever: a full circle over the leg is enough
    give_up = (length + 2.0 * math.pi * speed / rate + 4.0 * accept) / speed + 1.0
    px, py, heading, t, ok, track, _, mx, _, _ = pursue(
        px, py, heading, 0.0, 0.0, 0.0, cx, cy, speed, rate, accept, 0.0, 0.0, dt, give_up,
        True, False, track, 1, 0.0, 0.0, 0,
    )  # fmt: skip
    if not ok:
        return UNREACHABLE, 0.0, mx, False
    out = (heading - theta + math.pi) % (2 * math.pi) - math.pi
    return t - length / speed, out, mx, True


@njit(cache=True, nogil=True)
def canonical_table(
    speed: float,
    rate: float,
    accept: float,
    circles: bool,
    waits: np.ndarray,
    psi_max: float,
    l_min: float,
    k_psi: int,
    k_alpha: int,
    k_z: int,
    phases: int,
    dt: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The turn table of one speed and vehicle (module docstring): ``tab[w, i, j, k]`` holds
    (Δ, psi') after the wait ``waits[w]`` at psi_i, alpha_j, z_k, each the mean over
    ``phases`` entries into the circle spread over one step; and per entry the largest
    cross-track error from b → c (m) of the phases."""
    n_w = waits.shape[0]
    tab = np.zeros((n_w, k_psi, k_alpha, k_z, 2))
    dev = np.zeros((n_w, k_psi, k_alpha, k_z))
    bad = np.zeros((k_alpha, k_z), np.bool_)
    for w in range(n_w):
        for i in range(k_psi):
            psi = -psi_max + 2.0 * psi_max * i / (k_psi - 1)
            bad[:] = False
            for f in range(phases):
                px, py, heading, t0 = _entered(
                    psi, waits[w], (f + 0.5) / phases, speed, rate, accept, circles, dt
                )
                for j in range(k_alpha):
                    # the first column just right of a reversal, which turns left (TIE)
                    theta = psi + max(
                        -math.pi + 2.0 * TIE, -math.pi + 2.0 * math.pi * j / (k_alpha - 1)
                    )
                    for k in range(k_z):
                        if bad[j, k]:
                            continue
                        length = l_min * (k_z - 1) / k if k else 1e7
                        d, p, mx, ok = _canonical(
                            px, py, heading, theta, length, speed, rate, accept, dt
                        )
                        if not ok:
                            bad[j, k] = True
                            continue
                        tab[w, i, j, k, 0] += (d + t0) / phases
                        tab[w, i, j, k, 1] += p / phases
                        dev[w, i, j, k] = max(dev[w, i, j, k], mx)
            for j in range(k_alpha):
                for k in range(k_z):
                    if bad[j, k]:
                        tab[w, i, j, k, 0] = UNREACHABLE
    return tab, dev


@njit(cache=True, nogil=True, inline="always")
def turn_leg(
    tab: np.ndarray,
    grid: np.ndarray,
    ti: int,
    w: int,
    psi: float,
    ux: float,
    uy: float,
    dx: float,
    dy: float,
    length: float,
) -> tuple[float, float]:
    """(Δ, psi') of the leg (dx, dy), of ``length`` > 0, flown after the leg of direction
    (ux, uy) (any length > 0), entered at ``psi`` and after wait table ``w`` of timing
    ``ti``: the trilinear lookup of the module docstring in ``tab[ti]`` (the tables of every
    timing, ``(timings, waits, psi, alpha, z, 2)``) with its grid row ``grid[ti]``."""
    k_psi = tab.shape[2]
    k_alpha = tab.shape[3]
    k_z = tab.shape[4]
    psi_max = grid[ti, _PSI_MAX]
    theta = math.atan2(ux * dy - uy * dx, ux * dx + uy * dy)
    alpha = (theta - psi + math.pi) % (2.0 * math.pi) - math.pi
    if alpha < TIE - math.pi:  # a reversal turns left, as the integrator does
        alpha += 2.0 * math.pi
    fi = (min(max(psi, -psi_max), psi_max) + psi_max) / (2.0 * psi_max) * (k_psi - 1)
    fj = (alpha + math.pi) / (2.0 * math.pi) * (k_alpha - 1)
    fk = min(grid[ti, _L_MIN] / length, 1.0) * (k_z - 1)
    i = min(int(fi), k_psi - 2)
    j = min(max(int(fj), 0), k_alpha - 2)
    k = min(int(fk), k_z - 2)
    a = fi - i
    b = min(max(fj - j, 0.0), 1.0)
    c = fk - k
    d_out = 0.0
    p_out = 0.0
    for di in range(2):
        wi = a if di else 1.0 - a
        for dj in range(2):
            wj = wi * (b if dj else 1.0 - b)
            for dk in range(2):
                wk = wj * (c if dk else 1.0 - c)
                if wk > 0.0:
                    d_out += wk * tab[ti, w, i + di, j + dj, k + dk, 0]
                    p_out += wk * tab[ti, w, i + di, j + dj, k + dk, 1]
    return d_out, p_out


@njit(cache=True, nogil=True, inline="always")
def leg_times(
    tab: np.ndarray,
    grid: np.ndarray,
    ti: int,
    w: int,
    first: bool,
    t: float,
    tau: float,
    psi: float,
    ux: float,
    uy: float,
    dx: float,
    dy: float,
    d: float,
    speed: float,
) -> tuple[float, float, float]:
    """One leg of timing ``ti``: the leg (dx, dy) of length ``d`` > 0 after the leg (ux, uy)
    (ignored for the ``first``, from the launch), entered at ``psi`` after wait table ``w``,
    leaving at stated time ``t`` and flown time ``tau``. Returns the stated and flown arrivals
    and the state at the arrival: the stated time never gains on the straight flight at
    ``speed`` (the plan's speed rule), the flown one takes the vehicle's time. Scalars but the
    tables, as the generators' layouts inline it (a call per leg would cost the annealer much
    of its rate with a vehicle); the time-ordered layout, the point masses' hot loop, has none."""
    straight = d / speed
    if first:
        tau += (d - grid[ti, _ACCEPT]) / speed
        psi = 0.0
    else:
        delta, psi = turn_leg(tab, grid, ti, w, psi, ux, uy, dx, dy, d)
        tau += straight + delta
    return max(tau, t + straight), tau, psi


@njit(cache=True, nogil=True)
def time_path(
    x: np.ndarray,
    y: np.ndarray,
    waits: np.ndarray,
    wix: np.ndarray,
    launch: float,
    tab: np.ndarray,
    grid: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The timed waypoints of a path, ``x, y`` (no two consecutive ones equal), held
    ``waits[k]`` at waypoint k (wait table ``wix[k]`` of ``tab``, ``(waits, psi, alpha, z,
    2)``, with its ``grid`` row) and launched at ``launch``: :func:`leg_times` leg by leg.

    Returns (arrive, depart, flown): the stated times and the arrivals the vehicle flies,
    earlier by at most the acceptance radius's share and the corners it cuts.
    """
    n = x.shape[0]
    tabs = tab.reshape((1, *tab.shape))
    grids = grid.reshape((1, grid.shape[0]))
    speed = grid[_SPEED]
    arrive = np.zeros(n)
    depart = np.zeros(n)
    flown = np.zeros(n)
    arrive[0] = launch
    depart[0] = launch + waits[0]
    flown[0] = launch
    tau = depart[0]
    psi = 0.0
    for k in range(1, n):
        dx = x[k] - x[k - 1]
        dy = y[k] - y[k - 1]
        d = math.sqrt(dx * dx + dy * dy)
        ux = x[k - 1] - x[k - 2] if k > 1 else 0.0
        uy = y[k - 1] - y[k - 2] if k > 1 else 0.0
        t, tau, psi = leg_times(
            tabs, grids, 0, wix[k - 1], k == 1, depart[k - 1], tau, psi, ux, uy, dx, dy, d,
            speed,
        )  # fmt: skip
        flown[k] = tau
        arrive[k] = t
        depart[k] = t + waits[k]
        tau += waits[k]
    return arrive, depart, flown


# ---------------------------------------------------------------------------------------------
# The cache

#: The sources this module's compiled code depends on besides its own.
SOURCES = dependency_sources(flight)
_DEPENDENCIES = source_fingerprint(*SOURCES)


@njit(cache=True, nogil=True)
def _built_with() -> int:
    """:data:`_DEPENDENCIES` as it was when the cached code was compiled."""
    return _DEPENDENCIES


drop_stale_cache(globals(), _built_with, _DEPENDENCIES)
