"""How an exact run spends its ``time_limit``: the routing solve (with the warm start and
``sum_bound``'s phase) gets all but :data:`SPACING_SHARE` of it and the spacing step (Model
2.3) the rest, so that the whole run ends within the limit."""

from __future__ import annotations

import math

from feint.core import clock

#: Share of a method's ``time_limit`` kept for the spacing step after the routing.
SPACING_SHARE = 0.1
#: Share of the routing time left after the set-up that the root cut loop may take, so that
#: the MIP keeps time to find a plan.
LP_SHARE = 0.5


def deadlines(t0: float, time_limit: float | None) -> tuple[float, float]:
    """(routing deadline, end of the run) of a run started at ``t0``; ``inf`` without limit."""
    if time_limit is None:
        return math.inf, math.inf
    return t0 + (1.0 - SPACING_SHARE) * time_limit, t0 + time_limit


def remaining(deadline: float) -> float | None:
    """Seconds left until ``deadline`` (at least 0.05), or None without a deadline."""
    return None if math.isinf(deadline) else max(0.05, deadline - clock.now())
