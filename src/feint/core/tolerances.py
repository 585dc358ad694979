"""The numerical tolerances of feint, and the one size its kernels are compiled for, in one
plain-Python module.

The numba kernels (:mod:`feint._kernels`) read them as global constants, which numba
freezes into the compiled code, and the checker and the spacing step use the same values, so a
plan the planner accepts is a plan the checker accepts.
"""

from __future__ import annotations

#: Geometric tolerance in metres: points closer than this are the same point.
EPS_M = 1e-6
#: Temporal tolerance in seconds for every comparison of times.
EPS_S = 1e-6
#: Waypoint coordinates may differ from their node's by this much (metres, JSON round-off).
POSITION_TOL_M = 1e-3
#: Launch and recovery nodes a scenario may have, at most: the points exempt from the spacing
#: rule (docs/formats.md §2), which the spacing kernels take as one tuple of this many (x, y)
#: pairs (a tuple, not an array: numba reference-counts every array passed in the hot loop).
MAX_SITES = 8
