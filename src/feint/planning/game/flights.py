"""Player one's pure strategies (thesis §3.2): a reference r ∈ R and a flight p ⊇ r, decided by
counting edges (``tmax``) or by the scenario's fleet within its endurance (Problem 1, Model 2.2),
with their orders and orientations when observations are ordered, or the agent's walks in the
game of passes (:mod:`feint.planning.game.walks`)."""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Iterator
from dataclasses import dataclass

from feint.core import clock
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.result import Termination
from feint.core.scenario import Scenario
from feint.core.tolerances import EPS_S
from feint.planning.game.errors import GameTimeLimit, GameTooLarge
from feint.planning.game.options import Observe, Order
from feint.planning.game.routes import Pass, RouteSet, bits
from feint.planning.game.walks import Walk, enumerate_walks

#: At most this many distinct flights are decided by the exact Problem 1 model.
MAX_FLIGHT_CHECKS = 4096


def game_size(
    rs: RouteSet, q: float, tmax: int | None, observe: Observe, order: Order
) -> tuple[int, int]:
    """Upper bounds on (player one's pure strategies, likelihood non-zeros) before feasibility
    prunes any flight: every flight r ⊆ p ⊆ E_R (|p| ≤ T with ``tmax``), times its orders and
    orientations when ordered, times its 2^|p| observations when q < 1."""
    n = len(rs.edges)
    strategies = entries = 0
    for r in range(len(rs.names)):
        base = bin(rs.mask(r)).count("1")
        free = n - base
        top = free if tmax is None else min(free, tmax - base)
        for j in range(max(top, -1) + 1):
            k = base + j
            orders = math.factorial(k) * 2**k if observe == "ordered" and order == "any" else 1
            count = math.comb(free, j) * orders
            strategies += count
            entries += count * (2**k if q < 1.0 else 1)
    return strategies, entries


@dataclass(frozen=True)
class Flown:
    """How the fleet flies a flight: per agent its walk and the areas it loiters at (ids)."""

    walks: tuple[tuple[str, ...], ...]
    loiters: tuple[tuple[str, ...], ...]


def flight_feasible(
    scenario: Scenario,
    graph: EnvironmentGraph,
    rs: RouteSet,
    mask: int,
    deadline: float = math.inf,
) -> Flown | None:
    """Whether the fleet can fly every edge of the flight ``mask`` and visit every area of
    interest within its endurance: Model 2.2 for Problem 1 (thesis §2.4) with the flight's edges
    as the required edges, by the exact MILP's cut loop. Returns the agents' walks and the areas
    each loiters at (node ids) when it can, None when it is proven that it cannot.

    The endurance is the checker's (:data:`~feint.core.tolerances.EPS_S` of slack); ΔT spacing is
    not a constraint of the game.

    Raises
    ------
    GameTimeLimit
        When the clock has passed ``deadline`` before the solve, or the model is not decided
        by it.
    """
    from feint.planning.exact.cut_loops import CutLoopStats, make_solver, mip_cut_rounds
    from feint.planning.exact.formulations import formulation
    from feint.planning.exact.models.routing import routing_data

    names = ", ".join(rs.edge_name(e) for e in bits(mask))
    if clock.now() >= deadline:
        raise GameTimeLimit(
            f"the time limit ran out before deciding whether the fleet flies {names}"
        )
    d = routing_data(scenario, graph)
    idx = graph.index
    d = dataclasses.replace(
        d,
        reference_edges=tuple((idx[rs.edges[e][0]], idx[rs.edges[e][1]]) for e in bits(mask)),
        endurance=tuple(e + EPS_S for e in d.endurance),
    )
    form = formulation("directed", d)
    m = form.build("time", "cuts", None)
    # feasibility only: the first incumbent without a detached cycle settles it
    termination, _, _, routes = mip_cut_rounds(
        m, form, make_solver(), None, deadline, 1.0, "cuts", CutLoopStats()
    )
    if termination == Termination.INFEASIBLE:
        return None
    if routes is None or any(routes.cycles):
        raise GameTimeLimit(
            f"could not decide within the time limit whether the fleet flies {names}"
        )
    return Flown(
        tuple(tuple(d.ids[i] for i in w) for w in routes.walks),
        tuple(tuple(sorted(d.ids[i] for i in lo)) for lo in routes.loiters),
    )


@dataclass(frozen=True)
class Strategy:
    """A pure strategy of player one: the reference, the flight's edges (a bit mask over
    :attr:`RouteSet.edges`), its passes in order when observations are ordered, and the fleet's
    walks when the flight was decided on the scenario (Problem 1) or is the agent's walk
    (the game of passes)."""

    route: int
    mask: int
    passes: tuple[Pass, ...] | None = None
    flown: Flown | None = None
    walk: Walk | None = None


def _sequential(rs: RouteSet, r: int, mask: int) -> tuple[Pass, ...]:
    """Game Four's coverage: the reference from source to objective, then the flight's other
    edges route by route, each in route order and orientation."""
    out: list[Pass] = []
    done = 0
    for a in (r, *(b for b in range(len(rs.names)) if b != r)):
        for e, direction in rs.passes[a]:
            if mask >> e & 1 and not done >> e & 1:
                out.append((e, direction))
                done |= 1 << e
    return tuple(out)


def _orders(rs: RouteSet, r: int, mask: int, order: Order) -> Iterator[tuple[Pass, ...]]:
    """The orders and orientations player one may fly the flight ``mask`` in (Games Four and
    Five)."""
    if order == "sequential":
        yield _sequential(rs, r, mask)
        return
    edges = bits(mask)
    for perm in itertools.permutations(edges):
        for dirs in itertools.product((1, -1), repeat=len(edges)):
            yield tuple(zip(perm, dirs, strict=True))


def _flights(rs: RouteSet, r: int, tmax: int | None) -> Iterator[int]:
    """Route r's flights: r and every set of further route edges (|p| ≤ T with ``tmax``),
    fewest edges first."""
    base = rs.mask(r)
    free = bits(((1 << len(rs.edges)) - 1) & ~base)
    top = len(free) if tmax is None else tmax - len(bits(base))
    for j in range(min(top, len(free)) + 1):
        for extra in itertools.combinations(free, j):
            yield base | sum(1 << e for e in extra)


class _Problem1:
    """Flights decided by Problem 1, each once: a flight holding one the fleet cannot fly is
    ruled out without a solve (flying more never takes less)."""

    def __init__(
        self, scenario: Scenario, rs: RouteSet, graph: EnvironmentGraph | None, deadline: float
    ) -> None:
        self.scenario, self.rs, self.graph, self.deadline = scenario, rs, graph, deadline
        self.verdict: dict[int, Flown | None] = {}
        self.cannot: list[int] = []
        self.solved = 0

    def __call__(self, mask: int) -> Flown | None:
        if mask in self.verdict:
            return self.verdict[mask]
        if any(c & ~mask == 0 for c in self.cannot):
            self.verdict[mask] = None
            return None
        if self.solved >= MAX_FLIGHT_CHECKS:
            raise GameTooLarge(
                "scenario",
                f"more than {MAX_FLIGHT_CHECKS} flights to decide by Problem 1: "
                "pass tmax to count edges instead",
            )
        if self.graph is None:
            self.graph = build_graph(self.scenario)
        self.solved += 1
        flown = flight_feasible(self.scenario, self.graph, self.rs, mask, self.deadline)
        self.verdict[mask] = flown
        if flown is None:
            self.cannot.append(mask)
        return flown


def enumerate_strategies(
    scenario: Scenario,
    rs: RouteSet,
    *,
    tmax: int | None,
    observe: Observe,
    order: Order,
    graph: EnvironmentGraph | None = None,
    deadline: float = math.inf,
) -> tuple[list[Strategy], int]:
    """Player one's feasible pure strategies, and how many flights Problem 1 solved.

    Flights grow from each route by adding edges; a flight holding one that the fleet cannot fly
    is skipped without a solve (flying more never takes less), and each distinct flight is
    decided once whichever route it serves. A strategy's edges are those its walks fly: Problem
    1 may fly route edges beyond the flight asked for, and what is flown is what can be seen;
    two flights flown alike are one strategy.

    Raises
    ------
    GameTooLarge
        More flights to decide, or walks to enumerate, than the limits allow.
    GameTimeLimit
        When the clock passes ``deadline`` before every flight is decided.
    """
    if observe == "passes":
        g0 = graph if graph is not None else build_graph(scenario)
        walks = enumerate_walks(scenario, g0, rs, deadline=deadline)
        out_w = [
            Strategy(r, w.mask, None, Flown((w.nodes,), (w.loiters,)), w)
            for w in walks
            for r in range(len(rs.names))
            if rs.mask(r) & ~w.mask == 0
        ]
        return out_w, 0
    decide = _Problem1(scenario, rs, graph, deadline)
    kept: set[tuple[int, int]] = set()
    out: list[Strategy] = []
    for r in range(len(rs.names)):
        for mask in _flights(rs, r, tmax):
            flown = None
            if tmax is None:
                flown = decide(mask)
                if flown is None:
                    continue
            if observe == "ordered":
                out.extend(Strategy(r, mask, seq) for seq in _orders(rs, r, mask, order))
                continue
            flies = mask if flown is None else rs.mask_of_walks(flown.walks)
            if (r, flies) not in kept:
                kept.add((r, flies))
                out.append(Strategy(r, flies, None, flown))
    return out, decide.solved


__all__ = [
    "MAX_FLIGHT_CHECKS",
    "Flown",
    "Strategy",
    "enumerate_strategies",
    "flight_feasible",
    "game_size",
]
