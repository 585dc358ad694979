"""The ambush game of thesis §3.2 solved exactly: player one's equilibrium mixture, player two's
best response and certainty per observation, and the game's value (docs/modelling.md, "The
game of §3.2").

Thesis §3.3 stops at "the computation of the exact solution to the game … is computationally
very involved"; for the toy environment (Fig 3-1) and any scenario whose strategies can be
enumerated it is one linear program (:func:`feint.planning.game.model.define_game_lp`), or with
Assumption 4's threshold one mixed-integer program (:func:`~feint.planning.game.model.
define_threshold_milp`), solved by HiGHS through cvxpy.

Player one's pure strategy is a reference r ∈ R and a flight p: a set of route edges with
r ⊆ p. With ``tmax`` a flight is feasible when |p| ≤ T (the thesis's toy games count edges and
disregard travel between them); without it, when the scenario's fleet can fly every edge of p,
and visit every area of interest, within its endurance — decided by Model 2.2 for Problem 1
(:func:`flight_feasible`). Each flown edge is observed independently with probability q
(Assumption 2). With ``observe="ordered"`` (Games Four and Five, Assumption 5) a flight is also
an order and an orientation of its edges, and the observer sees when (the pass's index: travel
is disregarded) and in which direction each seen edge was flown; ``order="sequential"`` holds
player one to Game Four's coverage — the reference first, from source to objective, then the
other edges in their routes' order and orientation — and ``order="any"`` lets him fly them in
any order and orientation (Game Five's non-sequential coverage).

With ``observe="passes"`` (one agent, the scenario's own fleet) the game is the one
``feint evaluate`` plays: a pure strategy is a reference and a *walk* from source to target over
the model's arcs within the endurance, covering the reference and every area of interest, and
the observer sees each pass over a route edge independently with probability q, with its time
and direction (docs/formats.md §3 and §5) — an edge flown twice has two chances
(:func:`enumerate_walks`).
"""

from __future__ import annotations

import dataclasses
import itertools
import logging
import math
import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import scipy.sparse as sp

from feint.core import clock
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import GameParams, check_q
from feint.core.result import SolveResult, Status, Termination
from feint.core.scenario import Scenario
from feint.core.tolerances import EPS_S
from feint.planning.exact.walks import Routes, routes_to_plan
from feint.planning.finish import SpacedStats, finish
from feint.planning.game.model import (
    GameData,
    GameModel,
    define_game_lp,
    define_threshold_milp,
    joint_mass,
)

log = logging.getLogger(__name__)

Observe = Literal["set", "ordered", "passes", "auto"]
Order = Literal["any", "sequential"]
Prior = Literal["free", "uniform"]
OBSERVE: tuple[Observe, ...] = ("set", "ordered", "passes", "auto")
ORDER: tuple[Order, ...] = ("any", "sequential")
PRIOR: tuple[Prior, ...] = ("free", "uniform")

#: At most this many (strategy, observation) pairs of positive probability are enumerated: the
#: likelihood matrix's non-zeros.
MAX_ENTRIES = 2_000_000
#: At most this many distinct flights are decided by the exact Problem 1 model.
MAX_FLIGHT_CHECKS = 4096
#: At most this many walks are enumerated for ``observe="passes"``.
MAX_WALKS = 200_000
#: Mixture weights and observation probabilities below this are reported as zero.
REPORT_TOL = 1e-9


class GameTooLarge(FeintError):
    """The game's strategies or observations are too many to enumerate (``scenario``); the
    message gives the counts."""


class GameTimeLimit(FeintError):
    """The time limit ran out before the game was solved (``--time-limit``): no answer, as a
    plan not found within its budget (exit 3)."""


class InfeasibleGame(FeintError):
    """No route of R can be flown: player one has no strategy (exit 4 on the command line
    when the fleet's endurance rules every flight out, as ``feint plan``'s proven infeasible)."""


#: A pass of an ordered flight: (edge index, direction), +1 along the edge's stored
#: orientation (:attr:`RouteSet.edges`), -1 against it.
Pass = tuple[int, int]


@dataclass(frozen=True)
class RouteSet:
    """The routes R of a scenario and their edges E_R.

    Attributes
    ----------
    names : tuple of str
        Route names in ``scenario.routes()`` order (``reference``, ``deception-1``, …).
    edges : tuple of (str, str)
        The distinct route edges, each in the orientation of the first route that has it.
    passes : tuple of tuple of Pass
        Per route, its edges in route order, oriented from the route's first node.
    """

    names: tuple[str, ...]
    edges: tuple[tuple[str, str], ...]
    passes: tuple[tuple[Pass, ...], ...]

    def edge_index(self, u: str, v: str) -> int | None:
        """The index of route edge {u, v} in :attr:`edges`, None if it is no route edge."""
        for e, (a, b) in enumerate(self.edges):
            if (a, b) in ((u, v), (v, u)):
                return e
        return None

    def mask_of_walks(self, walks: Sequence[Sequence[str]]) -> int:
        """The route edges the walks fly, as a bit mask."""
        out = 0
        for w in walks:
            for u, v in itertools.pairwise(w):
                e = self.edge_index(u, v)
                if e is not None:
                    out |= 1 << e
        return out

    def pass_label(self, t: float, e: int, direction: int) -> str:
        """A timed pass as ``time:u-v``."""
        return f"{t:g}:{self.edge_name(e, direction)}"

    def mask(self, r: int) -> int:
        """Route r's edges as a bit mask over :attr:`edges`."""
        return sum(1 << e for e, _ in self.passes[r])

    def edge_name(self, e: int, direction: int = 1) -> str:
        u, v = self.edges[e]
        return f"{u}-{v}" if direction > 0 else f"{v}-{u}"


def route_set(scenario: Scenario) -> RouteSet:
    """R and E_R of ``scenario`` (an edge shared by two routes is one edge).

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> route_set(load_scenario("toy-game")).edges
    (('s', 'y'), ('y', 't'), ('s', 'z'), ('z', 't'))
    """
    index: dict[frozenset[str], int] = {}
    edges: list[tuple[str, str]] = []
    names, passes = [], []
    for name, nodes in scenario.routes():
        names.append(name)
        route: list[Pass] = []
        for u, v in itertools.pairwise(nodes):
            key = frozenset((u, v))
            if key not in index:
                index[key] = len(edges)
                edges.append((u, v))
            e = index[key]
            route.append((e, 1 if edges[e] == (u, v) else -1))
        passes.append(tuple(route))
    return RouteSet(tuple(names), tuple(edges), tuple(passes))


def _bits(mask: int) -> list[int]:
    return [i for i in range(mask.bit_length()) if mask >> i & 1]


def _submasks(mask: int) -> Iterator[int]:
    """Every subset of ``mask``, ``mask`` itself first and 0 last."""
    sub = mask
    while True:
        yield sub
        if sub == 0:
            return
        sub = (sub - 1) & mask


# ---------------------------------------------------------------------------------------------
# Size of the game before it is enumerated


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


# ---------------------------------------------------------------------------------------------
# Feasibility of a flight under the scenario's fleet (Problem 1)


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
    FeintError
        ``--time-limit`` when the model is not decided by ``deadline``.
    """
    from feint.planning.exact.formulations import formulation
    from feint.planning.exact.milp import CutLoopStats, make_solver, mip_cut_rounds
    from feint.planning.exact.models.routing import routing_data

    d = routing_data(scenario, graph)
    idx = graph.index
    d = dataclasses.replace(
        d,
        reference_edges=tuple((idx[rs.edges[e][0]], idx[rs.edges[e][1]]) for e in _bits(mask)),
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
        names = ", ".join(rs.edge_name(e) for e in _bits(mask))
        raise GameTimeLimit(
            "--time-limit", f"could not decide within the limit whether the fleet flies {names}"
        )
    return Flown(
        tuple(tuple(d.ids[i] for i in w) for w in routes.walks),
        tuple(tuple(sorted(d.ids[i] for i in lo)) for lo in routes.loiters),
    )


# ---------------------------------------------------------------------------------------------
# The strategies and the observations


@dataclass(frozen=True)
class Strategy:
    """A pure strategy of player one: the reference, the flight's edges (a bit mask over
    :attr:`RouteSet.edges`), its passes in order when observations are ordered, and the fleet's
    walks when the flight was decided on the scenario (Problem 1)."""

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
    if order == "sequential":
        yield _sequential(rs, r, mask)
        return
    edges = _bits(mask)
    for perm in itertools.permutations(edges):
        for dirs in itertools.product((1, -1), repeat=len(edges)):
            yield tuple(zip(perm, dirs, strict=True))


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
    two flights flown alike are one strategy."""
    if observe == "passes":
        g0 = graph if graph is not None else build_graph(scenario)
        walks = enumerate_walks(scenario, g0, rs)
        out_w = [
            Strategy(r, w.mask, None, Flown((w.nodes,), (w.loiters,)), w)
            for w in walks
            for r in range(len(rs.names))
            if rs.mask(r) & ~w.mask == 0
        ]
        return out_w, 0
    n = len(rs.edges)
    full = (1 << n) - 1
    verdict: dict[int, Flown | None] = {}
    cannot: list[int] = []
    solved = 0
    kept: set[tuple[int, int]] = set()
    g = graph
    out: list[Strategy] = []
    for r in range(len(rs.names)):
        base = rs.mask(r)
        free = _bits(full & ~base)
        top = len(free) if tmax is None else tmax - len(_bits(base))
        for j in range(min(top, len(free)) + 1):
            for extra in itertools.combinations(free, j):
                mask = base | sum(1 << e for e in extra)
                flown = None
                if tmax is None:
                    if mask not in verdict:
                        if any(c & ~mask == 0 for c in cannot):
                            verdict[mask] = None
                        else:
                            if solved >= MAX_FLIGHT_CHECKS:
                                raise GameTooLarge(
                                    "scenario",
                                    f"more than {MAX_FLIGHT_CHECKS} flights to decide by "
                                    "Problem 1: pass --tmax to count edges instead",
                                )
                            if g is None:
                                g = build_graph(scenario)
                            solved += 1
                            verdict[mask] = flight_feasible(scenario, g, rs, mask, deadline)
                            if verdict[mask] is None:
                                cannot.append(mask)
                    flown = verdict[mask]
                    if flown is None:
                        continue
                if observe == "ordered":
                    out.extend(Strategy(r, mask, seq) for seq in _orders(rs, r, mask, order))
                    continue
                flies = mask if flown is None else rs.mask_of_walks(flown.walks)
                if (r, flies) not in kept:
                    kept.add((r, flies))
                    out.append(Strategy(r, flies, None, flown))
    return out, solved


@dataclass(frozen=True)
class Walk:
    """A walk of the one agent: its nodes (ids), the areas it loiters at, and its passes over
    route edges in order as (depart time, edge index, direction)."""

    nodes: tuple[str, ...]
    loiters: tuple[str, ...]
    passes: tuple[tuple[float, int, int], ...]

    @property
    def mask(self) -> int:
        out = 0
        for _, e, _ in self.passes:
            out |= 1 << e
        return out


def enumerate_walks(
    scenario: Scenario, graph: EnvironmentGraph, rs: RouteSet, limit: int = MAX_WALKS
) -> list[Walk]:
    """Every walk of the scenario's one agent from source to target over the model's arcs
    (``graph.arcs()``) within its endurance that visits every area of interest, loitering at
    the first visit (at the target: on arrival, outside airborne time, as the exact methods
    time it). Depth-first, pruned by the time-shortest path to the target.

    Raises
    ------
    FeintError
        ``scenario`` when the fleet has more than one agent, or the walks exceed ``limit``.
    """
    import networkx as nx

    if len(scenario.agents) != 1:
        raise FeintError(
            "--observe",
            f"passes are enumerated for one agent; the fleet has {len(scenario.agents)}",
        )
    ag = scenario.agents[0]
    budget = ag.endurance + EPS_S
    g = graph
    succ: dict[int, list[int]] = {}
    for i, j in g.arcs():
        succ.setdefault(i, []).append(j)
    dg = nx.DiGraph()
    dg.add_weighted_edges_from((i, j, float(g.distance[i, j]) / ag.speed) for i, j in g.arcs())
    to_target = (
        nx.single_source_dijkstra_path_length(dg.reverse(copy=False), g.target)
        if g.target in dg
        else {}
    )
    edge_of: dict[tuple[str, str], tuple[int, int]] = {}
    for e, (u, v) in enumerate(rs.edges):
        edge_of[u, v] = (e, 1)
        edge_of[v, u] = (e, -1)
    loiter = dict(g.airborne_loiter)
    areas = frozenset(v for v, _ in g.areas)
    ids = g.ids
    out: list[Walk] = []

    def visit(
        node: int,
        t: float,
        path: list[int],
        seen: frozenset[int],
        passes: list[tuple[float, int, int]],
    ) -> None:
        if node == g.target and len(path) > 1 and seen >= areas - {g.target}:
            if len(out) >= limit:
                raise GameTooLarge(
                    "scenario",
                    f"more than {limit:,} walks within the endurance: the game of "
                    "passes is for small scenarios (try --observe set)",
                )
            at = sorted(ids[v] for v in (seen | ({g.target} & areas)))
            out.append(Walk(tuple(ids[v] for v in path), tuple(at), tuple(passes)))
        for nxt in succ.get(node, ()):
            leg = float(g.distance[node, nxt]) / ag.speed
            wait = loiter.get(nxt, 0.0) if nxt in areas and nxt not in seen else 0.0
            arrive = t + leg
            if arrive + wait + to_target.get(nxt, math.inf) > budget:
                continue
            hop = edge_of.get((ids[node], ids[nxt]))
            if hop:
                passes.append((round(t, 6), *hop))
            path.append(nxt)
            visit(nxt, arrive + wait, path, seen | ({nxt} & areas), passes)
            path.pop()
            if hop:
                passes.pop()

    start_wait = 0.0  # the source's loiter is outside airborne time
    visit(g.source, start_wait, [g.source], frozenset({g.source}) & areas, [])
    return out


#: An observation: the bit mask of the seen edges, or the seen passes in order.
ObservationKey = int | tuple[Any, ...]


def likelihood(
    strategies: Sequence[Strategy], q: float
) -> tuple[sp.csc_array, list[ObservationKey]]:
    """P(O | s) for every strategy s and every observation O it can yield: each flown edge (each
    pass, when ordered) seen independently with probability q. Observations are keyed by the
    bit mask of the seen edges, or by the seen passes ``(time, edge, direction)`` when ordered.
    """
    index: dict[ObservationKey, int] = {}
    rows: list[int] = []
    cols: list[int] = []
    vals: list[float] = []
    for s, st in enumerate(strategies):
        # what can be seen of the strategy, one independent sighting each
        atoms: list[Any]
        if st.walk is not None:
            atoms = list(st.walk.passes)
        elif st.passes is not None:
            atoms = [(i, *p) for i, p in enumerate(st.passes)]
        else:
            atoms = _bits(st.mask)
        k = len(atoms)
        for sub in [(1 << k) - 1] if q >= 1.0 else _submasks((1 << k) - 1):
            at = _bits(sub)
            key: ObservationKey = (
                sum(1 << atoms[i] for i in at)
                if st.walk is None and st.passes is None
                else tuple(atoms[i] for i in at)
            )
            rows.append(index.setdefault(key, len(index)))
            cols.append(s)
            vals.append(q ** len(at) * (1.0 - q) ** (k - len(at)))
    mat = sp.csc_array((vals, (rows, cols)), shape=(len(index), len(strategies)))
    keys = sorted(index, key=index.__getitem__)
    return mat, keys


# ---------------------------------------------------------------------------------------------
# The result


@dataclass(frozen=True)
class Response:
    """Player two on one observation: what he saw, its probability P(O), his certainty c over
    R (Fig 3-5), the routes he would name (all of the argmax; empty when the threshold keeps
    him from ambushing) and the mass m_{O,a} of the route he names."""

    observed: tuple[str, ...]
    probability: float
    certainty: tuple[float, ...]
    ambush: tuple[str, ...]
    success: float


@dataclass(frozen=True)
class MixtureEntry:
    """One pure strategy of player one's equilibrium mixture and its probability."""

    route: str
    edges: tuple[str, ...]
    probability: float
    passes: tuple[str, ...] | None = None
    walks: tuple[tuple[str, ...], ...] | None = None
    loiters: tuple[tuple[str, ...], ...] | None = None


@dataclass(frozen=True)
class GameResult:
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
        """Plain JSON-ready data (docs/formats.md §6)."""
        out = dataclasses.asdict(self)
        out["format"] = "feint-game/1"
        return out


def _observed(rs: RouteSet, key: ObservationKey) -> tuple[str, ...]:
    if isinstance(key, int):
        return tuple(rs.edge_name(e) for e in _bits(key))
    if key and isinstance(key[0][0], float):
        return tuple(rs.pass_label(t, e, d) for t, e, d in key)
    return tuple(f"{t}:{rs.edge_name(e, d)}" for t, e, d in key)


def _solve_model(model: GameModel, deadline: float = math.inf) -> str:
    """Solve with HiGHS; an unsolved program (the time limit) is :class:`FeintError`."""
    import cvxpy as cp
    from pyomo.common.tee import capture_output

    limit = (
        {} if math.isinf(deadline) else {"time_limit": max(0.05, deadline - clock.now())}
    )
    # HiGHS prints its banner on the process's stdout, where `feint game --json` writes: the
    # file descriptor is captured. Tolerances sit well below the threshold's slack, so that
    # "below c′" holds as declared.
    # cvxpy warns of an inaccurate solution when the limit stops HiGHS: the status says so
    with capture_output(capture_fd=True), warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        model.problem.solve(  # type: ignore[no-untyped-call]
            solver=cp.HIGHS,
            primal_feasibility_tolerance=1e-10,
            dual_feasibility_tolerance=1e-10,
            mip_feasibility_tolerance=1e-10,
            mip_rel_gap=1e-9,
            **limit,
        )
    if model.problem.status != cp.OPTIMAL:
        if limit:
            raise GameTimeLimit(
                "--time-limit", f"HiGHS did not solve the game's program ({model.problem.status})"
            )
        raise RuntimeError(f"HiGHS ended the game's program {model.problem.status}")
    return "HIGHS"


def _check_size(scenario: Scenario, rs: RouteSet, strategies: int, entries: int, up: str) -> None:
    if entries > MAX_ENTRIES:
        raise GameTooLarge(
            "scenario",
            f"the game of {scenario.name} has {up}{strategies:,} strategies of player one over "
            f"{len(rs.edges)} route edges and {entries:,} (strategy, observation) pairs; at most "
            f"{MAX_ENTRIES:,} pairs are enumerated (a smaller --tmax or scenario helps)",
        )


def check_game_options(
    q: float, tmax: int | None, threshold: float | None, observe: str, order: str
) -> float:
    """The options of :func:`solve_game`, each checked; returns q as a float."""
    q = check_q(q, "--q")
    if tmax is not None and (isinstance(tmax, bool) or not isinstance(tmax, int) or tmax < 1):
        raise FeintError("--tmax", f"must be an integer >= 1 (edges), got {tmax!r}")
    if threshold is not None and (
        isinstance(threshold, bool)
        or not isinstance(threshold, (int, float))
        or not 0.0 <= threshold <= 1.0
    ):
        raise FeintError("--threshold", f"must be in [0, 1], got {threshold!r}")
    if observe not in OBSERVE:
        raise FeintError("--observe", f"must be one of {', '.join(OBSERVE)}, got {observe!r}")
    if order not in ORDER:
        raise FeintError("--order", f"must be one of {', '.join(ORDER)}, got {order!r}")
    if order != "any" and observe != "ordered":
        raise FeintError("--order", "orders matter only with --observe ordered")
    if observe == "passes" and tmax is not None:
        raise FeintError("--observe", "passes are timed on the scenario's own walks: drop --tmax")
    if observe == "ordered" and tmax is None:
        raise FeintError(
            "--observe",
            "ordered observations need --tmax: a pass's time is its index when "
            "travel between edges is disregarded",
        )
    return q


def solve_game(
    scenario: Scenario,
    *,
    q: float = 1.0,
    tmax: int | None = None,
    threshold: float | None = None,
    observe: Observe = "set",
    order: Order = "any",
    prior: Prior = "free",
    time_limit: float | None = None,
    graph: EnvironmentGraph | None = None,
) -> GameResult:
    """Solve the ambush game of thesis §3.2 on ``scenario`` exactly.

    Parameters
    ----------
    scenario : Scenario
        R is its reference and deception routes (at least two).
    q : float
        Detection probability of each flown edge (Assumption 2), in (0, 1].
    tmax : int or None
        T_max counted in edges with travel between them disregarded, as in the thesis's toy
        games; None decides each flight with the scenario's fleet and endurance (Problem 1).
    threshold : float or None
        Assumption 4's c′: player two ambushes only where max c ≥ c′ (a MILP).
    observe : {"set", "ordered", "passes", "auto"}
        What player two sees: the set of seen edges; with ``tmax`` also their times and
        directions (``ordered``, Assumption 5); each pass of one agent's walk with its time and
        direction (``passes``, as ``feint evaluate``'s observers); ``auto``: passes for one agent
        where they can be enumerated, else the set.
    order : {"any", "sequential"}
        With ordered observations, the orders player one may fly (module docstring).
    prior : {"free", "uniform"}
        ``free``: player one also picks the reference (the thesis's game); ``uniform``: the
        mission draws it uniformly from R, player two knows that, and player one picks only
        the flights (the law ``feint evaluate``'s balanced hypotheses assume).
    time_limit : float or None
        Seconds for deciding the flights by Problem 1 (without ``tmax``).
    graph : EnvironmentGraph or None
        The scenario's graph, if built already.

    Returns
    -------
    GameResult

    Raises
    ------
    FeintError
        Bad options (naming the flag), a scenario with fewer than two routes, a game too large
        to enumerate (saying its size), or no route the fleet can fly (``scenario``).

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> round(solve_game(load_scenario("toy-game"), q=0.5, tmax=2).value, 9)
    0.875
    """
    if observe == "auto":
        kw: dict[str, Any] = {
            "q": q,
            "tmax": tmax,
            "threshold": threshold,
            "order": order,
            "prior": prior,
            "time_limit": time_limit,
            "graph": graph,
        }
        if len(scenario.agents) == 1 and tmax is None:
            try:
                return solve_game(scenario, observe="passes", **kw)
            except GameTooLarge as exc:
                log.info("the game of passes is too large (%s): the game of edge sets", exc)
        return solve_game(scenario, observe="set", **kw)
    t0 = clock.now()
    q = check_game_options(q, tmax, threshold, observe, order)
    if prior not in PRIOR:
        raise FeintError("--prior", f"must be one of {', '.join(PRIOR)}, got {prior!r}")
    routes = scenario.routes()
    if len(routes) < 2:
        raise FeintError("scenario", "the game needs a reference and at least one deception route")
    if time_limit is not None and not time_limit > 0:
        raise FeintError("--time-limit", f"must be > 0, got {time_limit!r}")
    rs = route_set(scenario)
    if observe != "passes":
        _check_size(scenario, rs, *game_size(rs, q, tmax, observe, order), "up to ")
    deadline = math.inf if time_limit is None else t0 + time_limit
    strategies, decided = enumerate_strategies(
        scenario, rs, tmax=tmax, observe=observe, order=order, graph=graph, deadline=deadline
    )
    if not strategies:
        what = f"within T_max = {tmax} edges" if tmax is not None else "within its endurance"
        raise InfeasibleGame("scenario", f"no route of R can be flown {what}")
    if observe == "passes":
        entries = sum(2 ** len(st.walk.passes) if q < 1.0 else 1 for st in strategies if st.walk)
        _check_size(scenario, rs, len(strategies), entries, "")
    mat, keys = likelihood(strategies, q)
    route = np.array([s.route for s in strategies], dtype=np.int64)
    d = GameData(len(rs.names), route, mat)
    pi = None
    if prior == "uniform":
        flyable = np.bincount(route, minlength=d.routes) > 0
        if not flyable.all():
            missing = ", ".join(rs.names[a] for a in np.flatnonzero(~flyable))
            raise InfeasibleGame("scenario", f"no flight covers {missing}: no uniform prior")
        pi = np.full(d.routes, 1.0 / d.routes)
    model = define_game_lp(d, pi) if threshold is None else define_threshold_milp(d, threshold, pi)
    solver = _solve_model(model, deadline)
    x = np.clip(np.asarray(model.x.value, dtype=np.float64), 0.0, None)
    mass = np.stack([np.asarray(joint_mass(d, x, a)) for a in range(d.routes)], axis=1)
    seen = mass.sum(axis=1)
    # where player two ambushes: on every observation, or where the MILP's b_O says so
    ambushes = (
        np.ones(d.observations, dtype=bool)
        if model.ambush is None
        else np.asarray(model.ambush.value, dtype=np.float64) > 0.5
    )
    responses = []
    for o in np.argsort(-seen, kind="stable"):
        if seen[o] <= REPORT_TOL:
            continue
        cert = mass[o] / seen[o]
        top = cert.max()
        ambush = bool(ambushes[o])
        best: list[int] = np.flatnonzero(cert >= top - REPORT_TOL).tolist() if ambush else []
        names = tuple(rs.names[a] for a in best)
        responses.append(
            Response(
                _observed(rs, keys[o]),
                float(seen[o]),
                tuple(float(c) for c in cert),
                names,
                float(mass[o].max()) if ambush else 0.0,
            )
        )
    mixture = tuple(
        MixtureEntry(
            rs.names[st.route],
            tuple(rs.edge_name(e) for e in _bits(st.mask)),
            float(x[s]),
            tuple(rs.pass_label(t, e, dr) for t, e, dr in st.walk.passes)
            if st.walk is not None
            else None
            if st.passes is None
            else tuple(rs.edge_name(e, dr) for e, dr in st.passes),
            None if st.flown is None else st.flown.walks,
            None if st.flown is None else st.flown.loiters,
        )
        for s, st in sorted(enumerate(strategies), key=lambda p: -x[p[0]])
        if x[s] > REPORT_TOL
    )
    value = float(model.problem.value)
    return GameResult(
        scenario=scenario.name,
        q=q,
        tmax=tmax,
        threshold=None if threshold is None else float(threshold),
        observe=observe,
        order=order,
        prior=prior,
        routes=rs.names,
        edges=tuple(rs.edge_name(e) for e in range(len(rs.edges))),
        value=value,
        chance=1.0 / len(rs.names),
        ambush_probability=float(sum(r.probability for r in responses if r.ambush)),
        strategies=len(strategies),
        observations=d.observations,
        flights_decided=decided,
        mixture=mixture,
        responses=tuple(responses),
        solver=solver,
        wall_s=clock.now() - t0,
    )


# ---------------------------------------------------------------------------------------------
# The planning method: a plan drawn from the equilibrium


@dataclass
class GameStats(SpacedStats):
    """The ``game`` method's record: the game's value, its size, and the drawn flight's
    probability given the scenario's reference."""

    value: float | None = None
    q: float | None = None
    observe: str | None = None
    strategies: int | None = None
    flights: int | None = None
    drawn_edges: list[str] | None = None
    drawn_probability: float | None = None


def solve(scenario: Scenario, params: GameParams, graph: EnvironmentGraph) -> SolveResult:
    """The ``game`` method of :data:`feint.planning.methods.METHODS`: player one's equilibrium mixed
    strategy, played. The game is solved with the reference drawn uniformly from R
    (``prior="uniform"``, the law ``feint evaluate`` assumes; on a game symmetric in the routes
    it is the thesis's game) — the game of passes with times (``observe`` ``passes``, one
    agent: what evaluate's observers see) or of seen edge sets (``set``, any fleet; ``auto``
    picks passes where they can be enumerated) — then one strategy is drawn with its probability
    given the scenario's reference, x(r, p) / Σ_p' x(r, p'), from the seed, and flown as its
    walk (passes) or as Problem 1 flew the flight (set); the plan is spaced and checked as every
    method's is.

    Refused (``scenario``, exit 2) where the game cannot be enumerated, as ``exhaustive`` is."""
    t0 = clock.now()
    kw: dict[str, Any] = {
        "q": params.q,
        "prior": "uniform",
        "time_limit": params.time_limit,
        "graph": graph,
    }
    try:
        game = solve_game(scenario, observe=params.observe, **kw)  # type: ignore[arg-type]
    except GameTimeLimit as exc:
        return SolveResult(
            "game",
            Status.NOT_FOUND,
            Termination.TIME_LIMIT,
            wall_s=clock.now() - t0,
            stats=GameStats(objective_kind="time", q=params.q),
            message=f"the game was not solved within the time limit ({exc.detail})",
        )
    stats = GameStats(
        objective_kind="time",
        value=game.value,
        q=game.q,
        observe=game.observe,
        strategies=game.strategies,
        flights=game.flights_decided,
    )
    mine = [m for m in game.mixture if m.route == game.routes[0] and m.walks is not None]
    weights = np.array([m.probability for m in mine])
    rng = np.random.default_rng(params.seed)
    pick = mine[int(rng.choice(len(mine), p=weights / weights.sum()))]
    stats.drawn_edges = list(pick.edges)
    stats.drawn_probability = float(pick.probability / weights.sum())
    assert pick.walks is not None and pick.loiters is not None
    idx = graph.index
    routes = Routes.connected(
        [[idx[v] for v in w] for w in pick.walks], [[idx[v] for v in lo] for lo in pick.loiters]
    )
    plan = routes_to_plan(scenario, graph, routes, "game", objective="time")
    left = (
        None
        if params.time_limit is None
        else max(0.05, params.time_limit - (clock.now() - t0))
    )
    return finish(
        scenario,
        graph,
        plan,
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


__all__ = [
    "MAX_ENTRIES",
    "MAX_FLIGHT_CHECKS",
    "OBSERVE",
    "ORDER",
    "PRIOR",
    "Flown",
    "GameResult",
    "GameStats",
    "GameTimeLimit",
    "GameTooLarge",
    "InfeasibleGame",
    "MixtureEntry",
    "Response",
    "RouteSet",
    "Strategy",
    "Walk",
    "check_game_options",
    "enumerate_strategies",
    "enumerate_walks",
    "flight_feasible",
    "game_size",
    "likelihood",
    "route_set",
    "solve",
    "solve_game",
]
