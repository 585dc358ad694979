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
(:func:`~feint.planning.game.flights.flight_feasible`). Each flown edge is observed
independently with probability q (Assumption 2). With ``observe="ordered"`` (Games Four and
Five, Assumption 5) a flight is also an order and an orientation of its edges, and the observer
sees when (the pass's index: travel is disregarded) and in which direction each seen edge was
flown; ``order="sequential"`` holds player one to Game Four's coverage — the reference first,
from source to objective, then the other edges in their routes' order and orientation — and
``order="any"`` lets him fly them in any order and orientation (Game Five's non-sequential
coverage).

With ``observe="passes"`` (one agent, the scenario's own fleet) the game is the one
``feint evaluate`` plays: a pure strategy is a reference and a *walk* from source to target over
the model's arcs within the endurance, covering the reference and every area of interest, and
the observer sees each pass over a route edge independently with probability q, with its time
and direction (docs/formats.md §3 and §5) — an edge flown twice has two chances
(:func:`~feint.planning.game.walks.enumerate_walks`).
"""

from __future__ import annotations

import dataclasses
import logging
import math
import warnings
from collections.abc import Sequence

import numpy as np

from feint.core import clock
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph
from feint.core.scenario import Scenario
from feint.planning.fleet import require_one_type
from feint.planning.game.errors import GameTimeLimit, GameTooLarge, InfeasibleGame
from feint.planning.game.flights import Strategy, enumerate_strategies, game_size
from feint.planning.game.model import (
    GameData,
    GameModel,
    define_game_lp,
    define_threshold_milp,
    joint_mass,
)
from feint.planning.game.observe import ObservationKey, likelihood, observed_labels
from feint.planning.game.options import GameOptions, Observe, Order, Prior
from feint.planning.game.report import GameResult, MixtureEntry, Response
from feint.planning.game.routes import RouteSet, bits, route_set

log = logging.getLogger(__name__)

#: At most this many (strategy, observation) pairs of positive probability are enumerated: the
#: likelihood matrix's non-zeros.
MAX_ENTRIES = 2_000_000
#: Mixture weights and observation probabilities below this are reported as zero.
REPORT_TOL = 1e-9


def _check_size(scenario: Scenario, rs: RouteSet, strategies: int, entries: int, up: str) -> None:
    if entries > MAX_ENTRIES:
        raise GameTooLarge(
            "scenario",
            f"the game of {scenario.name} has {up}{strategies:,} strategies of player one over "
            f"{len(rs.edges)} route edges and {entries:,} (strategy, observation) pairs; at most "
            f"{MAX_ENTRIES:,} pairs are enumerated (a smaller tmax or scenario helps)",
        )


def _game_data(
    scenario: Scenario, rs: RouteSet, strategies: Sequence[Strategy], q: float, prior: Prior
) -> tuple[GameData, list[ObservationKey], np.ndarray | None]:
    """The game's data (:class:`GameData`), the key of each observation, and the prior over R
    (None: player one picks the reference)."""
    if any(st.walk is not None for st in strategies):
        entries = sum(2 ** len(st.walk.passes) if q < 1.0 else 1 for st in strategies if st.walk)
        _check_size(scenario, rs, len(strategies), entries, "")
    mat, keys = likelihood(strategies, q)
    route = np.array([s.route for s in strategies], dtype=np.int64)
    d = GameData(len(rs.names), route, mat)
    if prior == "free":
        return d, keys, None
    flyable = np.bincount(route, minlength=d.routes) > 0
    if not flyable.all():
        missing = ", ".join(rs.names[a] for a in np.flatnonzero(~flyable))
        raise InfeasibleGame(f"no flight covers {missing}: no uniform prior")
    return d, keys, np.full(d.routes, 1.0 / d.routes)


def _solve_model(model: GameModel, deadline: float = math.inf) -> str:
    """Solve with HiGHS, given the seconds left until ``deadline``; returns the solver's name.

    Raises
    ------
    GameTimeLimit
        When the clock has passed ``deadline`` before the solve, or HiGHS stops at the limit.
    """
    import cvxpy as cp
    from pyomo.common.tee import capture_output

    if math.isinf(deadline):
        limit = {}
    elif (left := deadline - clock.now()) > 0:
        limit = {"time_limit": max(0.05, left)}
    else:
        raise GameTimeLimit("the time limit ran out before the game's program was solved")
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
                f"HiGHS did not solve the game's program within the time limit "
                f"({model.problem.status})"
            )
        raise RuntimeError(f"HiGHS ended the game's program {model.problem.status}")
    return "HIGHS"


def _responses(
    rs: RouteSet, d: GameData, model: GameModel, x: np.ndarray, keys: Sequence[ObservationKey]
) -> list[Response]:
    """Player two's certainty and response on each observation of positive probability, most
    probable first: he names the most certain routes where he ambushes (every observation, or
    where the MILP's b_O says so)."""
    mass = np.stack([np.asarray(joint_mass(d, x, a)) for a in range(d.routes)], axis=1)
    seen = mass.sum(axis=1)
    ambushes = (
        np.ones(d.observations, dtype=bool)
        if model.ambush is None
        else np.asarray(model.ambush.value, dtype=np.float64) > 0.5
    )
    out = []
    for o in np.argsort(-seen, kind="stable"):
        if seen[o] <= REPORT_TOL:
            continue
        cert = mass[o] / seen[o]
        ambush = bool(ambushes[o])
        best: list[int] = np.flatnonzero(cert >= cert.max() - REPORT_TOL).tolist() if ambush else []
        out.append(
            Response(
                observed_labels(rs, keys[o]),
                float(seen[o]),
                tuple(float(c) for c in cert),
                tuple(rs.names[a] for a in best),
                float(mass[o].max()) if ambush else 0.0,
            )
        )
    return out


def _mixture_entry(rs: RouteSet, st: Strategy, probability: float) -> MixtureEntry:
    if st.walk is not None:
        passes: tuple[str, ...] | None = tuple(rs.pass_label(*p) for p in st.walk.passes)
    elif st.passes is not None:
        passes = tuple(rs.edge_name(e, dr) for e, dr in st.passes)
    else:
        passes = None
    return MixtureEntry(
        rs.names[st.route],
        tuple(rs.edge_name(e) for e in bits(st.mask)),
        probability,
        passes,
        None if st.flown is None else st.flown.walks,
        None if st.flown is None else st.flown.loiters,
    )


def solve_game(
    scenario: Scenario,
    *,
    q: float = GameOptions.q,
    tmax: int | None = GameOptions.tmax,
    threshold: float | None = GameOptions.threshold,
    observe: Observe = GameOptions.observe,
    order: Order = GameOptions.order,
    prior: Prior = GameOptions.prior,
    time_limit: float | None = GameOptions.time_limit,
    graph: EnvironmentGraph | None = None,
) -> GameResult:
    """Solve the ambush game of thesis §3.2 on ``scenario`` exactly (module docstring).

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
        Seconds for the whole solve, read on :func:`feint.core.clock.now`: enumerating the
        walks, deciding the flights by Problem 1 and solving the program.
    graph : EnvironmentGraph or None
        The scenario's graph, if built already.

    Returns
    -------
    GameResult

    Raises
    ------
    FeintError
        Bad options (naming the parameter), a scenario with fewer than two routes, a mixed
        fleet (at ``agents``: the game's flights are of one agent type), or a game too large
        to enumerate (:class:`GameTooLarge`, saying its size).
    InfeasibleGame
        No route the fleet can fly (not a :class:`FeintError`: exit 4).
    GameTimeLimit
        The time limit ran out first (not a :class:`FeintError`: exit 3).

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> round(solve_game(load_scenario("toy-game"), q=0.5, tmax=2).value, 9)
    0.875
    """
    t0 = clock.now()
    opts = GameOptions(
        q=q,
        tmax=tmax,
        threshold=threshold,
        observe=observe,
        order=order,
        prior=prior,
        time_limit=time_limit,
    )
    if len(scenario.routes()) < 2:
        raise FeintError("scenario", "the game needs a reference and at least one deception route")
    require_one_type(scenario, "game")
    if opts.observe != "auto":
        return _solve(scenario, opts, graph, t0)
    if len(scenario.agents) == 1 and opts.tmax is None:
        try:
            return _solve(scenario, dataclasses.replace(opts, observe="passes"), graph, t0)
        except GameTooLarge as exc:
            log.info("the game of passes is too large (%s): the game of edge sets", exc)
    return _solve(scenario, dataclasses.replace(opts, observe="set"), graph, t0)


def _solve(
    scenario: Scenario, opts: GameOptions, graph: EnvironmentGraph | None, t0: float
) -> GameResult:
    """The game of ``opts`` (``observe`` not ``auto``), its budget counted from ``t0``."""
    q, tmax, observe, order = opts.q, opts.tmax, opts.observe, opts.order
    rs = route_set(scenario)
    if observe != "passes":
        _check_size(scenario, rs, *game_size(rs, q, tmax, observe, order), "up to ")
    deadline = math.inf if opts.time_limit is None else t0 + opts.time_limit
    strategies, decided = enumerate_strategies(
        scenario, rs, tmax=tmax, observe=observe, order=order, graph=graph, deadline=deadline
    )
    if not strategies:
        what = f"within T_max = {tmax} edges" if tmax is not None else "within its endurance"
        raise InfeasibleGame(f"no route of R can be flown {what}")
    d, keys, pi = _game_data(scenario, rs, strategies, q, opts.prior)
    model = (
        define_game_lp(d, pi)
        if opts.threshold is None
        else define_threshold_milp(d, opts.threshold, pi)
    )
    solver = _solve_model(model, deadline)
    x = np.clip(np.asarray(model.x.value, dtype=np.float64), 0.0, None)
    responses = _responses(rs, d, model, x, keys)
    order_x = sorted(range(len(strategies)), key=lambda s: -x[s])
    return GameResult(
        scenario=scenario.name,
        q=q,
        tmax=tmax,
        threshold=opts.threshold,
        observe=observe,
        order=order,
        prior=opts.prior,
        routes=rs.names,
        edges=tuple(rs.edge_name(e) for e in range(len(rs.edges))),
        value=float(model.problem.value),
        chance=1.0 / len(rs.names),
        ambush_probability=float(sum(r.probability for r in responses if r.ambush)),
        strategies=len(strategies),
        observations=d.observations,
        flights_decided=decided,
        mixture=tuple(
            _mixture_entry(rs, strategies[s], float(x[s])) for s in order_x if x[s] > REPORT_TOL
        ),
        responses=tuple(responses),
        solver=solver,
        wall_s=clock.now() - t0,
    )


__all__ = ["MAX_ENTRIES", "REPORT_TOL", "solve_game"]
