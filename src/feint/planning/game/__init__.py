"""The two-player game behind the mixed strategies (thesis §3.2): the routes and their edges
(``routes``), player one's flights and walks (``flights``, ``walks``), what player two sees
(``observe``), the LPs (``model``), the equilibrium (``equilibrium``: :func:`solve_game`), its
reports (``report``), the outcomes without an answer (``errors``), and the ``game`` planning
method (``solve``).

:func:`solve_game` and its report types are importable from here, each loaded when first used
(the solver loads cvxpy):

>>> from feint.planning.game import solve_game
>>> from feint.core.scenario import load_scenario
>>> round(solve_game(load_scenario("toy-game"), q=0.5, tmax=3).value, 9)
0.6875
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from feint.core.lazy import lazy_exports

#: public name → the module that defines it
_EXPORTS: dict[str, str] = {
    "solve_game": "feint.planning.game.equilibrium",
    "GameResult": "feint.planning.game.report",
    "GameSummary": "feint.planning.game.report",
    "MixtureEntry": "feint.planning.game.report",
    "Response": "feint.planning.game.report",
    "GameTimeLimit": "feint.planning.game.errors",
    "GameTooLarge": "feint.planning.game.errors",
    "GameUnsolved": "feint.planning.game.errors",
    "InfeasibleGame": "feint.planning.game.errors",
}

if TYPE_CHECKING:
    from feint.planning.game.equilibrium import solve_game
    from feint.planning.game.errors import (
        GameTimeLimit,
        GameTooLarge,
        GameUnsolved,
        InfeasibleGame,
    )
    from feint.planning.game.report import GameResult, GameSummary, MixtureEntry, Response


__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)


__all__ = [
    "GameResult",
    "GameSummary",
    "GameTimeLimit",
    "GameTooLarge",
    "GameUnsolved",
    "InfeasibleGame",
    "MixtureEntry",
    "Response",
    "solve_game",
]
