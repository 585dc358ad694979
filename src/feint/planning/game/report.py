"""The reports of the games of thesis §3.2: :class:`GameResult`, what
:func:`feint.planning.game.equilibrium.solve_game` returns, with its Markdown and JSON
(docs/formats.md §6), and :class:`GameSummary`, the few numbers a report beside the game shows.

Examples
--------
>>> from feint.core.scenario import load_scenario
>>> from feint.planning.game.equilibrium import solve_game
>>> result = solve_game(load_scenario("toy-game"), q=1.0, tmax=4)
>>> round(result.value, 9), result.chance
(0.5, 0.5)
>>> result.mixture_by_route()
{'reference': 0.5, 'deception-1': 0.5}
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from feint.core.errors import FeintError
from feint.core.report import Report
from feint.planning.game.options import TOP, Observe, Order, Prior


@dataclass(frozen=True)
class Response(Report):
    """Player two on one observation: what he saw, its probability P(O), his certainty c over
    R (Fig 3-5), the routes he would name (all of the argmax; empty when the threshold keeps
    him from ambushing) and the mass m_{O,a} of the route he names."""

    observed: tuple[str, ...]
    probability: float
    certainty: tuple[float, ...]
    ambush: tuple[str, ...]
    success: float


@dataclass(frozen=True)
class MixtureEntry(Report):
    """One pure strategy of player one's equilibrium mixture and its probability."""

    route: str
    edges: tuple[str, ...]
    probability: float
    passes: tuple[str, ...] | None = None
    walks: tuple[tuple[str, ...], ...] | None = None
    loiters: tuple[tuple[str, ...], ...] | None = None


@dataclass(frozen=True)
class GameSummary(Report):
    """The few numbers a report beside the game shows (``feint evaluate``): the value, the
    game's options and its size."""

    value: float
    q: float
    observe: str
    prior: str
    tmax: int | None
    strategies: int
    observations: int
    flights_decided: int
    wall_s: float


@dataclass(frozen=True)
class GameResult(Report):
    """The game's solution.

    ``value`` is player two's probability of naming the reference at equilibrium (with a
    threshold: of ambushing on it), ``chance`` = 1/|R|; ``mixture`` player one's equilibrium
    strategy, ``responses`` player two's per observation (most probable first).
    """

    scenario: str
    q: float
    tmax: int | None
    threshold: float | None
    observe: Observe
    order: Order
    prior: Prior
    routes: tuple[str, ...]
    edges: tuple[str, ...]
    value: float
    chance: float
    ambush_probability: float
    strategies: int
    observations: int
    flights_decided: int
    mixture: tuple[MixtureEntry, ...]
    responses: tuple[Response, ...]
    solver: str
    wall_s: float

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-ready data (docs/formats.md §6): the fields and ``format``."""
        return {**super().to_dict(), "format": "feint-game/1"}

    def to_json(self, indent: int | None = 2) -> str:
        """One JSON object (docs/formats.md §6), ending in a newline; ``value`` is the game's
        value."""
        return super().to_json(indent) + "\n"

    def summary(self) -> GameSummary:
        """The value, the options and the size of the game."""
        return GameSummary(
            value=self.value,
            q=self.q,
            observe=self.observe,
            prior=self.prior,
            tmax=self.tmax,
            strategies=self.strategies,
            observations=self.observations,
            flights_decided=self.flights_decided,
            wall_s=self.wall_s,
        )

    def mixture_by_route(self) -> dict[str, float]:
        """Player one's equilibrium probability of each route as the reference."""
        out = dict.fromkeys(self.routes, 0.0)
        for m in self.mixture:
            out[m.route] += m.probability
        return out

    def response_to(self, observed: Sequence[str]) -> Response | None:
        """Player two's response to one observation (edges as ``u-v`` names), None if it
        cannot occur at equilibrium."""
        want = frozenset(observed)
        return next((o for o in self.responses if frozenset(o.observed) == want), None)

    def headline(self) -> str:
        """The game's options in words: q, the flights, what player two sees, the threshold."""
        flights = (
            f"T_max = {self.tmax} edges, travel between them disregarded"
            if self.tmax is not None
            else "walks the agent can fly within its endurance"
            if self.observe == "passes"
            else "flights the fleet can fly within its endurance (Problem 1)"
        )
        seen = {
            "set": "the set of seen edges",
            "ordered": f"the seen passes with their times and directions, {self.order} order",
            "passes": "each pass of the agent's walk with probability q, with its time and "
            "direction",
        }[self.observe]
        out = f"q = {self.q:g}, {flights}; player two sees {seen}"
        if self.threshold is not None:
            out += f", ambushes only where max c ≥ c′ = {self.threshold:g}"
        return out

    def markdown_sections(self, top: int = TOP) -> list[tuple[str, str]]:
        """(title, Markdown): the value and the game's size, player one's mixture, and player
        two's ``top`` most probable observations with his certainty c and response."""
        if isinstance(top, bool) or not isinstance(top, int) or top < 0:
            raise FeintError("top", f"must be an integer >= 0, got {top!r}")
        return [
            (f"{self.scenario}: the game of thesis §3.2", self._facts()),
            ("Player one's mixture", self._mixture_table()),
            (
                f"Player two per observation ({min(top, len(self.responses))} most probable "
                f"of {len(self.responses)})",
                self._responses_table(top),
            ),
        ]

    def to_markdown(self, top: int = TOP) -> str:
        """The result as Markdown: a heading per section of :meth:`markdown_sections`."""
        (title, facts), *rest = self.markdown_sections(top)
        parts = [f"# {title}\n\n{facts}", *(f"## {t}\n\n{body}" for t, body in rest)]
        return "\n\n".join(parts) + "\n"

    def _facts(self) -> str:
        lines = [
            f"- {self.headline()}",
            f"- value: {self.value:.6g} — player two names the reference with this probability "
            f"at equilibrium (chance {self.chance:.4g}, ratio {self.value / self.chance:.4g})",
        ]
        if self.threshold is not None:
            lines.append(f"- player two ambushes with probability {self.ambush_probability:.4g}")
        decided = (
            f", {self.flights_decided} flights decided by Problem 1" if self.flights_decided else ""
        )
        lines.append(
            f"- {self.strategies} pure strategies of player one, {self.observations} "
            f"observations{decided}; {self.solver} in {self.wall_s:.2f} s"
        )
        return "\n".join(lines)

    def _mixture_table(self) -> str:
        ordered = self.observe != "set"
        lines = [
            "| probability | reference | edges flown |" + (" passes |" if ordered else ""),
            "|---|---|---|" + ("---|" if ordered else ""),
        ]
        for m in self.mixture:
            row = f"| {m.probability:.4g} | {m.route} | {' '.join(m.edges)} |"
            if m.passes is not None:
                row += f" {' '.join(m.passes)} |"
            lines.append(row)
        return "\n".join(lines)

    def _responses_table(self, top: int) -> str:
        lines = [
            "| seen | P(O) | " + " | ".join(f"c {n}" for n in self.routes) + " | ambush |",
            "|---|---|" + "---|" * len(self.routes) + "---|",
        ]
        for o in self.responses[:top]:
            seen = " ".join(o.observed) or "nothing"
            cells = " | ".join(f"{c:.4g}" for c in o.certainty)
            lines.append(
                f"| {seen} | {o.probability:.4g} | {cells} | {', '.join(o.ambush) or 'none'} |"
            )
        return "\n".join(lines)


__all__ = ["GameResult", "GameSummary", "MixtureEntry", "Response"]
