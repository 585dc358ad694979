"""The games of thesis §3.2 for users: :func:`solve_game` and its reports.

The solver is :mod:`feint.planning.game.solve` (the program is :mod:`feint.planning.game.model`);
this module is what the command line ``feint game`` and a notebook call.

Examples
--------
>>> from feint.core.scenario import load_scenario
>>> result = solve_game(load_scenario("toy-game"), q=1.0, tmax=4)
>>> round(result.value, 9), result.chance
(0.5, 0.5)
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

from feint.evaluation.compare import markdown_cell
from feint.planning.game.solve import (
    MAX_ENTRIES,
    OBSERVE,
    ORDER,
    GameResult,
    GameTimeLimit,
    GameTooLarge,
    InfeasibleGame,
    MixtureEntry,
    Response,
    game_size,
    route_set,
    solve_game,
)


def _header(r: GameResult) -> str:
    flights = (
        f"T_max = {r.tmax} edges, travel between them disregarded"
        if r.tmax is not None
        else "walks the agent can fly within its endurance"
        if r.observe == "passes"
        else "flights the fleet can fly within its endurance (Problem 1)"
    )
    seen = {
        "set": "the set of seen edges",
        "ordered": f"the seen passes with their times and directions, {r.order} order",
        "passes": "each pass of the agent's walk with probability q, with its time and direction",
    }[r.observe]
    out = f"q = {r.q:g}, {flights}; player two sees {seen}"
    if r.threshold is not None:
        out += f", ambushes only where max c ≥ c′ = {r.threshold:g}"
    return out


def to_markdown(r: GameResult, top: int = 20) -> str:
    """The result as Markdown: the value, player one's mixture and player two's ``top`` most
    probable observations with his certainty c and response."""
    ordered = r.observe != "set"
    lines = [
        f"# {r.scenario}: the game of thesis §3.2",
        "",
        f"- {_header(r)}",
        f"- value: {r.value:.6g} — player two names the reference with this probability at "
        f"equilibrium (chance {r.chance:.4g}, ratio {r.value / r.chance:.4g})",
    ]
    if r.threshold is not None:
        lines.append(f"- player two ambushes with probability {r.ambush_probability:.4g}")
    lines += [
        f"- {r.strategies} pure strategies of player one, {r.observations} observations"
        + (f", {r.flights_decided} flights decided by Problem 1" if r.flights_decided else "")
        + f"; {r.solver} in {r.wall_s:.2f} s",
        "",
        "## Player one's mixture",
        "",
        "| probability | reference | edges flown |" + (" passes |" if ordered else ""),
        "|---|---|---|" + ("---|" if ordered else ""),
    ]
    for m in r.mixture:
        row = f"| {m.probability:.4g} | {m.route} | {' '.join(m.edges)} |"
        if m.passes is not None:
            row += f" {' '.join(m.passes)} |"
        lines.append(row)
    shown = r.responses[:top]
    lines += [
        "",
        f"## Player two per observation ({len(shown)} most probable of {len(r.responses)})",
        "",
        "| seen | P(O) | " + " | ".join(f"c {n}" for n in r.routes) + " | ambush |",
        "|---|---|" + "---|" * len(r.routes) + "---|",
    ]
    for o in shown:
        seen = " ".join(o.observed) or "nothing"
        cells = " | ".join(markdown_cell(c) for c in o.certainty)
        lines.append(
            f"| {seen} | {o.probability:.4g} | {cells} | {', '.join(o.ambush) or 'none'} |"
        )
    return "\n".join(lines) + "\n"


def to_json(r: GameResult) -> str:
    """The result as one JSON object (docs/formats.md §6); ``value`` is the game's value."""
    return json.dumps(r.to_dict(), indent=2) + "\n"


def game_summary(r: GameResult) -> dict[str, Any]:
    """The few numbers a report beside the game shows (``feint evaluate``)."""
    return {
        "value": r.value,
        "q": r.q,
        "observe": r.observe,
        "prior": r.prior,
        "tmax": r.tmax,
        "strategies": r.strategies,
        "observations": r.observations,
        "flights_decided": r.flights_decided,
    }


def mixture_by_route(r: GameResult) -> dict[str, float]:
    """Player one's equilibrium probability of each route as the reference."""
    out = dict.fromkeys(r.routes, 0.0)
    for m in r.mixture:
        out[m.route] += m.probability
    return out


def responses_of(r: GameResult, observed: Sequence[str]) -> Response | None:
    """Player two's response to one observation (edges as ``u-v`` names), None if it cannot
    occur at equilibrium."""
    want = frozenset(observed)
    return next((o for o in r.responses if frozenset(o.observed) == want), None)


__all__ = [
    "MAX_ENTRIES",
    "OBSERVE",
    "ORDER",
    "GameResult",
    "GameTimeLimit",
    "GameTooLarge",
    "InfeasibleGame",
    "MixtureEntry",
    "Response",
    "game_size",
    "game_summary",
    "mixture_by_route",
    "responses_of",
    "route_set",
    "solve_game",
    "to_json",
    "to_markdown",
]
