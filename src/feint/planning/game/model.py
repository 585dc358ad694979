"""The ambush game of thesis §3.2 as a linear program, and with Assumption 4's threshold as a
mixed-integer one (cvxpy). The models only declare; :mod:`feint.planning.game.equilibrium`
enumerates the strategies and observations and solves them.

Notation (docs/modelling.md, "The game of §3.2"): player one's pure strategies s = (r_s, p_s)
— a reference r_s ∈ R and a flight p_s ⊇ r_s — are mixed by x ≥ 0, Σ x = 1. Player two sees
an observation O with probability P(O | s) and names a route a. The *joint mass*
m_{O,a} = Σ_{s : r_s = a} x_s P(O | s) is the probability that O is seen and a is the
reference; player two's certainty is c_a(O) = m_{O,a} / Σ_b m_{O,b} (Fig 3-5's vector c).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import cvxpy as cp
import numpy as np
import scipy.sparse as sp

#: Slack below the threshold c′ that counts as "below": Assumption 4's strict side needs one,
#: and it sits well above the feasibility tolerances the game is solved with.
THRESHOLD_SLACK = 1e-6


@dataclass(frozen=True, eq=False)
class GameData:
    """The game's plain data.

    Attributes
    ----------
    routes : int
        |R|.
    route : ndarray of int, shape (S,)
        r_s, the reference of each pure strategy of player one.
    likelihood : scipy.sparse.csc_array, shape (n_obs, S)
        P(O | s): each column sums to 1 over the observations O.
    """

    routes: int
    route: np.ndarray
    likelihood: sp.csc_array

    @property
    def strategies(self) -> int:
        return int(self.route.shape[0])

    @property
    def observations(self) -> int:
        return int(self.likelihood.shape[0])

    def columns(self, a: int) -> np.ndarray:
        """The strategies whose reference is route ``a``."""
        return np.flatnonzero(self.route == a)


@dataclass(frozen=True, eq=False)
class GameModel:
    """A declared game: the problem, player one's mixture x, the per-observation success u
    and, with a threshold, the ambush indicators b."""

    problem: cp.Problem
    x: cp.Variable
    u: cp.Variable
    ambush: cp.Variable | None


def joint_mass(d: GameData, x: cp.Variable | np.ndarray, a: int) -> cp.Expression | np.ndarray:
    """m_{·,a}: for every observation O, the probability that O is seen and a is the
    reference."""
    cols = d.columns(a)
    if len(cols) == 0:
        return np.zeros(d.observations)
    out: cp.Expression | np.ndarray = d.likelihood[:, cols] @ x[cols]
    return out


def _total(v: cp.Expression) -> cp.Expression:
    """Σ of a vector expression (cvxpy's ``sum`` is untyped for mypy)."""
    return cast(cp.Expression, np.ones(v.shape[0]) @ v)


def define_mixture(d: GameData) -> cp.Variable:
    """x ≥ 0 over player one's pure strategies (the simplex constraint is the caller's)."""
    return cp.Variable(d.strategies, nonneg=True, name="x")


def define_prior_constraints(
    d: GameData, x: cp.Variable, prior: np.ndarray | None
) -> list[cp.Constraint]:
    """Σ_s x_s = 1, and with a ``prior`` π over R, Σ_{s : r_s = a} x_s = π_a: the reference is
    drawn by the mission with a law player two knows, and player one chooses only the
    flights."""
    cons: list[cp.Constraint] = [_total(x) == 1]
    if prior is not None:
        for a in range(d.routes):
            cols = d.columns(a)
            if len(cols):
                cons.append(_total(x[cols]) == float(prior[a]))
    return cons


def define_game_lp(d: GameData, prior: np.ndarray | None = None) -> GameModel:
    """The equilibrium LP (player two best-responds to each observation):

        min Σ_O u_O   s.t.   u_O ≥ m_{O,a}(x)  ∀ O, a;   Σ_s x_s = 1;   x ≥ 0

    (and the ``prior``'s rows, :func:`define_prior_constraints`). At the optimum
    u_O = max_a m_{O,a}: player two names the most likely route on each O, and Σ_O u_O is his
    probability of naming the reference, the game's value."""
    x = define_mixture(d)
    u = cp.Variable(d.observations, nonneg=True, name="u")
    cons = define_prior_constraints(d, x, prior)
    cons += [u >= joint_mass(d, x, a) for a in range(d.routes) if len(d.columns(a))]
    return GameModel(cp.Problem(cp.Minimize(_total(u)), cons), x, u, None)


def define_threshold_milp(
    d: GameData, threshold: float, prior: np.ndarray | None = None
) -> GameModel:
    """Assumption 4: player two ambushes on O only if max_a c_a(O) ≥ c′ (``threshold``).

    With b_O = 1 where he ambushes (big-M 1: every mass is ≤ 1):

        min Σ_O u_O
        u_O ≥ m_{O,a} − (1 − b_O)                        ∀ O, a   (ambush: he names the max)
        m_{O,a} − c′ Σ_b m_{O,b} ≤ −ε + (1 + ε) b_O      ∀ O, a   (no ambush: max c < c′)
        Σ x = 1,  x ≥ 0,  u ≥ 0,  b ∈ {0, 1}.

    Player one picks which observations stay below the threshold; an observation he leaves
    above it is ambushed on, and the minimisation never sets b_O = 1 where b_O = 0 is allowed.
    ε = :data:`THRESHOLD_SLACK` of probability mass makes "below" strict."""
    x = define_mixture(d)
    u = cp.Variable(d.observations, nonneg=True, name="u")
    b = cp.Variable(d.observations, boolean=True, name="ambush")
    seen = d.likelihood @ x  # Σ_b m_{O,b}
    eps = THRESHOLD_SLACK
    cons = define_prior_constraints(d, x, prior)
    for a in range(d.routes):
        if not len(d.columns(a)):
            continue
        m = joint_mass(d, x, a)
        cons.append(u >= m - (1 - b))
        cons.append(m - threshold * seen <= -eps + (1 + eps) * b)
    return GameModel(cp.Problem(cp.Minimize(_total(u)), cons), x, u, b)


__all__ = [
    "THRESHOLD_SLACK",
    "GameData",
    "GameModel",
    "define_game_lp",
    "define_mixture",
    "define_prior_constraints",
    "define_threshold_milp",
    "joint_mass",
]
