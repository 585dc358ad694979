"""The ``game`` planning method (:data:`feint.planning.methods.METHODS`): a plan drawn from player
one's equilibrium mixture of the exact game of thesis §3.2
(:func:`feint.planning.game.equilibrium.solve_game`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from feint.core import clock
from feint.core.graph import EnvironmentGraph
from feint.core.params import GameParams
from feint.core.plan import Plan
from feint.core.result import SolveResult, Termination
from feint.core.scenario import Scenario
from feint.planning.exact.walks import Routes, routes_to_plan
from feint.planning.finish import SpacedStats, finish
from feint.planning.game.equilibrium import solve_game
from feint.planning.game.errors import GameUnsolved
from feint.planning.game.report import GameResult


@dataclass
class GameStats(SpacedStats):
    """The ``game`` method's record: the game's value, its size, and the drawn flight's
    probability given the scenario's reference."""

    HEADLINE: ClassVar[tuple[str, ...]] = ("observe", "strategies", "flights")

    value: float | None = None
    q: float | None = None
    observe: str | None = None
    strategies: int | None = None
    flights: int | None = None
    drawn_edges: list[str] | None = None
    drawn_probability: float | None = None


def _draw(
    scenario: Scenario, game: GameResult, seed: int, graph: EnvironmentGraph, stats: GameStats
) -> Plan:
    """One strategy of the reference drawn with its probability given the reference,
    x(r, p) / Σ_p' x(r, p'), from ``seed``, as a plan of its walks (every agent launched at
    t = 0); ``stats`` records the draw."""
    mine = [m for m in game.mixture if m.route == game.routes[0] and m.walks is not None]
    weights = np.array([m.probability for m in mine])
    rng = np.random.default_rng(seed)
    pick = mine[int(rng.choice(len(mine), p=weights / weights.sum()))]
    stats.drawn_edges = list(pick.edges)
    stats.drawn_probability = float(pick.probability / weights.sum())
    assert pick.walks is not None and pick.loiters is not None
    idx = graph.index
    routes = Routes.connected(
        [[idx[v] for v in w] for w in pick.walks], [[idx[v] for v in lo] for lo in pick.loiters]
    )
    return routes_to_plan(scenario, graph, routes, "game", objective="time")


def solve(scenario: Scenario, params: GameParams, graph: EnvironmentGraph) -> SolveResult:
    """Player one's equilibrium mixed strategy, played. The game is solved with the reference
    drawn uniformly from R (``prior="uniform"``, the law ``feint evaluate`` assumes; on a game
    symmetric in the routes it is the thesis's game) — the game of passes with times
    (``observe`` ``passes``, one agent: what evaluate's observers see) or of seen edge sets
    (``set``, any fleet; ``auto`` picks passes where they can be enumerated) — then one strategy
    is drawn with its probability given the scenario's reference, x(r, p) / Σ_p' x(r, p'), from
    the seed, and flown as its walk (passes) or as Problem 1 flew the flight (set); the plan is
    spaced and checked as every method's is.

    A game without a strategy for player one is :attr:`Status.INFEASIBLE` (exit 4), one not
    solved within ``time_limit`` :attr:`Status.NOT_FOUND` (exit 3). Refused (``scenario``,
    exit 2) where the game cannot be enumerated, as ``exhaustive`` is."""
    t0 = clock.now()
    try:
        game = solve_game(
            scenario,
            q=params.q,
            observe=params.observe,
            prior="uniform",
            time_limit=params.time_limit,
            graph=graph,
        )
    except GameUnsolved as exc:
        return SolveResult(
            "game",
            exc.status,
            exc.termination,
            wall_s=clock.now() - t0,
            stats=GameStats(objective_kind="time", q=params.q),
            message=f"the game has no answer: {exc.detail}",
        )
    stats = GameStats(
        objective_kind="time",
        value=game.value,
        q=game.q,
        observe=game.observe,
        strategies=game.strategies,
        flights=game.flights_decided,
    )
    plan = _draw(scenario, game, params.seed, graph, stats)
    left = None if params.time_limit is None else max(0.05, params.time_limit - (clock.now() - t0))
    return finish(
        scenario,
        plan,
        graph,
        method="game",
        termination=Termination.COMPLETED,
        stats=stats,
        objective="time",
        model_objective=None,
        bound=None,
        gap_limit=0.0,
        proven=False,
        time_limit=left,
        started=t0,
    )


__all__ = ["GameStats", "solve"]
