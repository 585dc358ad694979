"""The options of the game of thesis §3.2 (:func:`feint.planning.game.equilibrium.solve_game`):
one frozen dataclass that holds their defaults and help (field metadata, as
:mod:`feint.core.params` does), and checks its values on construction.
``feint game``'s options are generated from it.

This module imports no solver, so the command line reads it without loading cvxpy.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Literal

from feint.core.errors import FeintError
from feint.core.params import check_q

Observe = Literal["set", "ordered", "passes", "auto"]
Order = Literal["any", "sequential"]
Prior = Literal["free", "uniform"]
OBSERVE: tuple[Observe, ...] = ("set", "ordered", "passes", "auto")
ORDER: tuple[Order, ...] = ("any", "sequential")
PRIOR: tuple[Prior, ...] = ("free", "uniform")

#: The Markdown report lists this many of player two's most probable observations.
TOP = 20


@dataclass(frozen=True)
class GameOptions:
    """What game to solve (the parameters of :func:`~feint.planning.game.equilibrium.
    solve_game`); bad values raise :class:`~feint.core.errors.FeintError` naming the field.

    Examples
    --------
    >>> GameOptions(q=0.5, tmax=3).observe
    'set'
    >>> GameOptions(observe="ordered")
    Traceback (most recent call last):
    ...
    feint.core.errors.FeintError: observe: ordered observations need tmax: a pass's time is \
its index when travel between edges is disregarded
    """

    q: float = field(
        default=1.0,
        metadata={"help": "Detection probability q of each flown edge (Assumption 2), in (0, 1]."},
    )
    tmax: int | None = field(
        default=None,
        metadata={
            "help": "T_max in edges, travel between them disregarded (default: the fleet's "
            "endurance, each flight decided by Problem 1)."
        },
    )
    threshold: float | None = field(
        default=None,
        metadata={
            "help": "Assumption 4's c′ in [0, 1]: player two ambushes only where max c ≥ c′."
        },
    )
    observe: Observe = field(
        default="set",
        metadata={
            "help": "What player two sees: the seen edges; with tmax also their times and "
            "directions (ordered); each pass of one agent's walk with its time (passes, as feint "
            "evaluate); auto: passes where they can be enumerated, else set.",
            "choices": OBSERVE,
        },
    )
    order: Order = field(
        default="any",
        metadata={
            "help": "With observe ordered: any order and orientation, or Game Four's sequential "
            "one.",
            "choices": ORDER,
        },
    )
    prior: Prior = field(
        default="free",
        metadata={
            "help": "free: player one also picks the reference; uniform: the mission draws it "
            "uniformly from R and player one picks only the flights.",
            "choices": PRIOR,
        },
    )
    time_limit: float | None = field(
        default=None,
        metadata={"help": "Seconds for the whole solve (walks, Problem 1's flights, the program)."},
    )

    def __post_init__(self) -> None:
        object.__setattr__(self, "q", check_q(self.q, "q"))
        tmax, threshold = self.tmax, self.threshold
        if tmax is not None and (isinstance(tmax, bool) or not isinstance(tmax, int) or tmax < 1):
            raise FeintError("tmax", f"must be an integer >= 1 (edges), got {tmax!r}")
        if threshold is not None and (
            isinstance(threshold, bool)
            or not isinstance(threshold, (int, float))
            or not 0.0 <= threshold <= 1.0
        ):
            raise FeintError("threshold", f"must be in [0, 1], got {threshold!r}")
        if threshold is not None:
            object.__setattr__(self, "threshold", float(threshold))
        for f in dataclasses.fields(self):
            choices = f.metadata.get("choices")
            value = getattr(self, f.name)
            if choices is not None and value not in choices:
                raise FeintError(f.name, f"must be one of {', '.join(choices)}, got {value!r}")
        self._check_combination()
        if self.time_limit is not None and not self.time_limit > 0:
            raise FeintError("time_limit", f"must be > 0, got {self.time_limit!r}")

    def _check_combination(self) -> None:
        if self.order != "any" and self.observe != "ordered":
            raise FeintError("order", "orders matter only with observe 'ordered'")
        if self.observe == "passes" and self.tmax is not None:
            raise FeintError("observe", "passes are timed on the scenario's own walks: drop tmax")
        if self.observe == "ordered" and self.tmax is None:
            raise FeintError(
                "observe",
                "ordered observations need tmax: a pass's time is its index when "
                "travel between edges is disregarded",
            )


__all__ = ["OBSERVE", "ORDER", "PRIOR", "TOP", "GameOptions", "Observe", "Order", "Prior"]
